// BatchNorm1d/2d training forward (output, saved stats, running stats), eval forward and
// training backward over awkward batch / channel / length combinations, one workgroup per
// channel (batchnorm.comp, batchnorm_backward.comp) and with forced split statistics
// (batchnorm_stats.comp, batchnorm_finalize.comp, batchnorm_apply.comp,
// batchnorm_backward_sums.comp, batchnorm_backward_apply.comp). Inputs have a
// non-zero mean so that a one-pass variance would show its cancellation error.
#include <algorithm>
#include <cmath>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/batchnorm.h"
#include "nn/ops/kernel_choices.h"
#include "nn/reference/batchnorm.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

nn::reference::BatchNormShape layout(const std::vector<uint32_t>& shape) {
  nn::reference::BatchNormShape s{shape[0], shape[1], 1};
  for (size_t i = 2; i < shape.size(); ++i) s.spatial *= shape[i];
  return s;
}

struct Params {
  std::vector<float> gamma, beta, mean, var;
  explicit Params(uint32_t c, uint32_t seed)
      : gamma(random_floats(c, seed, 0.5f, 1.5f)),
        beta(random_floats(c, seed + 1)),
        mean(random_floats(c, seed + 2)),
        var(random_floats(c, seed + 3, 0.5f, 2.0f)) {}
};

Result run_train(Device& device, const std::vector<uint32_t>& shape, bool quads,
                 const nn::KernelChoices& kernels, const Tolerance& tol) {
  auto s = layout(shape);
  uint32_t c = s.channels;
  std::vector<float> x = random_floats(s.size(), s.size() + c, -1.0f, 3.0f);
  Params p(c, c);
  Placed gx(device, x, shape, quads ? 4 : 7),
      gy(device, std::vector<float>(x.size()), shape, quads ? 8 : 7);
  Placed gamma(device, p.gamma, {c}), beta(device, p.beta, {c}, 1), rm(device, p.mean, {c}, 2),
      rv(device, p.var, {c}, 4), saved(device, std::vector<float>(2 * c), {2 * c}, 6);
  Recording rec(device);
  nn::record_batchnorm_train(rec, gx.tensor(), gy.tensor(),
                             {gamma.tensor(), beta.tensor(), rm.tensor(), rv.tensor()},
                             saved.tensor(), {.kernels = kernels});
  rec.submit();
  auto want = nn::reference::batchnorm_train(widen(x), s, widen(p.gamma), widen(p.beta),
                                             widen(p.mean), widen(p.var));
  // Scales from the rounding each output really carries: x - mean is rounded at the size
  // of |x| + |mean|, so a channel whose values lie close together (two values, say) has a
  // variance, invstd and normalised output whose error is that rounding over its spread.
  // cond = (max |x| + |mean|) * invstd is that amplification (about 3 for spread data).
  size_t n = x.size();
  std::vector<double> y_scale(n), saved_scale(2 * c), rm_scale(c), rv_scale(c);
  std::vector<double> mean_abs(c, 0.0), max_abs(c, 0.0);
  auto channel_of = [&](size_t k) { return uint32_t((k / s.spatial) % c); };
  for (size_t k = 0; k < n; ++k) {
    uint32_t ch = channel_of(k);
    mean_abs[ch] += std::abs(x[k]) / (double(s.batch) * s.spatial);
    max_abs[ch] = std::max(max_abs[ch], double(std::abs(x[k])));
  }
  std::vector<double> cond(c);
  const double momentum = nn::BatchNormOptions{}.momentum;
  for (uint32_t ch = 0; ch < c; ++ch) {
    double mean = want.saved[ch], invstd = want.saved[c + ch];
    cond[ch] = (max_abs[ch] + std::abs(mean)) * invstd;
    double var = 1 / (invstd * invstd);  // biased var + eps, near enough for a scale
    double count = double(s.batch) * s.spatial;
    saved_scale[ch] = mean_abs[ch];
    saved_scale[c + ch] = invstd * cond[ch];
    rm_scale[ch] = (1 - momentum) * std::abs(p.mean[ch]) + momentum * mean_abs[ch];
    rv_scale[ch] = (1 - momentum) * p.var[ch] + momentum * var * count / (count - 1) * 2 * cond[ch];
  }
  for (size_t k = 0; k < n; ++k) {
    uint32_t ch = channel_of(k);
    double invstd = want.saved[c + ch], g = std::abs(p.gamma[ch]);
    double xhat = (x[k] - want.saved[ch]) * invstd;
    y_scale[k] = g * invstd * (std::abs(x[k]) + std::abs(want.saved[ch])) +
                 g * std::abs(xhat) * cond[ch] + std::abs(p.beta[ch]);
  }
  Result r = compare(gy.read(), want.y, tol, y_scale);
  r.merge(compare(saved.read(), want.saved, tol, saved_scale));
  r.merge(compare(rm.read(), want.running_mean, tol, rm_scale));
  r.merge(compare(rv.read(), want.running_var, tol, rv_scale));
  return r;
}

