#include "nn/ops/batchnorm.h"

#include <cstdint>

#include "nn/ops/launch.h"
#include "nn/ops/reduce.h"
#include "nn/replicas.h"
#include "runtime/device.h"
#include "runtime/fastdiv.h"
#include "shaders/common/batchnorm_backward_push.h"
#include "shaders/common/batchnorm_push.h"
#include "shaders/common/batchnorm_split_push.h"

namespace vkg::nn {
namespace {

struct Layout {
  uint32_t batch, channels, spatial;
};

// The layout's members every BatchNorm push block starts with.
template <typename Push>
void set_layout(Push& push, const Layout& l) {
  FastDivisor by_spatial = fast_divisor(l.spatial);
  push.batch = l.batch;
  push.channels = l.channels;
  push.spatial = l.spatial;
  push.spatial_multiplier = by_spatial.multiplier;
  push.spatial_shifts = by_spatial.shifts;
}

// N x C x (spatial axes): rank 3 for BatchNorm1d, 4 for BatchNorm2d.
Layout layout_of(const char* op, const Tensor& x) {
  if (x.rank() != 3 && x.rank() != 4)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ", expected N x C x T or N x C x H x W");
  Layout l{x.dim(0), x.dim(1), 1};
  for (uint32_t i = 2; i < x.rank(); ++i) l.spatial *= x.dim(i);
  if (l.batch * l.spatial == 0 || l.channels == 0)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ", which is empty");
  return l;
}

void expect_channels(const char* op, const BatchNormTensors& bn, uint32_t c) {
  expect_shape(op, "gamma", bn.gamma, {c});
  expect_shape(op, "beta", bn.beta, {c});
  expect_shape(op, "running_mean", bn.running_mean, {c});
  expect_shape(op, "running_var", bn.running_var, {c});
}

// Values of a channel each stretch of a split reduction takes at least: 4 per invocation.
constexpr uint64_t kMinStretch = 1024;

// How many stretches a channel's N*S values split into, and how long each is (the last
// may be shorter, none empty).
struct Split {
  uint32_t splits, chunk;
};

// A split costs two more dispatches (and a barrier each) than the one-workgroup-per-channel
// kernel, and elementwise passes of its own, so each channel counts as two workgroups. On
// lavapipe it measured 2-3x slower even for a single channel (the bench's batchnorm rows),
// so CPU drivers keep one workgroup per channel unless a test forces a split; a GPU, which
// wants ~128 workgroups, splits layers of fewer than 64 channels.
Split split_of(const Device& device, const KernelChoices& kernels, const Layout& l) {
  uint32_t count = l.batch * l.spatial;
  bool cpu = device.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  uint64_t min_stretch = cpu ? UINT64_MAX / 4 : kMinStretch;
  uint32_t splits = reduction_splits(device, kernels, uint64_t(2) * l.channels, count, min_stretch);
  uint32_t chunk = (count + splits - 1) / splits;
  return {(count + chunk - 1) / chunk, chunk};
}

shader::BatchNormSplitPush split_push(const Layout& l, const Split& split) {
  shader::BatchNormSplitPush push{};
  set_layout(push, l);
  push.splits = split.splits;
  push.chunk = split.chunk;
  return push;
}

// batchnorm_finalize.comp: the `push.splits` stretches' statistics in `partials` combined per
// channel into `saved` (and, when asked, the running statistics).
void launch_finalize(Recording& rec, const char* op, const Layout& l, const Buffer& partials,
                     const BatchNormTensors& bn, const Tensor& saved,
                     shader::BatchNormSplitPush push, bool update_running) {
  using B = Binding;
  launch(rec, "batchnorm_finalize.comp",
         {{partials, B::TexelFloat},
          {bn.running_mean, B::ReadWrite, &push.offset_mean},
          {bn.running_var, B::ReadWrite, &push.offset_var},
          {saved, B::Write, &push.offset_saved}},
         {update_running}, push, {(l.channels + 63) / 64}, op);
}

