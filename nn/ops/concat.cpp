#include "nn/ops/concat.h"

#include <algorithm>

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/concat_push.h"
#include "shaders/common/repeat_push.h"

namespace vkg::nn {
namespace {

// concat.comp's grid: x covers a row in quads, y walks the rows (the shader loops over any
// beyond the grid), together as many groups as a grid-stride pass over all the rows gets.
Groups row_copy_groups(const Device& device, const shader::ConcatPush& c) {
  uint64_t quads = (uint64_t(c.row_length) + 3) / 4;
  uint32_t budget = grid_stride_groups(device, quads * c.rows).x;
  uint32_t x = std::min(budget, grid_stride_groups(device, quads).x);
  uint32_t rows = std::clamp<uint32_t>(c.rows, 1, 65535);
  return {x, std::clamp<uint32_t>(budget / x, 1, rows)};
}

// One part's copy; src_offset and dst_offset count from the whole's and the part's first
// elements until launch() makes them binding-relative.
using RowCopy = shader::ConcatPush;

// The bytes a row copy touches in the whole (y): from its first row's start to its last row's
// end. For a batch of one this is just the part's slice of y, so copies into disjoint slices
// need no barrier between them.
BufferRange rows_range(const Tensor& whole, uint32_t offset, uint32_t stride, const RowCopy& c) {
  uint64_t first = uint64_t(whole.offset) + offset;
  if (c.rows == 0 || c.row_length == 0) return {*whole.buffer, first * 4, 0};
  uint64_t end = first + uint64_t(c.rows - 1) * stride + c.row_length;
  return {*whole.buffer, first * 4, (end - first) * 4};
}

// Checks that the parts stack along dim 1 into `whole` and returns, per part, the copy
// between its rows (C_i * inner) and its slice of the whole's rows (C * inner).
std::vector<RowCopy> plan(const char* op, const std::vector<Tensor>& parts, const Tensor& whole,
                          bool to_whole) {
  if (parts.empty()) throw std::invalid_argument(std::string(op) + ": no parts");
  if (whole.rank() < 2)
    throw std::invalid_argument(std::string(op) + ": y has shape " + whole.shape_string() +
                                ", expected N x C x ...");
  uint32_t inner = whole.numel() / std::max(1u, whole.dim(0) * whole.dim(1));
  uint32_t channels = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string name = "part " + std::to_string(i);
    if (parts[i].rank() != whole.rank())
      throw std::invalid_argument(std::string(op) + ": " + name + " has shape " +
                                  parts[i].shape_string() + ", y has shape " +
                                  whole.shape_string() + "; they may differ in dim 1 only");
    std::vector<uint32_t> want = whole.shape;
    want[1] = parts[i].dim(1);
    expect_shape(op, name.c_str(), parts[i], want);
    channels += parts[i].dim(1);
  }
  if (channels != whole.dim(1))
    throw std::invalid_argument(std::string(op) + ": parts have " + std::to_string(channels) +
                                " channels in all, y has " + std::to_string(whole.dim(1)));
  std::vector<RowCopy> copies;
  uint32_t first = 0;
  uint32_t whole_row = whole.dim(1) * inner;
  for (const Tensor& part : parts) {
    uint32_t row = part.dim(1) * inner;
    uint32_t slice = first * inner;
    if (to_whole)
      copies.push_back({whole.dim(0), row, 0, row, slice, whole_row});
    else
      copies.push_back({whole.dim(0), row, slice, whole_row, 0, row});
    first += part.dim(1);
  }
  return copies;
}

}  // namespace

void record_concat(Recording& rec, const std::vector<Tensor>& parts, const Tensor& y) {
  std::vector<RowCopy> copies = plan("concat", parts, y, true);
  for (size_t i = 0; i < parts.size(); ++i) {
    RowCopy& c = copies[i];
    launch(rec, "concat.comp",
           {{parts[i], Binding::TexelFloat4, &c.src_offset},
            {rows_range(y, c.dst_offset, c.dst_stride, c), Binding::ReadWrite, &c.dst_offset}},
           {false}, c, row_copy_groups(rec.device(), c), "concat");
  }
}

void record_split(Recording& rec, const Tensor& y, const std::vector<Tensor>& parts,
                  bool accumulate) {
  std::vector<RowCopy> copies = plan("split", parts, y, false);
  for (size_t i = 0; i < parts.size(); ++i) {
    RowCopy& c = copies[i];
    launch(rec, "concat.comp",
           {{rows_range(y, c.src_offset, c.src_stride, c), Binding::TexelFloat4, &c.src_offset},
            {parts[i], Binding::ReadWrite, &c.dst_offset}},
           {accumulate}, c, row_copy_groups(rec.device(), c), "split");
  }
}

void record_repeat_time(Recording& rec, const Tensor& x, const Tensor& y) {
  if (x.rank() != 2)
    throw std::invalid_argument("repeat_time: x has shape " + x.shape_string() +
                                ", expected N x C");
  if (y.rank() != 3 || y.dim(0) != x.dim(0) || y.dim(1) != x.dim(1))
    throw std::invalid_argument("repeat_time: y has shape " + y.shape_string() + ", expected [" +
                                std::to_string(x.dim(0)) + ", " + std::to_string(x.dim(1)) +
                                ", T]");
  shader::RepeatPush push{x.numel(), y.dim(2), 0, 0};
  launch(rec, "repeat.comp",
         {{x, Binding::TexelFloat, &push.offset_src}, {y, Binding::Write, &push.offset_dst}}, {},
         push, grid_stride_groups(rec.device(), uint64_t(y.numel())), "repeat_time");
}

void record_repeat_time_backward(Recording& rec, const Tensor& dy, const Tensor& dx,
                                 bool accumulate) {
  if (dy.rank() != 3)
    throw std::invalid_argument("repeat_time_backward: dy has shape " + dy.shape_string() +
                                ", expected N x C x T");
  expect_shape("repeat_time_backward", "dx", dx, {dy.dim(0), dy.dim(1)});
  shader::RepeatPush push{dx.numel(), dy.dim(2), 0, 0};
  launch(rec, "repeat_backward.comp",
         {{dy, Binding::TexelFloat, &push.offset_src}, {dx, Binding::ReadWrite, &push.offset_dst}},
         {accumulate}, push, grid_stride_groups(rec.device(), uint64_t(dx.numel())),
         "repeat_time_backward");
}

}  // namespace vkg::nn
