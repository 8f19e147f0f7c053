// RGBA8 to yuv420p (rgba_to_yuv420.comp) against its CPU reference (render/reference/yuv420.h),
// bit for bit: the smallest frame (8x2), widths of one and of an odd number of 8-pixel blocks,
// the whole frame and areas (the restricted render area) starting on odd columns and rows,
// one pixel, the last pair of rows, an empty area: only the 8x2 blocks under the area may
// change; black, white and saturated pixels beside random ones. Guards around the output
// catch a write past the frame.
#include <cstring>
#include <random>
#include <string>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "render/reference/yuv420.h"
#include "render/yuv420.h"

namespace vkg::conformance {
namespace {

std::vector<float> as_floats(std::span<const uint8_t> bytes) {
  std::vector<float> out((bytes.size() + 3) / 4);
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

Result run_yuv420(Device& device, uint32_t width, uint32_t height, render::PixelRect area,
                  uint32_t seed, const Tolerance& tol) {
  std::mt19937 rng(seed);
  std::vector<uint32_t> rgba(size_t(width) * height);
  const uint32_t extremes[] = {0xff000000u, 0xffffffffu, 0xff0000ffu, 0xff00ff00u, 0xffff0000u};
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = i % 5 == 1 ? extremes[(i / 5) % 5] : rng();
  size_t bytes = render::reference::yuv420_bytes(width, height);
  std::vector<uint8_t> before(bytes);
  for (uint8_t& b : before) b = uint8_t(rng());
  std::vector<float> rgba_floats(rgba.size());
  std::memcpy(rgba_floats.data(), rgba.data(), rgba.size() * 4);
  Placed gsrc(device, rgba_floats, {uint32_t(rgba.size())}, 7),
      gdst(device, as_floats(before), {uint32_t((bytes + 3) / 4)}, 6);
  Recording rec(device);
  render::record_rgba_to_yuv420(rec, gsrc.tensor().range(), gdst.tensor().range(), width, height,
                                area);
  rec.submit();
  std::vector<float> got_words = gdst.read();
  std::vector<uint8_t> got(got_words.size() * 4);
  std::memcpy(got.data(), got_words.data(), got.size());

  // Expected: the 8x2 blocks under the area converted, every other byte as it was.
  std::vector<uint8_t> want = before;
  if (!area.empty()) {
    uint32_t x0 = area.x / 8 * 8, x1 = (area.x + area.width + 7) / 8 * 8;
    uint32_t y0 = area.y / 2 * 2, y1 = (area.y + area.height + 1) / 2 * 2;
    render::reference::rgba_to_yuv420(rgba, width, height, {x0, y0, x1 - x0, y1 - y0}, want);
  }
  std::vector<float> gpu(got.begin(), got.begin() + bytes);
  std::vector<double> ref(want.begin(), want.end());
  return compare(gpu, ref, tol);
}

}  // namespace

std::vector<Case> yuv420_cases() {
  struct Shape {
    uint32_t width, height;
    render::PixelRect area;
  };
  const Shape shapes[] = {
      {8, 2, {0, 0, 8, 2}},       {8, 6, {3, 2, 1, 1}},       {24, 4, {0, 0, 24, 4}},
      {136, 66, {0, 0, 136, 66}}, {136, 66, {9, 7, 100, 33}}, {64, 48, {63, 46, 1, 2}},
      {264, 18, {0, 0, 264, 2}},  {96, 32, {4, 4, 0, 7}},     {1080, 64, {101, 10, 700, 47}}};
  std::vector<Case> cases;
  uint32_t seed = 950;
  for (const Shape& s : shapes) {
    uint32_t case_seed = seed++;
    std::string name = std::to_string(s.width) + "x" + std::to_string(s.height) + " area " +
                       std::to_string(s.area.x) + "," + std::to_string(s.area.y) + " " +
                       std::to_string(s.area.width) + "x" + std::to_string(s.area.height);
    cases.push_back(
        {"rgba_to_yuv420", name, {0, 1e-9}, [s, case_seed](Device& d, const Tolerance& t) {
           return run_yuv420(d, s.width, s.height, s.area, case_seed, t);
         }});
  }
  return cases;
}

}  // namespace vkg::conformance
