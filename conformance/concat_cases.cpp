// Concatenation and split along channels (rank 2, 3 and 4; split also accumulating, as
// concat's backward), with tensors at odd offsets and quad-aligned (the kernel's vec4 path
// for rows whose ends fall on multiples of four), and repeat over time with its backward.
#include <cmath>
#include <memory>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/concat.h"
#include "nn/reference/concat.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

struct ConcatShape {
  uint32_t batch;
  std::vector<uint32_t> channels;  // per part
  std::vector<uint32_t> inner;     // axes after the channels
  std::vector<uint32_t> with(uint32_t c) const {
    std::vector<uint32_t> s = {batch, c};
    s.insert(s.end(), inner.begin(), inner.end());
    return s;
  }
  uint32_t inner_size() const {
    uint32_t n = 1;
    for (uint32_t d : inner) n *= d;
    return n;
  }
  uint32_t total() const {
    uint32_t c = 0;
    for (uint32_t v : channels) c += v;
    return c;
  }
  std::string name() const {
    std::string s = std::to_string(batch) + "x(";
    for (size_t i = 0; i < channels.size(); ++i) {
      if (i) s += '+';
      s += std::to_string(channels[i]);
    }
    s += ")";
    for (uint32_t d : inner) {
      s += 'x';
      s += std::to_string(d);
    }
    return s;
  }
};

Result run_concat(Device& device, const ConcatShape& s, bool quads, const Tolerance& tol) {
  std::vector<std::vector<float>> host;
  std::vector<std::unique_ptr<Placed>> parts;
  std::vector<nn::Tensor> tensors;
  for (size_t i = 0; i < s.channels.size(); ++i) {
    host.push_back(random_floats(size_t(s.batch) * s.channels[i] * s.inner_size(), 40 + i));
    parts.push_back(std::make_unique<Placed>(device, host.back(), s.with(s.channels[i]),
                                             quads ? 4 * uint32_t(i + 1) : 1 + uint32_t(i)));
    tensors.push_back(parts.back()->tensor());
  }
  Placed y(device, std::vector<float>(size_t(s.batch) * s.total() * s.inner_size()),
           s.with(s.total()), quads ? 8 : 5);
  Recording rec(device);
  nn::record_concat(rec, tensors, y.tensor());
  rec.submit();
  std::vector<std::vector<double>> wide;
  for (const auto& h : host) wide.push_back(widen(h));
  std::vector<std::span<const double>> spans(wide.begin(), wide.end());
  return compare(y.read(),
                 nn::reference::concat_channels(spans, s.channels, s.batch, s.inner_size()), tol);
}

Result run_split(Device& device, const ConcatShape& s, bool accumulate, bool quads,
                 const Tolerance& tol) {
  std::vector<float> whole = random_floats(size_t(s.batch) * s.total() * s.inner_size(), 50);
  Placed y(device, whole, s.with(s.total()), quads ? 4 : 2);
  std::vector<std::vector<float>> priors;
  std::vector<std::unique_ptr<Placed>> parts;
  std::vector<nn::Tensor> tensors;
  for (size_t i = 0; i < s.channels.size(); ++i) {
    priors.push_back(random_floats(size_t(s.batch) * s.channels[i] * s.inner_size(), 60 + i));
    parts.push_back(std::make_unique<Placed>(device, priors.back(), s.with(s.channels[i]),
                                             quads ? 4 * uint32_t(i + 2) : 3 + uint32_t(i)));
    tensors.push_back(parts.back()->tensor());
  }
  Recording rec(device);
  nn::record_split(rec, y.tensor(), tensors, accumulate);
  rec.submit();
  auto want = nn::reference::split_channels(widen(whole), s.channels, s.batch, s.inner_size());
  Result r;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (accumulate)
      for (size_t k = 0; k < want[i].size(); ++k) want[i][k] += priors[i][k];
    r.merge(compare(parts[i]->read(), want[i], tol));
  }
  return r;
}

Result run_repeat(Device& device, uint32_t n, uint32_t c, uint32_t t, const Tolerance& tol) {
  std::vector<float> x = random_floats(size_t(n) * c, n * c + t);
  Placed gx(device, x, {n, c}), gy(device, std::vector<float>(size_t(n) * c * t), {n, c, t}, 4);
  Recording rec(device);
  nn::record_repeat_time(rec, gx.tensor(), gy.tensor());
  rec.submit();
  return compare(gy.read(), nn::reference::repeat_time(widen(x), t), tol);
}

Result run_repeat_backward(Device& device, uint32_t n, uint32_t c, uint32_t t, bool accumulate,
                           const Tolerance& tol) {
  std::vector<float> dy = random_floats(size_t(n) * c * t, n * c * t + 1);
  std::vector<float> prior = random_floats(size_t(n) * c, n * c + 2);
  Placed gdy(device, dy, {n, c, t}, 2), gdx(device, prior, {n, c}, 5);
  Recording rec(device);
  nn::record_repeat_time_backward(rec, gdy.tensor(), gdx.tensor(), accumulate);
  rec.submit();
  std::vector<double> abs_dy(dy.size());
  for (size_t i = 0; i < dy.size(); ++i) abs_dy[i] = std::abs(dy[i]);
  std::vector<double> want = nn::reference::repeat_time_backward(widen(dy), t);
  std::vector<double> scale = nn::reference::repeat_time_backward(abs_dy, t);
  for (size_t i = 0; i < want.size() && accumulate; ++i) {
    want[i] += prior[i];
    scale[i] += std::abs(prior[i]);
  }
  return compare(gdx.read(), want, tol, scale);
}

}  // namespace

std::vector<Case> concat_cases() {
  const std::vector<ConcatShape> shapes = {
      {1, {1, 3}, {7}},     {3, {256, 32}, {128}}, {3, {13, 257}, {2}}, {1, {32, 32}, {65}},
      {3, {3, 1, 13}, {1}}, {1, {256, 256}, {64}}, {3, {13, 7}, {}},    {3, {1, 32}, {7, 5}}};
  const Tolerance exact{0, 0}, tol{1e-7, 1e-6};
  std::vector<Case> cases;
  for (const ConcatShape& s : shapes)
    for (bool quads : {false, true}) {
      std::string name = s.name() + (quads ? " quad-aligned" : "");
      cases.push_back({"concat", name, exact, [s, quads](Device& d, const Tolerance& t) {
                         return run_concat(d, s, quads, t);
                       }});
      for (bool accumulate : {false, true})
        cases.push_back({"split", name + (accumulate ? " accumulate" : ""), tol,
                         [s, accumulate, quads](Device& d, const Tolerance& t) {
                           return run_split(d, s, accumulate, quads, t);
                         }});
    }
  struct Repeat {
    uint32_t n, c, t;
  };
  for (Repeat r :
       {Repeat{1, 1, 1}, {3, 32, 128}, {3, 257, 7}, {1, 13, 65}, {1, 3, 2}, {3, 1, 64}}) {
    std::string name =
        std::to_string(r.n) + "x" + std::to_string(r.c) + " T=" + std::to_string(r.t);
    cases.push_back({"repeat_time", name, exact, [r](Device& d, const Tolerance& t) {
                       return run_repeat(d, r.n, r.c, r.t, t);
                     }});
    for (bool accumulate : {false, true})
      cases.push_back({"repeat_time_backward", name + (accumulate ? " accumulate" : ""), tol,
                       [r, accumulate](Device& d, const Tolerance& t) {
                         return run_repeat_backward(d, r.n, r.c, r.t, accumulate, t);
                       }});
  }
  return cases;
}

}  // namespace vkg::conformance