// batchnorm_apply.comp: y = gamma * (x - mean) / sigma + beta with the statistics in `saved`.
void launch_apply(Recording& rec, const char* op, const Tensor& x, const Tensor& y,
                  const BatchNormTensors& bn, const Tensor& saved,
                  shader::BatchNormSplitPush push) {
  using B = Binding;
  launch(rec, "batchnorm_apply.comp",
         {{x, B::TexelFloat, &push.offset_x},
          {y, B::Write, &push.offset_y},
          {bn.gamma, B::TexelFloat, &push.offset_gamma},
          {bn.beta, B::TexelFloat, &push.offset_beta},
          {saved, B::TexelFloat, &push.offset_saved}},
         {}, push, grid_stride_groups(rec.device(), x.numel()), op);
}

// The tensors of a BatchNorm backward.
struct BackwardTensors {
  const Tensor &x, &dy, &gamma, &saved, &dx, &dgamma, &dbeta;
};

// batchnorm_backward_apply.comp: dx, dgamma and dbeta from the per-channel sums in `totals`.
void launch_backward_apply(Recording& rec, const char* op, const BackwardTensors& t,
                           const Buffer& totals, bool accumulate, shader::BatchNormSplitPush push) {
  using B = Binding;
  launch(rec, "batchnorm_backward_apply.comp",
         {{t.x, B::TexelFloat, &push.offset_x},
          {t.dy, B::TexelFloat, &push.offset_dy},
          {t.gamma, B::TexelFloat, &push.offset_gamma},
          {t.saved, B::TexelFloat, &push.offset_saved},
          {totals, B::TexelFloat},
          {t.dx, B::ReadWrite, &push.offset_dx},
          {t.dgamma, B::ReadWrite, &push.offset_dgamma},
          {t.dbeta, B::ReadWrite, &push.offset_dbeta}},
         {accumulate}, push, grid_stride_groups(rec.device(), t.x.numel()), op);
}

// Training forward with split statistics: batchnorm_stats.comp per stretch,
// batchnorm_finalize.comp per channel, batchnorm_apply.comp per element.
void record_split_forward(Recording& rec, const char* op, const Layout& l, const Split& split,
                          const Tensor& x, const Tensor& y, const BatchNormTensors& bn,
                          const Tensor& saved, const BatchNormOptions& options) {
  const Buffer& partials = rec.scratch(uint64_t(2) * split.splits * l.channels * 4);
  shader::BatchNormSplitPush push = split_push(l, split);
  push.eps = options.eps;
  push.momentum = options.momentum;
  using B = Binding;
  launch(rec, "batchnorm_stats.comp", {{x, B::TexelFloat, &push.offset_x}, {partials, B::Write}},
         {}, push, {l.channels, split.splits}, op);
  launch_finalize(rec, op, l, partials, bn, saved, push, options.update_running);
  launch_apply(rec, op, x, y, bn, saved, push);
}

// The backward with split sums: batchnorm_backward_sums.comp per stretch, their fixed-order
// totals (reduce_partials.comp), batchnorm_backward_apply.comp per element.
void record_split_backward(Recording& rec, const char* op, const Layout& l, const Split& split,
                           const Tensor& x, const Tensor& dy, const Tensor& gamma,
                           const Tensor& saved, const Tensor& dx, const Tensor& dgamma,
                           const Tensor& dbeta, bool accumulate) {
  const Buffer& partials = rec.scratch(uint64_t(2) * split.splits * l.channels * 4);
  const Buffer& totals = rec.scratch(uint64_t(2) * l.channels * 4);
  shader::BatchNormSplitPush push = split_push(l, split);
  using B = Binding;
  launch(rec, "batchnorm_backward_sums.comp",
         {{x, B::TexelFloat, &push.offset_x},
          {dy, B::TexelFloat, &push.offset_dy},
          {saved, B::TexelFloat, &push.offset_saved},
          {partials, B::Write}},
         {}, push, {l.channels, split.splits}, op);
  record_reduce_partials(rec, partials, split.splits, Tensor(totals, {2 * l.channels}), op, false);
  launch_backward_apply(rec, op, {x, dy, gamma, saved, dx, dgamma, dbeta}, totals, accumulate,
                        push);
}

// Whether BatchNorm's reductions span the ranks of a job.
bool synchronised(const parallel::Communicator* ranks) {
  return ranks && ranks->size() > 1;
}

