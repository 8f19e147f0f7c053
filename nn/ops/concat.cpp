#include "nn/ops/concat.h"

#include <algorithm>

#include "nn/ops/launch.h"
#include "runtime/device.h"

namespace vkg::nn {
namespace {

struct RowCopy {
  uint32_t rows, row_length;
  uint32_t src_offset, src_stride, dst_offset, dst_stride;
};

// The bytes a row copy touches in one of its tensors: from its first row's start to its last
// row's end. For a batch of one this is just the part's slice of y, so copies into disjoint
// slices need no barrier between them.
BufferRange rows_range(const Buffer& buffer, uint32_t offset, uint32_t stride, const RowCopy& c) {
  if (c.rows == 0 || c.row_length == 0) return {buffer, uint64_t(offset) * 4, 0};
  uint64_t first = offset, end = uint64_t(offset) + uint64_t(c.rows - 1) * stride + c.row_length;
  return {buffer, first * 4, (end - first) * 4};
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
    uint32_t slice = whole.offset + first * inner;
    if (to_whole)
      copies.push_back({whole.dim(0), row, part.offset, row, slice, whole_row});
    else
      copies.push_back({whole.dim(0), row, slice, whole_row, part.offset, row});
    first += part.dim(1);
  }
  return copies;
}

}  // namespace

void record_concat(Recording& rec, const std::vector<Tensor>& parts, const Tensor& y) {
  std::vector<RowCopy> copies = plan("concat", parts, y, true);
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"concat.comp", {Binding::Read, Binding::ReadWrite}, {false}, sizeof(RowCopy)});
  for (size_t i = 0; i < parts.size(); ++i) {
    const RowCopy& c = copies[i];
    rec.dispatch(pipeline, {parts[i].range(), rows_range(*y.buffer, c.dst_offset, c.dst_stride, c)},
                 grid_stride_groups(uint64_t(parts[i].numel())), c, "concat");
  }
}

void record_split(Recording& rec, const Tensor& y, const std::vector<Tensor>& parts,
                  bool accumulate) {
  std::vector<RowCopy> copies = plan("split", parts, y, false);
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"concat.comp", {Binding::Read, Binding::ReadWrite}, {accumulate}, sizeof(RowCopy)});
  for (size_t i = 0; i < parts.size(); ++i) {
    const RowCopy& c = copies[i];
    rec.dispatch(pipeline, {rows_range(*y.buffer, c.src_offset, c.src_stride, c), parts[i].range()},
                 grid_stride_groups(uint64_t(parts[i].numel())), c, "split");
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
  struct {
    uint32_t rows, time, offset_x, offset_y;
  } push{x.numel(), y.dim(2), x.offset, y.offset};
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"repeat.comp", {Binding::Read, Binding::Write}, {}, sizeof(push)});
  rec.dispatch(pipeline, {x.range(), y.range()}, grid_stride_groups(uint64_t(y.numel())), push,
               "repeat_time");
}

void record_repeat_time_backward(Recording& rec, const Tensor& dy, const Tensor& dx,
                                 bool accumulate) {
  if (dy.rank() != 3)
    throw std::invalid_argument("repeat_time_backward: dy has shape " + dy.shape_string() +
                                ", expected N x C x T");
  expect_shape("repeat_time_backward", "dx", dx, {dy.dim(0), dy.dim(1)});
  struct {
    uint32_t rows, time, offset_dy, offset_dx;
  } push{dx.numel(), dy.dim(2), dy.offset, dx.offset};
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"repeat_backward.comp", {Binding::Read, Binding::ReadWrite}, {accumulate}, sizeof(push)});
  rec.dispatch(pipeline, {dy.range(), dx.range()}, grid_stride_groups(uint64_t(dx.numel())), push,
               "repeat_time_backward");
}

}  // namespace vkg::nn
