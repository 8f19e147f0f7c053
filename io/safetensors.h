#pragma once
// The safetensors format (what PyTorch's `safetensors.torch.load_file` reads): an 8-byte
// little-endian header length N, N bytes of JSON mapping each tensor's name to its dtype,
// shape and [begin, end) byte offsets into the data that follows, and an optional
// "__metadata__" object of string values. The reader accepts exactly what the reference
// loader accepts: known dtypes, sizes that match the shapes, tensors that tile the data
// with no gap or overlap; anything else is an InputError naming the file and the tensor.
// The writer pads the header with spaces to a multiple of 8 bytes so every tensor's data
// is aligned to 8 in the file, as the reference writer does.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkg::io {

class AtomicFile;

struct SafeTensor {
  std::string name;
  std::string dtype;  // "F32", "F64", "I64", "I32", "I16", "I8", "U8", "BOOL", "F16", "BF16"
  std::vector<size_t> shape;
  std::string data;  // little-endian element bytes, row-major

  size_t size() const;  // element count (1 for a scalar of shape [])
};

struct SafeTensors {
  std::vector<SafeTensor> tensors;  // in data order when read, in this order when written
  std::map<std::string, std::string> metadata;

  // nullptr when absent.
  const SafeTensor* find(std::string_view name) const;
  // Throws "<where>: missing tensor '<name>'".
  const SafeTensor& at(std::string_view name, const std::string& where) const;
};

// Bytes per element of a safetensors dtype; 0 for an unknown one.
size_t safetensors_item_size(std::string_view dtype);

SafeTensors parse_safetensors(std::string_view bytes, const std::string& where);
SafeTensors read_safetensors(const std::filesystem::path& path);
std::string serialize_safetensors(const SafeTensors& file);
// Atomic: a temporary file in the destination folder renamed into place.
void write_safetensors(const std::filesystem::path& path, const SafeTensors& file);
// Into an output reserved with io::Outputs, committed with the command's other outputs.
void write_safetensors(AtomicFile& out, const SafeTensors& file);

SafeTensor make_safetensor(std::string name, std::span<const float> values,
                           std::vector<size_t> shape);
SafeTensor make_safetensor(std::string name, std::span<const int64_t> values,
                           std::vector<size_t> shape);

// The values of an F32 tensor of exactly `shape`, all finite; throws naming `where`, the
// tensor and what was expected otherwise.
std::vector<float> read_f32(const SafeTensor& tensor, const std::vector<size_t>& shape,
                            const std::string& where);

}  // namespace vkg::io
