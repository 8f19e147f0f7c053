#include "io/safetensors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "io/atomic_file.h"
#include "io/error.h"

namespace vkg::io {
namespace {

// The reference loader refuses headers over 100 MB; so do we, before reading them.
constexpr uint64_t kMaxHeaderBytes = 100'000'000;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

std::string shape_text(const std::vector<size_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// Element count of `shape`; SIZE_MAX when the product overflows.
size_t checked_count(const std::vector<size_t>& shape) {
  size_t n = 1;
  for (size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<size_t>::max() / d)
      return std::numeric_limits<size_t>::max();
    n *= d;
  }
  return n;
}

struct Entry {
  std::string name;
  std::string dtype;
  std::vector<size_t> shape;
  uint64_t begin = 0, end = 0;
};

uint64_t read_u64(const nlohmann::json& value, const std::string& where, const std::string& what) {
  if (!value.is_number_unsigned()) fail(where, what + " must be a non-negative integer");
  return value.get<uint64_t>();
}

Entry parse_entry(const std::string& name, const nlohmann::json& info, const std::string& where) {
  std::string at = "tensor '" + name + "'";
  if (!info.is_object()) fail(where, at + " is not an object");
  Entry e;
  e.name = name;
  auto dtype = info.find("dtype");
  if (dtype == info.end() || !dtype->is_string()) fail(where, at + " has no dtype string");
  e.dtype = dtype->get<std::string>();
  if (safetensors_item_size(e.dtype) == 0) fail(where, at + " has unknown dtype '" + e.dtype + "'");
  auto shape = info.find("shape");
  if (shape == info.end() || !shape->is_array()) fail(where, at + " has no shape array");
  for (const auto& d : *shape) e.shape.push_back(read_u64(d, where, at + " shape entries"));
  auto offsets = info.find("data_offsets");
  if (offsets == info.end() || !offsets->is_array() || offsets->size() != 2)
    fail(where, at + " needs data_offsets [begin, end]");
  e.begin = read_u64((*offsets)[0], where, at + " data_offsets");
  e.end = read_u64((*offsets)[1], where, at + " data_offsets");
  if (e.end < e.begin) fail(where, at + " has data_offsets ending before they begin");
  size_t count = checked_count(e.shape);
  size_t item = safetensors_item_size(e.dtype);
  if (count == std::numeric_limits<size_t>::max() ||
      count > std::numeric_limits<size_t>::max() / item || count * item != e.end - e.begin)
    fail(where, at + " of shape " + shape_text(e.shape) + " and dtype " + e.dtype + " needs " +
                    (count == std::numeric_limits<size_t>::max() ? std::string("more than 2^64")
                                                                 : std::to_string(count * item)) +
                    " bytes, its data_offsets span " + std::to_string(e.end - e.begin));
  return e;
}

}  // namespace

size_t SafeTensor::size() const {
  return checked_count(shape);
}

const SafeTensor* SafeTensors::find(std::string_view name) const {
  for (const auto& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

const SafeTensor& SafeTensors::at(std::string_view name, const std::string& where) const {
  if (const SafeTensor* t = find(name)) return *t;
  fail(where, "missing tensor '" + std::string(name) + "'");
}

size_t safetensors_item_size(std::string_view dtype) {
  if (dtype == "F64" || dtype == "I64" || dtype == "U64") return 8;
  if (dtype == "F32" || dtype == "I32" || dtype == "U32") return 4;
  if (dtype == "F16" || dtype == "BF16" || dtype == "I16" || dtype == "U16") return 2;
  if (dtype == "I8" || dtype == "U8" || dtype == "BOOL") return 1;
  return 0;
}

SafeTensors parse_safetensors(std::string_view bytes, const std::string& where) {
  if (bytes.size() < 8)
    fail(where, "not a safetensors file (" + std::to_string(bytes.size()) +
                    " bytes, shorter than the 8-byte header length)");
  uint64_t header_bytes = 0;
  for (int i = 7; i >= 0; --i) header_bytes = (header_bytes << 8) | uint8_t(bytes[size_t(i)]);
  if (header_bytes > kMaxHeaderBytes)
    fail(where, "safetensors header of " + std::to_string(header_bytes) +
                    " bytes exceeds the 100 MB limit (not a safetensors file?)");
  if (header_bytes > bytes.size() - 8)
    fail(where, "safetensors header of " + std::to_string(header_bytes) +
                    " bytes runs past the end of the file (" + std::to_string(bytes.size()) +
                    " bytes): truncated?");
  std::string_view header = bytes.substr(8, header_bytes);
  std::string_view data = bytes.substr(8 + header_bytes);
  if (header.empty() || header.front() != '{')
    fail(where, "safetensors header is not a JSON object");

  // nlohmann keeps the last of duplicate keys silently; a file naming a tensor twice is
  // ambiguous, so the parser callback counts top-level keys.
  std::set<std::string> seen;
  std::string duplicate;
  auto count_keys = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    if (event == nlohmann::json::parse_event_t::key && depth == 1 &&
        !seen.insert(parsed.get<std::string>()).second && duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(header.begin(), header.end(), count_keys);
  } catch (const nlohmann::json::exception& e) {
    fail(where, std::string("safetensors header is not valid JSON: ") + e.what());
  }
  if (!json.is_object()) fail(where, "safetensors header is not a JSON object");
  if (!duplicate.empty()) fail(where, "tensor '" + duplicate + "' is named twice in the header");

  SafeTensors file;
  std::vector<Entry> entries;
  for (const auto& [name, info] : json.items()) {
    if (name == "__metadata__") {
      if (!info.is_object()) fail(where, "__metadata__ is not an object");
      for (const auto& [key, value] : info.items()) {
        if (!value.is_string()) fail(where, "__metadata__ '" + key + "' is not a string");
        file.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    entries.push_back(parse_entry(name, info, where));
  }
  // The tensors must tile the data exactly, as the reference loader requires.
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  uint64_t expected = 0;
  for (const Entry& e : entries) {
    if (e.begin != expected)
      fail(where, "tensor '" + e.name + "' starts at data byte " + std::to_string(e.begin) +
                      ", expected " + std::to_string(expected) +
                      " (tensors must follow each other with no gap or overlap)");
    expected = e.end;
  }
  if (expected != data.size())
    fail(where, "the tensors cover " + std::to_string(expected) + " data bytes, the file has " +
                    std::to_string(data.size()) + (expected > data.size() ? " (truncated?)" : ""));
  file.tensors.reserve(entries.size());
  for (Entry& e : entries)
    file.tensors.push_back({std::move(e.name), std::move(e.dtype), std::move(e.shape),
                            std::string(data.substr(e.begin, e.end - e.begin))});
  return file;
}

SafeTensors read_safetensors(const std::filesystem::path& path) {
  return parse_safetensors(read_file(path), path.string());
}

std::string serialize_safetensors(const SafeTensors& file) {
  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  uint64_t offset = 0;
  std::set<std::string_view> names;
  for (const SafeTensor& t : file.tensors) {
    if (t.name == "__metadata__" || !names.insert(t.name).second)
      throw std::invalid_argument("safetensors: tensor name '" + t.name +
                                  "' is reserved or repeated");
    size_t item = safetensors_item_size(t.dtype);
    if (item == 0 || t.size() * item != t.data.size())
      throw std::invalid_argument("safetensors: tensor '" + t.name + "' holds " +
                                  std::to_string(t.data.size()) + " bytes for shape " +
                                  shape_text(t.shape) + " of " + t.dtype);
    header[t.name] = {
        {"dtype", t.dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.data.size()}}};
    offset += t.data.size();
  }
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  std::string out;
  out.reserve(8 + text.size() + offset);
  for (int i = 0; i < 8; ++i) out.push_back(char((uint64_t(text.size()) >> (8 * i)) & 0xff));
  out += text;
  for (const SafeTensor& t : file.tensors) out += t.data;
  return out;
}

void write_safetensors(const std::filesystem::path& path, const SafeTensors& file) {
  std::string bytes = serialize_safetensors(file);
  write_file_atomic(path, std::as_bytes(std::span(bytes.data(), bytes.size())));
}

void write_safetensors(AtomicFile& out, const SafeTensors& file) {
  std::string bytes = serialize_safetensors(file);
  write_to(out, [&](std::ostream& o) { o.write(bytes.data(), std::streamsize(bytes.size())); });
}

namespace {

template <typename T>
SafeTensor make_tensor(std::string name, const char* dtype, std::span<const T> values,
                       std::vector<size_t> shape) {
  if (checked_count(shape) != values.size())
    throw std::invalid_argument("make_safetensor: " + std::to_string(values.size()) +
                                " values for shape " + shape_text(shape));
  SafeTensor t{std::move(name), dtype, std::move(shape), std::string(values.size_bytes(), '\0')};
  if (!values.empty()) std::memcpy(t.data.data(), values.data(), t.data.size());
  return t;
}

}  // namespace

SafeTensor make_safetensor(std::string name, std::span<const float> values,
                           std::vector<size_t> shape) {
  return make_tensor(std::move(name), "F32", values, std::move(shape));
}

SafeTensor make_safetensor(std::string name, std::span<const int64_t> values,
                           std::vector<size_t> shape) {
  return make_tensor(std::move(name), "I64", values, std::move(shape));
}

std::vector<float> read_f32(const SafeTensor& tensor, const std::vector<size_t>& shape,
                            const std::string& where) {
  std::string at = where + ": tensor '" + tensor.name + "'";
  if (tensor.dtype != "F32") throw InputError(at + " has dtype " + tensor.dtype + ", expected F32");
  if (tensor.shape != shape)
    throw InputError(at + " has shape " + shape_text(tensor.shape) + ", expected " +
                     shape_text(shape));
  std::vector<float> values(tensor.size());
  if (tensor.data.size() != values.size() * 4)
    throw InputError(at + " holds " + std::to_string(tensor.data.size()) + " bytes, its shape " +
                     shape_text(shape) + " needs " + std::to_string(values.size() * 4));
  // An empty vector's data() may be null, and memcpy from or to null is undefined even for 0.
  if (!values.empty()) std::memcpy(values.data(), tensor.data.data(), values.size() * 4);
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(at + " holds a non-finite value at element " + std::to_string(i));
  return values;
}

}  // namespace vkg::io
