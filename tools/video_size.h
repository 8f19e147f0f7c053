#pragma once
// --size WIDTHxHEIGHT, shared by the commands that render (render, speak, demo).
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "io/error.h"

namespace vkg::cli {

inline std::pair<uint32_t, uint32_t> parse_size(const std::string& text) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' || w == 0 ||
      h == 0 || w > 8192 || h > 8192)
    throw InputError("--size: expected WIDTHxHEIGHT (1..8192 each), got '" + text + "'");
  return {w, h};
}

}  // namespace vkg::cli
