#pragma once
// --size WIDTHxHEIGHT, shared by the commands that render (render, speak, demo).
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "io/error.h"

namespace vkg::cli {

// Below 16 pixels the "generated" mark has no room (4x4 fails inside OpenCV).
inline constexpr unsigned kMinVideoSide = 16, kMaxVideoSide = 8192;

inline std::pair<uint32_t, uint32_t> parse_size(const std::string& text) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
      w < kMinVideoSide || h < kMinVideoSide || w > kMaxVideoSide || h > kMaxVideoSide)
    throw InputError("--size: expected WIDTHxHEIGHT (" + std::to_string(kMinVideoSide) + ".." +
                     std::to_string(kMaxVideoSide) + " each), got '" + text + "'");
  return {w, h};
}

}  // namespace vkg::cli
