#pragma once
#include <cstdint>

#include "runtime/buffer.h"
#include "runtime/recorder.h"

namespace vkg {

// Sets `count` floats of `buffer`, from element `offset`, to `value`.
void record_fill(Recording& rec, const Buffer& buffer, float value, uint32_t offset,
                 uint32_t count);

}  // namespace vkg