// The training forward over every rank's values: batchnorm_stats.comp over this rank's
// values of each channel (one stretch), the ranks' stretches gathered on the host into one
// split of `ranks` stretches of equal length, and batchnorm_finalize.comp over that split
// with the job's batch, so the saved and running statistics are those one process would
// compute over the whole batch (up to rounding); batchnorm_apply.comp normalises this rank's
// values with them.
void record_synced_forward(Recording& rec, const char* op, const Layout& l, const Tensor& x,
                           const Tensor& y, const BatchNormTensors& bn, const Tensor& saved,
                           const BatchNormOptions& options) {
  parallel::Communicator& ranks = *options.ranks;
  const uint32_t count = l.batch * l.spatial, r = uint32_t(ranks.size());
  const Buffer& mine = rec.scratch(uint64_t(2) * l.channels * 4);
  const Buffer& all = rec.scratch(uint64_t(2) * r * l.channels * 4);
  shader::BatchNormSplitPush push = split_push(l, {1, count});
  push.eps = options.eps;
  push.momentum = options.momentum;
  using B = Binding;
  launch(rec, "batchnorm_stats.comp", {{x, B::TexelFloat, &push.offset_x}, {mine, B::Write}}, {},
         push, {l.channels, 1}, op);
  const uint32_t c = l.channels;
  record_host_step(
      rec, {Tensor(mine, {2 * c}), Tensor(all, {2 * r * c})},
      [&ranks, c, r](std::span<const std::span<float>> v) {
        // Gathered: per rank its means, then its sums of squared deviations; the finalize
        // reads every stretch's mean, then every stretch's sum.
        std::vector<float> gathered(size_t(2) * r * c);
        ranks.gather_all(v[0], gathered);
        for (uint32_t k = 0; k < r; ++k)
          for (uint32_t i = 0; i < c; ++i) {
            v[1][size_t(k) * c + i] = gathered[size_t(k) * 2 * c + i];
            v[1][size_t(r + k) * c + i] = gathered[size_t(k) * 2 * c + c + i];
          }
      },
      "batchnorm statistics over ranks");
  shader::BatchNormSplitPush job = push;
  job.batch = l.batch * r;
  job.splits = r;
  launch_finalize(rec, op, l, all, bn, saved, job, options.update_running);
  launch_apply(rec, op, x, y, bn, saved, push);
}

// The backward of a synchronised forward: batchnorm_backward_sums.comp over this rank's
// values (one stretch), the sums added over the ranks on the host and divided by their
// number, then batchnorm_backward_apply.comp with this rank's layout. Dividing both the sums
// and the count by the ranks leaves dx as the job's sums make it, and adds 1 / ranks of the
// job's dgamma and dbeta, which the mean over ranks of the gradients sums back.
void record_synced_backward(Recording& rec, const char* op, const Layout& l, const Tensor& x,
                            const Tensor& dy, const Tensor& gamma, const Tensor& saved,
                            const Tensor& dx, const Tensor& dgamma, const Tensor& dbeta,
                            bool accumulate, parallel::Communicator& ranks) {
  const Buffer& totals = rec.scratch(uint64_t(2) * l.channels * 4);
  shader::BatchNormSplitPush push = split_push(l, {1, l.batch * l.spatial});
  using B = Binding;
  launch(rec, "batchnorm_backward_sums.comp",
         {{x, B::TexelFloat, &push.offset_x},
          {dy, B::TexelFloat, &push.offset_dy},
          {saved, B::TexelFloat, &push.offset_saved},
          {totals, B::Write}},
         {}, push, {l.channels, 1}, op);
  record_mean_over_ranks(rec, Tensor(totals, {2 * l.channels}), ranks);
  launch_backward_apply(rec, op, {x, dy, gamma, saved, dx, dgamma, dbeta}, totals, accumulate,
                        push);
}

