// The training losses: value and gradient (weighted, accumulated onto an existing
// gradient) against the double reference, over batch 1 and 3, channels 1..257 and lengths
// 1..128. Inputs keep every L1 difference away from 0, where the gradient jumps.
#include <cmath>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/loss.h"
#include "nn/reference/loss.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

enum class Kind { L1, Mse, Velocity, FirstFrame, Generator, Discriminator };

const char* kernel_name(Kind k) {
  switch (k) {
    case Kind::L1:
      return "l1_loss";
    case Kind::Mse:
      return "mse_loss";
    case Kind::Velocity:
      return "velocity_l1_loss";
    case Kind::FirstFrame:
      return "first_frame_l1_loss";
    case Kind::Generator:
      return "lsgan_generator_loss";
    case Kind::Discriminator:
      return "lsgan_discriminator_loss";
  }
  return "";
}

// target = pred + d with |d| in [0.05, 1]: every L1 difference is well away from 0.
std::vector<float> offset_target(const std::vector<float>& pred, uint32_t seed) {
  std::vector<float> d = random_floats(pred.size(), seed, 0.05f, 1.0f);
  std::vector<float> sign = random_floats(pred.size(), seed + 1);
  std::vector<float> t(pred.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = pred[i] + (sign[i] < 0 ? -d[i] : d[i]);
  return t;
}

// A target whose frame-to-frame velocity differs from pred's by at least 0.05 per step.
std::vector<float> velocity_target(const std::vector<float>& pred, uint32_t time, uint32_t seed) {
  std::vector<float> step = offset_target(std::vector<float>(pred.size(), 0.0f), seed);
  std::vector<float> t(pred.size());
  for (size_t i = 0; i < t.size(); ++i)
    t[i] = i % time == 0 ? pred[i] + step[i] : t[i - 1] + (pred[i] - pred[i - 1]) + step[i];
  return t;
}

Result run(Device& device, Kind kind, const std::vector<uint32_t>& shape, const Tolerance& tol) {
  uint32_t n = shape[0], c = shape[1], time = shape[2];
  size_t count = size_t(n) * c * time;
  const float weight = 0.7f;
  std::vector<float> pred = random_floats(count, uint32_t(count) + uint32_t(kind), -2.0f, 2.0f);
  std::vector<float> prior = random_floats(count, uint32_t(count) + 9);
  std::vector<float> target;
  std::vector<uint32_t> target_shape = shape;
  if (kind == Kind::L1 || kind == Kind::Mse) target = offset_target(pred, 3);
  if (kind == Kind::Velocity) target = velocity_target(pred, time, 4);
  if (kind == Kind::FirstFrame) {
    std::vector<float> first(size_t(n) * c);
    for (size_t r = 0; r < first.size(); ++r) first[r] = pred[r * time];
    target = offset_target(first, 5);
    target_shape = {n, c};
  }
  // The discriminator's second input, D(fake), and its gradient.
  std::vector<float> fake = random_floats(count, uint32_t(count) + 11, -2.0f, 2.0f);
  std::vector<float> prior_fake = random_floats(count, uint32_t(count) + 12);

  Placed gp(device, pred, shape), gg(device, prior, shape, 2),
      value(device, std::vector<float>{-9.0f}, {1}, 4);
  Placed gt(device, target.empty() ? std::vector<float>(1) : target,
            target.empty() ? std::vector<uint32_t>{1} : target_shape, 5);
  Placed gf(device, fake, shape, 6), ggf(device, prior_fake, shape, 1);
  Recording rec(device);
  switch (kind) {
    case Kind::L1:
      nn::record_l1_loss(rec, gp.tensor(), gt.tensor(), value.tensor(), gg.tensor(), weight);
      break;
    case Kind::Mse:
      nn::record_mse_loss(rec, gp.tensor(), gt.tensor(), value.tensor(), gg.tensor(), weight);
      break;
    case Kind::Velocity:
      nn::record_velocity_l1_loss(rec, gp.tensor(), gt.tensor(), value.tensor(), gg.tensor(),
                                  weight);
      break;
    case Kind::FirstFrame:
      nn::record_first_frame_l1_loss(rec, gp.tensor(), gt.tensor(), value.tensor(), gg.tensor(),
                                     weight);
      break;
    case Kind::Generator:
      nn::record_lsgan_generator_loss(rec, gp.tensor(), value.tensor(), gg.tensor(), weight);
      break;
    case Kind::Discriminator:
      nn::record_lsgan_discriminator_loss(rec, gp.tensor(), gf.tensor(), value.tensor(),
                                          gg.tensor(), ggf.tensor(), weight);
      break;
  }
  rec.submit();

  std::vector<double> p = widen(pred), t = widen(target);
  nn::reference::LossResult want;
  std::vector<double> want_fake;
  switch (kind) {
    case Kind::L1:
      want = nn::reference::l1_loss(p, t);
      break;
    case Kind::Mse:
      want = nn::reference::mse_loss(p, t);
      break;
    case Kind::Velocity:
      want = nn::reference::velocity_l1_loss(p, t, time);
      break;
    case Kind::FirstFrame:
      want = nn::reference::first_frame_l1_loss(p, t, time);
      break;
    case Kind::Generator:
      want = nn::reference::lsgan_generator_loss(p);
      break;
    case Kind::Discriminator: {
      auto d = nn::reference::lsgan_discriminator_loss(p, widen(fake));
      want = {d.value, d.grad_real};
      want_fake = d.grad_fake;
      break;
    }
  }
  auto accumulated = [&](std::vector<double> g, const std::vector<float>& base) {
    for (size_t i = 0; i < g.size(); ++i) g[i] = base[i] + weight * g[i];
    return g;
  };
  // Every term of the losses is non-negative, so the value carries no cancellation.
  Result r = compare(value.read(), std::vector<double>{want.value}, tol);
  r.merge(compare(gg.read(), accumulated(want.grad, prior), tol));
  if (kind == Kind::Discriminator)
    r.merge(compare(ggf.read(), accumulated(want_fake, prior_fake), tol));
  return r;
}

}  // namespace

std::vector<Case> loss_cases() {
  const std::vector<std::vector<uint32_t>> shapes = {
      {1, 1, 2}, {3, 13, 7}, {3, 35, 128}, {1, 257, 65}, {3, 1, 64}, {1, 3, 1}, {3, 32, 2}};
  // fp32 rounding of these sums stays below 1e-6 of their scale (observed 1-4e-7); 1e-5
  // leaves room for other devices yet fails a changed epsilon or a dropped term.
  const Tolerance tol{1e-7, 1e-5};
  std::vector<Case> cases;
  for (Kind kind : {Kind::L1, Kind::Mse, Kind::Velocity, Kind::FirstFrame, Kind::Generator,
                    Kind::Discriminator})
    for (const auto& shape : shapes) {
      if (kind == Kind::Velocity && shape[2] < 2) continue;
      cases.push_back(
          {kernel_name(kind), shape_name(shape), tol,
           [kind, shape](Device& d, const Tolerance& t) { return run(d, kind, shape, t); }});
    }
  return cases;
}

}  // namespace vkg::conformance
