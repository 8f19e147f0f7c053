#pragma once
// CPU references for nn/ops/conv.h, accumulating in double. Every pass is written from the
// definition, a sum of terms y[n][o][oh][ow] += w * x, not from the GPU's mapping. They take
// float (conformance) or double (finite differences) inputs. Where `scale` is given it
// receives the sum of |terms| per output element: the size of its rounding error.
#include <cstdint>
#include <span>
#include <vector>

#include "nn/ops/conv.h"

namespace vkg::nn::reference {

// A Conv2d from x N x C x H x W with weight O x C x KH x KW to y N x O x OH x OW, or a
// ConvTranspose2d from x N x C x H x W with weight C x O x KH x KW to y N x O x OH x OW
// (stride and padding are then the transposed conv's). Conv1d, ConvTranspose1d and Linear
// are the H = 1 (and 1 x 1 kernel) cases.
struct ConvShape {
  uint32_t n = 1, c = 1, h = 1, w = 1;
  uint32_t o = 1, oh = 1, ow = 1;
  uint32_t kh = 1, kw = 1;
  uint32_t stride_h = 1, stride_w = 1;
  uint32_t pad_top = 0, pad_left = 0;

  size_t x_size() const { return size_t(n) * c * h * w; }
  size_t y_size() const { return size_t(n) * o * oh * ow; }
  size_t w_size() const { return size_t(o) * c * kh * kw; }
};

ConvShape conv2d_shape(uint32_t n, uint32_t c, uint32_t h, uint32_t w, uint32_t o, uint32_t kh,
                       uint32_t kw, const Conv2dParams& params);
ConvShape conv1d_shape(uint32_t n, uint32_t c, uint32_t t, uint32_t o, uint32_t k,
                       const Conv1dParams& params);
ConvShape conv_transpose1d_shape(uint32_t n, uint32_t i, uint32_t l, uint32_t o, uint32_t k,
                                 const ConvTranspose1dParams& params);
ConvShape linear_shape(uint32_t n, uint32_t i, uint32_t o);

// Convolution (Conv2d / Conv1d / Linear). An empty bias means none.
template <typename T>
std::vector<double> conv(const ConvShape& s, std::span<const T> x, std::span<const T> w,
                         std::span<const T> bias, std::vector<double>* scale = nullptr);
template <typename T>
std::vector<double> conv_backward_data(const ConvShape& s, std::span<const T> dy,
                                       std::span<const T> w, std::vector<double>* scale = nullptr);
template <typename T>
std::vector<double> conv_backward_weight(const ConvShape& s, std::span<const T> x,
                                         std::span<const T> dy,
                                         std::vector<double>* scale = nullptr);

// Transposed convolution (ConvTranspose1d as H = 1).
template <typename T>
std::vector<double> conv_transpose(const ConvShape& s, std::span<const T> x, std::span<const T> w,
                                   std::span<const T> bias, std::vector<double>* scale = nullptr);
template <typename T>
std::vector<double> conv_transpose_backward_data(const ConvShape& s, std::span<const T> dy,
                                                 std::span<const T> w,
                                                 std::vector<double>* scale = nullptr);
template <typename T>
std::vector<double> conv_transpose_backward_weight(const ConvShape& s, std::span<const T> x,
                                                   std::span<const T> dy,
                                                   std::vector<double>* scale = nullptr);

// db[o] = sum over n and t of dy (N x O x T).
template <typename T>
std::vector<double> bias_backward(uint32_t n, uint32_t o, uint32_t t, std::span<const T> dy,
                                  std::vector<double>* scale = nullptr);

}  // namespace vkg::nn::reference