// batchnorm.comp in training mode (saves the batch statistics and updates the running
// ones) or, with no `saved`, in eval mode (reads the running statistics only).
void dispatch_forward(Recording& rec, const char* op, const Layout& l, const Tensor& x,
                      const Tensor& y, const BatchNormTensors& bn, const BatchNormOptions& options,
                      const Tensor* saved) {
  bool train = saved != nullptr;
  if (train && synchronised(options.ranks))
    return record_synced_forward(rec, op, l, x, y, bn, *saved, options);
  if (train) {
    Split split = split_of(rec.device(), options.kernels, l);
    if (split.splits > 1) return record_split_forward(rec, op, l, split, x, y, bn, *saved, options);
  }
  shader::BatchNormPush push{};
  set_layout(push, l);
  push.eps = options.eps;
  push.momentum = options.momentum;
  using B = Binding;
  // The bindings are declared as the shader declares them, in every mode (eval mode and
  // training without the update only read the running statistics, and the disjoint ranges of
  // layers need no extra barriers); the saved-stats binding is unused in eval mode.
  launch(rec, "batchnorm.comp",
         {{x, B::TexelFloat4, &push.offset_x},
          {y, B::Write, &push.offset_y},
          {bn.gamma, B::TexelFloat, &push.offset_gamma},
          {bn.beta, B::TexelFloat, &push.offset_beta},
          {bn.running_mean, B::ReadWrite, &push.offset_mean},
          {bn.running_var, B::ReadWrite, &push.offset_var},
          {train ? *saved : Tensor(), B::Write, &push.offset_saved}},
         {train, options.update_running}, push, {l.channels}, op);
}

}  // namespace

void record_batchnorm_train(Recording& rec, const Tensor& x, const Tensor& y,
                            const BatchNormTensors& bn, const Tensor& saved,
                            const BatchNormOptions& options) {
  const char* op = "batchnorm_train";
  Layout l = layout_of(op, x);
  expect_shape(op, "y", y, x.shape);
  expect_channels(op, bn, l.channels);
  expect_shape(op, "saved", saved, {2 * l.channels});
  if (l.batch * l.spatial < 2)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ": training needs more than one value per channel");
  dispatch_forward(rec, op, l, x, y, bn, options, &saved);
}

void record_batchnorm_eval(Recording& rec, const Tensor& x, const Tensor& y,
                           const BatchNormTensors& bn, const BatchNormOptions& options) {
  const char* op = "batchnorm_eval";
  Layout l = layout_of(op, x);
  expect_shape(op, "y", y, x.shape);
  expect_channels(op, bn, l.channels);
  dispatch_forward(rec, op, l, x, y, bn, options, nullptr);
}

void record_batchnorm_backward(Recording& rec, const Tensor& x, const Tensor& dy,
                               const Tensor& gamma, const Tensor& saved, const Tensor& dx,
                               const Tensor& dgamma, const Tensor& dbeta, bool accumulate,
                               const KernelChoices& kernels, parallel::Communicator* ranks) {
  const char* op = "batchnorm_backward";
  Layout l = layout_of(op, x);
  expect_shape(op, "dy", dy, x.shape);
  expect_shape(op, "dx", dx, x.shape);
  expect_shape(op, "gamma", gamma, {l.channels});
  expect_shape(op, "saved", saved, {2 * l.channels});
  expect_shape(op, "dgamma", dgamma, {l.channels});
  expect_shape(op, "dbeta", dbeta, {l.channels});
  if (synchronised(ranks))
    return record_synced_backward(rec, op, l, x, dy, gamma, saved, dx, dgamma, dbeta, accumulate,
                                  *ranks);
  Split split = split_of(rec.device(), kernels, l);
  if (split.splits > 1)
    return record_split_backward(rec, op, l, split, x, dy, gamma, saved, dx, dgamma, dbeta,
                                 accumulate);
  shader::BatchNormBackwardPush push{};
  set_layout(push, l);
  using B = Binding;
  launch(rec, "batchnorm_backward.comp",
         {{x, B::TexelFloat4, &push.offset_x},
          {dy, B::TexelFloat4, &push.offset_dy},
          {gamma, B::TexelFloat, &push.offset_gamma},
          {saved, B::TexelFloat, &push.offset_saved},
          {dx, B::ReadWrite, &push.offset_dx},
          {dgamma, B::ReadWrite, &push.offset_dgamma},
          {dbeta, B::ReadWrite, &push.offset_dbeta}},
         {accumulate}, push, {l.channels}, "batchnorm_backward");
}

}  // namespace vkg::nn