Result run_eval(Device& device, const std::vector<uint32_t>& shape, bool quads,
                const Tolerance& tol) {
  auto s = layout(shape);
  uint32_t c = s.channels;
  std::vector<float> x = random_floats(s.size(), s.size() + 2 * c, -1.0f, 3.0f);
  Params p(c, c + 5);
  Placed gx(device, x, shape, quads ? 4 : 7),
      gy(device, std::vector<float>(x.size()), shape, quads ? 8 : 1);
  Placed gamma(device, p.gamma, {c}), beta(device, p.beta, {c}), rm(device, p.mean, {c}),
      rv(device, p.var, {c});
  Recording rec(device);
  nn::record_batchnorm_eval(rec, gx.tensor(), gy.tensor(),
                            {gamma.tensor(), beta.tensor(), rm.tensor(), rv.tensor()});
  rec.submit();
  // x - running_mean is rounded at the size of |x| + |running_mean|.
  std::vector<double> scale(x.size());
  for (size_t k = 0; k < x.size(); ++k) {
    uint32_t ch = uint32_t((k / s.spatial) % c);
    scale[k] = std::abs(p.gamma[ch]) / std::sqrt(p.var[ch] + 1e-5) *
                   (std::abs(x[k]) + std::abs(p.mean[ch])) +
               std::abs(p.beta[ch]);
  }
  Result r = compare(gy.read(),
                     nn::reference::batchnorm_eval(widen(x), s, widen(p.gamma), widen(p.beta),
                                                   widen(p.mean), widen(p.var)),
                     tol, scale);
  // Eval mode must leave the running stats alone.
  r.merge(compare(rm.read(), widen(p.mean), {0, 0}));
  r.merge(compare(rv.read(), widen(p.var), {0, 0}));
  return r;
}

// The backward kernel reads the saved stats of the forward kernel, so both run; the
// reference recomputes the statistics from x in double. dx carries cancellation between
// dy and the two mean terms, so it is judged against the magnitudes of those terms, and
// dgamma / dbeta against the sums of |term|.
Result run_backward(Device& device, const std::vector<uint32_t>& shape, bool accumulate, bool quads,
                    const nn::KernelChoices& kernels, const Tolerance& tol) {
  auto s = layout(shape);
  uint32_t c = s.channels;
  size_t n = s.size();
  std::vector<float> x = random_floats(n, n + 3 * c, -1.0f, 3.0f);
  std::vector<float> dy = random_floats(n, n + 4 * c);
  std::vector<float> prior_dx = random_floats(n, n + 5 * c);
  std::vector<float> prior_dgamma = random_floats(c, c + 6), prior_dbeta = random_floats(c, c + 7);
  Params p(c, c + 9);
  Placed gx(device, x, shape, quads ? 4 : 7), gy(device, std::vector<float>(n), shape),
      gdy(device, dy, shape, quads ? 12 : 5);
  Placed gdx(device, prior_dx, shape, quads ? 16 : 2);
  Placed gamma(device, p.gamma, {c}), beta(device, p.beta, {c}), rm(device, p.mean, {c}),
      rv(device, p.var, {c}), saved(device, std::vector<float>(2 * c), {2 * c});
  Placed dgamma(device, prior_dgamma, {c}, 1), dbeta(device, prior_dbeta, {c}, 4);
  Recording rec(device);
  nn::record_batchnorm_train(rec, gx.tensor(), gy.tensor(),
                             {gamma.tensor(), beta.tensor(), rm.tensor(), rv.tensor()},
                             saved.tensor(), {.kernels = kernels});
  nn::record_batchnorm_backward(rec, gx.tensor(), gdy.tensor(), gamma.tensor(), saved.tensor(),
                                gdx.tensor(), dgamma.tensor(), dbeta.tensor(), accumulate, kernels);
  rec.submit();

  std::vector<double> xd = widen(x), dyd = widen(dy);
  auto want = nn::reference::batchnorm_backward(xd, dyd, s, widen(p.gamma));
  auto fwd = nn::reference::batchnorm_train(xd, s, widen(p.gamma), widen(p.beta), widen(p.mean),
                                            widen(p.var));
  std::vector<double> dx_scale(n), dgamma_scale(c, 0.0), dbeta_scale(c, 0.0);
  std::vector<double> sum_abs_dy(c, 0.0), sum_abs_dy_xhat(c, 0.0);
  auto xhat = [&](uint32_t ch, size_t k) { return (xd[k] - fwd.saved[ch]) * fwd.saved[c + ch]; };
  for (uint32_t b = 0; b < s.batch; ++b)
    for (uint32_t ch = 0; ch < c; ++ch)
      for (uint32_t i = 0; i < s.spatial; ++i) {
        size_t k = (size_t(b) * c + ch) * s.spatial + i;
        sum_abs_dy[ch] += std::abs(dyd[k]);
        sum_abs_dy_xhat[ch] += std::abs(dyd[k] * xhat(ch, k));
      }
  double count = double(s.batch) * s.spatial;
  for (uint32_t b = 0; b < s.batch; ++b)
    for (uint32_t ch = 0; ch < c; ++ch)
      for (uint32_t i = 0; i < s.spatial; ++i) {
        size_t k = (size_t(b) * c + ch) * s.spatial + i;
        dx_scale[k] = std::abs(p.gamma[ch] * fwd.saved[c + ch]) *
                          (std::abs(dyd[k]) + sum_abs_dy[ch] / count +
                           std::abs(xhat(ch, k)) * sum_abs_dy_xhat[ch] / count) +
                      (accumulate ? std::abs(prior_dx[k]) : 0.0);
        if (accumulate) want.dx[k] += prior_dx[k];
      }
  for (uint32_t ch = 0; ch < c; ++ch) {
    want.dgamma[ch] += prior_dgamma[ch];
    want.dbeta[ch] += prior_dbeta[ch];
    dgamma_scale[ch] = sum_abs_dy_xhat[ch] + std::abs(prior_dgamma[ch]);
    dbeta_scale[ch] = sum_abs_dy[ch] + std::abs(prior_dbeta[ch]);
  }
  Result r = compare(gdx.read(), want.dx, tol, dx_scale);
  r.merge(compare(dgamma.read(), want.dgamma, tol, dgamma_scale));
  r.merge(compare(dbeta.read(), want.dbeta, tol, dbeta_scale));
  return r;
}

}  // namespace

