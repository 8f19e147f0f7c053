#pragma once
// Split reductions for outputs too few to keep a device busy (weight and bias gradients of
// small layers): the terms of each output are cut into `splits` fixed stretches, one
// workgroup each, whose sums go to a scratch buffer; record_reduce_partials() then adds
// the stretches in split order. No float atomics: a replay gives the same bits.
#include <cstdint>

#include "nn/ops/kernel_choices.h"
#include "nn/tensor.h"

namespace vkg::nn {

// How many splits a reduction gets that would otherwise run as `groups` workgroups, each
// output summing `terms` terms: enough workgroups for the device (4 on a CPU driver, 128 on
// a GPU), no stretch shorter than `min_terms`. 1 = unsplit. A count `kernels` forces is the
// answer (at most the terms) whatever the device.
uint32_t reduction_splits(const Device& device, const KernelChoices& kernels, uint64_t groups,
                          uint64_t terms, uint64_t min_terms);

// out[i] += sum over s < splits of partials[s * out.numel() + i], s ascending (out[i] =
// the sum when `add` is false).
void record_reduce_partials(Recording& rec, const Buffer& partials, uint32_t splits,
                            const Tensor& out, const char* label, bool add = true);

}  // namespace vkg::nn
