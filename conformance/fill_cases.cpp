#include "conformance/families.h"
#include "runtime/fill.h"
#include "runtime/reference/fill.h"

namespace vkg::conformance {

std::vector<Case> fill_cases() {
  std::vector<Case> cases;
  // Counts around the 256-wide workgroup and past the 1024-group cap (grid-stride loop).
  for (uint32_t count : {1u, 7u, 255u, 256u, 257u, 1000u, 300000u})
    for (uint32_t offset : {0u, 3u}) {
      cases.push_back({"fill",
                       "count=" + std::to_string(count) + " offset=" + std::to_string(offset),
                       Tolerance{0, 0}, [count, offset](Device& device, const Tolerance& tol) {
                         std::vector<float> data = random_floats(count + offset + 5, count);
                         Buffer buffer = Buffer::of<float>(device, data);
                         Recording rec(device);
                         record_fill(rec, buffer, 2.5f, offset, count);
                         rec.submit();
                         std::vector<float> got = buffer.download<float>();
                         reference::fill(data, 2.5f, offset, count);
                         return compare(got, std::vector<double>(data.begin(), data.end()), tol);
                       }});
    }
  return cases;
}

}  // namespace vkg::conformance
