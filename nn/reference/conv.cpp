#include "nn/reference/conv.h"

#include <cmath>
#include <utility>

namespace vkg::nn::reference {
namespace {

// Calls term(y_index, x_index, w_index) for every product w * x that a convolution adds
// into y: ih = oh * stride - pad + kh inside the input.
template <typename Term>
void conv_terms(const ConvShape& s, Term term) {
  for (uint32_t n = 0; n < s.n; ++n)
    for (uint32_t o = 0; o < s.o; ++o)
      for (uint32_t oh = 0; oh < s.oh; ++oh)
        for (uint32_t ow = 0; ow < s.ow; ++ow) {
          size_t yi = ((size_t(n) * s.o + o) * s.oh + oh) * s.ow + ow;
          for (uint32_t c = 0; c < s.c; ++c)
            for (uint32_t kh = 0; kh < s.kh; ++kh) {
              int64_t ih = int64_t(oh) * s.stride_h - s.pad_top + kh;
              if (ih < 0 || ih >= s.h) continue;
              for (uint32_t kw = 0; kw < s.kw; ++kw) {
                int64_t iw = int64_t(ow) * s.stride_w - s.pad_left + kw;
                if (iw < 0 || iw >= s.w) continue;
                size_t xi = ((size_t(n) * s.c + c) * s.h + ih) * s.w + iw;
                size_t wi = ((size_t(o) * s.c + c) * s.kh + kh) * s.kw + kw;
                term(yi, xi, wi);
              }
            }
        }
}

// The same for a transposed convolution: every input element x[n][c][iy][ix] scatters
// x * w[c][o][kh][kw] into y[n][o][iy * stride - pad + kh][...] where that lies inside y.
template <typename Term>
void conv_transpose_terms(const ConvShape& s, Term term) {
  for (uint32_t n = 0; n < s.n; ++n)
    for (uint32_t c = 0; c < s.c; ++c)
      for (uint32_t iy = 0; iy < s.h; ++iy)
        for (uint32_t ix = 0; ix < s.w; ++ix) {
          size_t xi = ((size_t(n) * s.c + c) * s.h + iy) * s.w + ix;
          for (uint32_t o = 0; o < s.o; ++o)
            for (uint32_t kh = 0; kh < s.kh; ++kh) {
              int64_t oy = int64_t(iy) * s.stride_h - s.pad_top + kh;
              if (oy < 0 || oy >= s.oh) continue;
              for (uint32_t kw = 0; kw < s.kw; ++kw) {
                int64_t ox = int64_t(ix) * s.stride_w - s.pad_left + kw;
                if (ox < 0 || ox >= s.ow) continue;
                size_t yi = ((size_t(n) * s.o + o) * s.oh + oy) * s.ow + ox;
                size_t wi = ((size_t(c) * s.o + o) * s.kh + kh) * s.kw + kw;
                term(yi, xi, wi);
              }
            }
        }
}

// Sums the product `product(yi, xi, wi)` of every term into out[index(yi, xi, wi)], with
// the sum of the products' magnitudes beside it (the scale of the rounding error).
template <typename Terms, typename Index, typename Product>
std::pair<std::vector<double>, std::vector<double>> sum_terms(const ConvShape& s, size_t size,
                                                              Terms terms, Index index,
                                                              Product product) {
  std::vector<double> out(size, 0.0), mag(size, 0.0);
  terms(s, [&](size_t yi, size_t xi, size_t wi) {
    size_t at = index(yi, xi, wi);
    double v = product(yi, xi, wi);
    out[at] += v;
    mag[at] += std::abs(v);
  });
  return {std::move(out), std::move(mag)};
}

// Forward: y = sum of terms + bias.
template <typename T, typename Terms>
std::vector<double> forward(const ConvShape& s, std::span<const T> x, std::span<const T> w,
                            std::span<const T> bias, std::vector<double>* scale, Terms terms) {
  auto [y, mag] = sum_terms(
      s, s.y_size(), terms, [](size_t yi, size_t, size_t) { return yi; },
      [&](size_t, size_t xi, size_t wi) { return double(w[wi]) * double(x[xi]); });
  if (!bias.empty())
    for (size_t i = 0; i < y.size(); ++i) {
      double b = bias[(i / (size_t(s.oh) * s.ow)) % s.o];
      y[i] += b;
      mag[i] += std::abs(b);
    }
  if (scale) *scale = std::move(mag);
  return y;
}

// Backward to x: dx[xi] = sum over terms of dy[yi] * w[wi].
template <typename T, typename Terms>
std::vector<double> backward_data(const ConvShape& s, std::span<const T> dy, std::span<const T> w,
                                  std::vector<double>* scale, Terms terms) {
  auto [dx, mag] = sum_terms(
      s, s.x_size(), terms, [](size_t, size_t xi, size_t) { return xi; },
      [&](size_t yi, size_t, size_t wi) { return double(dy[yi]) * double(w[wi]); });
  if (scale) *scale = std::move(mag);
  return dx;
}

// Backward to w: dw[wi] = sum over terms of dy[yi] * x[xi].
template <typename T, typename Terms>
std::vector<double> backward_weight(const ConvShape& s, std::span<const T> x, std::span<const T> dy,
                                    std::vector<double>* scale, Terms terms) {
  auto [dw, mag] = sum_terms(
      s, s.w_size(), terms, [](size_t, size_t, size_t wi) { return wi; },
      [&](size_t yi, size_t xi, size_t) { return double(dy[yi]) * double(x[xi]); });
  if (scale) *scale = std::move(mag);
  return dw;
}

struct ConvTerms {
  template <typename Term>
  void operator()(const ConvShape& s, Term term) const {
    conv_terms(s, term);
  }
};
struct ConvTransposeTerms {
  template <typename Term>
  void operator()(const ConvShape& s, Term term) const {
    conv_transpose_terms(s, term);
  }
};

}  // namespace

ConvShape conv2d_shape(uint32_t n, uint32_t c, uint32_t h, uint32_t w, uint32_t o, uint32_t kh,
                       uint32_t kw, const Conv2dParams& p) {
  ConvShape s;
  s.n = n;
  s.c = c;
  s.h = h;
  s.w = w;
  s.o = o;
  s.kh = kh;
  s.kw = kw;
  s.oh = conv_output_size(h, kh, p.stride_h, p.pad_top, p.pad_bottom);
  s.ow = conv_output_size(w, kw, p.stride_w, p.pad_left, p.pad_right);
  s.stride_h = p.stride_h;
  s.stride_w = p.stride_w;
  s.pad_top = p.pad_top;
  s.pad_left = p.pad_left;
  return s;
}

ConvShape conv1d_shape(uint32_t n, uint32_t c, uint32_t t, uint32_t o, uint32_t k,
                       const Conv1dParams& p) {
  return conv2d_shape(n, c, 1, t, o, 1, k, {1, p.stride, 0, 0, p.pad_left, p.pad_right});
}

ConvShape conv_transpose1d_shape(uint32_t n, uint32_t i, uint32_t l, uint32_t o, uint32_t k,
                                 const ConvTranspose1dParams& p) {
  ConvShape s;
  s.n = n;
  s.c = i;
  s.w = l;
  s.o = o;
  s.kw = k;
  s.ow = conv_transpose_output_size(l, k, p.stride, p.padding);
  s.stride_w = p.stride;
  s.pad_left = p.padding;
  return s;
}

ConvShape linear_shape(uint32_t n, uint32_t i, uint32_t o) {
  ConvShape s;
  s.n = n;
  s.c = i;
  s.o = o;
  return s;
}

template <typename T>
std::vector<double> conv(const ConvShape& s, std::span<const T> x, std::span<const T> w,
                         std::span<const T> bias, std::vector<double>* scale) {
  return forward(s, x, w, bias, scale, ConvTerms{});
}
template <typename T>
std::vector<double> conv_backward_data(const ConvShape& s, std::span<const T> dy,
                                       std::span<const T> w, std::vector<double>* scale) {
  return backward_data(s, dy, w, scale, ConvTerms{});
}
template <typename T>
std::vector<double> conv_backward_weight(const ConvShape& s, std::span<const T> x,
                                         std::span<const T> dy, std::vector<double>* scale) {
  return backward_weight(s, x, dy, scale, ConvTerms{});
}
template <typename T>
std::vector<double> conv_transpose(const ConvShape& s, std::span<const T> x, std::span<const T> w,
                                   std::span<const T> bias, std::vector<double>* scale) {
  return forward(s, x, w, bias, scale, ConvTransposeTerms{});
}
template <typename T>
std::vector<double> conv_transpose_backward_data(const ConvShape& s, std::span<const T> dy,
                                                 std::span<const T> w, std::vector<double>* scale) {
  return backward_data(s, dy, w, scale, ConvTransposeTerms{});
}
template <typename T>
std::vector<double> conv_transpose_backward_weight(const ConvShape& s, std::span<const T> x,
                                                   std::span<const T> dy,
                                                   std::vector<double>* scale) {
  return backward_weight(s, x, dy, scale, ConvTransposeTerms{});
}

template <typename T>
std::vector<double> bias_backward(uint32_t n, uint32_t o, uint32_t t, std::span<const T> dy,
                                  std::vector<double>* scale) {
  std::vector<double> db(o, 0.0), mag(o, 0.0);
  for (uint32_t b = 0; b < n; ++b)
    for (uint32_t c = 0; c < o; ++c)
      for (uint32_t i = 0; i < t; ++i) {
        double v = dy[(size_t(b) * o + c) * t + i];
        db[c] += v;
        mag[c] += std::abs(v);
      }
  if (scale) *scale = std::move(mag);
  return db;
}

#define VKG_CONV_REFERENCE(T)                                                                     \
  template std::vector<double> conv<T>(const ConvShape&, std::span<const T>, std::span<const T>,  \
                                       std::span<const T>, std::vector<double>*);                 \
  template std::vector<double> conv_backward_data<T>(const ConvShape&, std::span<const T>,        \
                                                     std::span<const T>, std::vector<double>*);   \
  template std::vector<double> conv_backward_weight<T>(const ConvShape&, std::span<const T>,      \
                                                       std::span<const T>, std::vector<double>*); \
  template std::vector<double> conv_transpose<T>(const ConvShape&, std::span<const T>,            \
                                                 std::span<const T>, std::span<const T>,          \
                                                 std::vector<double>*);                           \
  template std::vector<double> conv_transpose_backward_data<T>(                                   \
      const ConvShape&, std::span<const T>, std::span<const T>, std::vector<double>*);            \
  template std::vector<double> conv_transpose_backward_weight<T>(                                 \
      const ConvShape&, std::span<const T>, std::span<const T>, std::vector<double>*);            \
  template std::vector<double> bias_backward<T>(uint32_t, uint32_t, uint32_t, std::span<const T>, \
                                                std::vector<double>*);
VKG_CONV_REFERENCE(float)
VKG_CONV_REFERENCE(double)
#undef VKG_CONV_REFERENCE

}  // namespace vkg::nn::reference
