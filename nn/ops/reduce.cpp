#include "nn/ops/reduce.h"

#include <algorithm>
#include <stdexcept>

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/reduce_partials_push.h"

namespace vkg::nn {

uint32_t reduction_splits(const Device& device, const KernelChoices& kernels, uint64_t groups,
                          uint64_t terms, uint64_t min_terms) {
  if (kernels.reduction_splits)
    return static_cast<uint32_t>(
        std::clamp<uint64_t>(*kernels.reduction_splits, 1, std::max<uint64_t>(terms, 1)));
  // lavapipe runs one workgroup per thread at a time: two per core balance the load (more
  // only add partial sums and a dispatch, measured slower); a GPU wants many in flight.
  uint64_t target = device.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU ? 4 : 128;
  if (groups >= target || terms < 2 * min_terms) return 1;
  uint64_t splits = std::min((target + groups - 1) / groups, terms / min_terms);
  return static_cast<uint32_t>(std::max<uint64_t>(splits, 1));
}

void record_reduce_partials(Recording& rec, const Buffer& partials, uint32_t splits,
                            const Tensor& out, const char* label, bool add) {
  if (uint64_t(splits) * out.numel() * 4 > partials.size())
    throw std::invalid_argument(std::string(label) + ": " + std::to_string(splits) +
                                " partial sums of " + out.shape_string() +
                                " overrun the scratch buffer");
  shader::ReducePartialsPush push{out.numel(), splits, 0};
  launch(rec, "reduce_partials.comp",
         {{BufferRange(partials, 0, uint64_t(splits) * out.numel() * 4), Binding::TexelFloat},
          {out, Binding::ReadWrite, &push.offset_out}},
         {add}, push, grid_stride_groups(rec.device(), out.numel()), label);
}

}  // namespace vkg::nn
