#pragma once
#include <cstdint>
#include <vector>

namespace vkg::reference {

void fill(std::vector<float>& data, float value, uint32_t offset, uint32_t count);

}  // namespace vkg::reference
