#include "runtime/reference/fill.h"

#include <algorithm>

namespace vkg::reference {

void fill(std::vector<float>& data, float value, uint32_t offset, uint32_t count) {
  std::fill_n(data.begin() + offset, count, value);
}

}  // namespace vkg::reference