std::vector<Case> batchnorm_cases() {
  // N x C x T (BatchNorm1d) covering batch 1 and 3, channels 1..257, lengths 1..128, and
  // N x C x H x W (BatchNorm2d) shapes like the audio encoder's.
  // The last three have one long channel: on a GPU their statistics split into stretches
  // (nn/ops/reduce.h) by themselves.
  const std::vector<std::vector<uint32_t>> shapes = {
      {1, 1, 2},     {3, 1, 1},       {3, 3, 7},    {1, 13, 64},  {3, 32, 65},
      {1, 257, 7},   {3, 257, 128},   {3, 13, 2},   {1, 32, 128}, {3, 3, 7, 5},
      {1, 13, 2, 1}, {3, 32, 64, 13}, {4, 1, 3000}, {2, 1, 1500}, {3, 1, 5, 211}};
  // Shapes run again with 5 forced stretches per channel (uneven, some of one value), so the
  // split kernels run on every device (a CPU driver never splits by itself).
  const std::vector<std::vector<uint32_t>> forced_split_shapes = {
      {1, 1, 2}, {3, 3, 7}, {3, 32, 65}, {3, 3, 7, 5}};
  // fp32 rounding of these sums stays below 1e-6 of their scale (observed 1-4e-7); 1e-5
  // leaves room for other devices yet fails a changed epsilon or a dropped term.
  const Tolerance tol{1e-7, 1e-5};
  std::vector<Case> cases;
  // A spatial size that is a multiple of four with quad-aligned tensors takes the kernels'
  // vec4 path; the odd offsets elsewhere keep every shape on the float path too.
  auto add = [&](const std::vector<uint32_t>& shape, bool quads, uint32_t forced_splits) {
    std::string name = shape_name(shape) + (quads ? " quad-aligned" : "") +
                       (forced_splits ? " split " + std::to_string(forced_splits) : "");
    nn::KernelChoices kernels;
    if (forced_splits) kernels.reduction_splits = forced_splits;
    cases.push_back({"batchnorm_train", name, tol, [=](Device& d, const Tolerance& t) {
                       return run_train(d, shape, quads, kernels, t);
                     }});
    if (!forced_splits)
      cases.push_back({"batchnorm_eval", name, tol, [=](Device& d, const Tolerance& t) {
                         return run_eval(d, shape, quads, t);
                       }});
    for (bool accumulate : {false, true})
      cases.push_back({"batchnorm_backward", name + (accumulate ? " accumulate" : ""), tol,
                       [=](Device& d, const Tolerance& t) {
                         return run_backward(d, shape, accumulate, quads, kernels, t);
                       }});
  };
  for (const auto& shape : shapes) {
    add(shape, false, 0);
    if (shape.back() % 4 == 0) add(shape, true, 0);
  }
  for (const auto& shape : forced_split_shapes) add(shape, false, 5);
  // A training batch of one value per channel is refused, as PyTorch refuses it.
  cases.push_back({"batchnorm_train", "1x4x1 rejected", tol, [](Device& d, const Tolerance&) {
                     Result r;
                     r.elements = 1;
                     Placed x(d, std::vector<float>(4), {1, 4, 1}),
                         y(d, std::vector<float>(4), {1, 4, 1}), v(d, std::vector<float>(4), {4}),
                         s(d, std::vector<float>(8), {8});
                     Recording rec(d);
                     try {
                       nn::record_batchnorm_train(rec, x.tensor(), y.tensor(),
                                                  {v.tensor(), v.tensor(), v.tensor(), v.tensor()},
                                                  s.tensor());
                       r.failures = 1;
                       r.first_failure = "a 1x4x1 training batch was accepted";
                     } catch (const std::invalid_argument&) {
                     }
                     return r;
                   }});
  return cases;
}

}  // namespace vkg::conformance
