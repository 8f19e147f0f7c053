#include "io/npy.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "io/atomic_file.h"

namespace vkg::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

// Reads the value that follows `'key':` in the header dict, as raw text.
std::string_view header_value(std::string_view header, std::string_view key,
                              const std::string& where) {
  std::string quoted(1, '\'');
  quoted.append(key).push_back('\'');
  size_t at = header.find(quoted);
  if (at == std::string_view::npos) fail(where, "npy header has no '" + std::string(key) + "'");
  size_t colon = header.find(':', at + quoted.size());
  if (colon == std::string_view::npos) fail(where, "malformed npy header");
  size_t begin = header.find_first_not_of(' ', colon + 1);
  if (begin == std::string_view::npos) fail(where, "malformed npy header");
  size_t end;
  if (header[begin] == '(') {
    end = header.find(')', begin);
    if (end == std::string_view::npos) fail(where, "malformed npy shape");
    ++end;
  } else if (header[begin] == '\'') {
    end = header.find('\'', begin + 1);
    if (end == std::string_view::npos) fail(where, "malformed npy header string");
    ++end;
  } else {
    end = header.find_first_of(",}", begin);
    if (end == std::string_view::npos) fail(where, "malformed npy header");
  }
  return header.substr(begin, end - begin);
}

std::vector<size_t> parse_shape(std::string_view text, const std::string& where) {
  std::vector<size_t> shape;
  size_t i = 1;  // past '('
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i >= text.size() || text[i] == ')') break;
    size_t value = 0;
    size_t digits = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      value = value * 10 + static_cast<size_t>(text[i] - '0');
      ++i;
      ++digits;
    }
    if (digits == 0 || digits > 15) fail(where, "malformed npy shape " + std::string(text));
    shape.push_back(value);
  }
  return shape;
}

size_t dtype_size(std::string_view dtype, const std::string& where) {
  if (dtype.size() != 3 || (dtype[0] != '<' && dtype[0] != '|' && dtype[0] != '='))
    fail(where, "unsupported dtype '" + std::string(dtype) + "' (expected little-endian numbers)");
  char kind = dtype[1];
  size_t size = static_cast<size_t>(dtype[2] - '0');
  bool ok = (kind == 'f' && (size == 4 || size == 8)) ||
            ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
            (kind == 'b' && size == 1);
  if (!ok) fail(where, "unsupported dtype '" + std::string(dtype) + "'");
  return size;
}

template <typename T>
T load(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

double element_as_double(const Array& a, size_t stored_index) {
  const char* p = a.data.data() + stored_index * a.item_size();
  char kind = a.dtype[1];
  size_t size = a.item_size();
  if (kind == 'f') return size == 4 ? load<float>(p) : load<double>(p);
  if (kind == 'b') return load<uint8_t>(p) != 0;
  if (kind == 'i') {
    switch (size) {
      case 1:
        return load<int8_t>(p);
      case 2:
        return load<int16_t>(p);
      case 4:
        return load<int32_t>(p);
      default:
        return static_cast<double>(load<int64_t>(p));
    }
  }
  switch (size) {
    case 1:
      return load<uint8_t>(p);
    case 2:
      return load<uint16_t>(p);
    case 4:
      return load<uint32_t>(p);
    default:
      return static_cast<double>(load<uint64_t>(p));
  }
}

// Maps a C-order element index to where it is stored.
class StoredIndex {
 public:
  explicit StoredIndex(const Array& a)
      : shape_(a.shape), fortran_(a.fortran_order && a.shape.size() > 1) {
    // Fortran strides grow from the first axis.
    strides_.resize(shape_.size());
    size_t stride = 1;
    for (size_t d = 0; d < shape_.size(); ++d) {
      strides_[d] = stride;
      stride *= shape_[d];
    }
  }
  size_t operator()(size_t c_index) const {
    if (!fortran_) return c_index;
    size_t stored = 0;
    for (size_t d = shape_.size(); d-- > 0;) {  // C order: the last axis varies fastest
      stored += (c_index % shape_[d]) * strides_[d];
      c_index /= shape_[d];
    }
    return stored;
  }

 private:
  std::vector<size_t> shape_;
  std::vector<size_t> strides_;
  bool fortran_;
};

template <typename T>
Array make_typed(std::span<const T> values, std::vector<size_t> shape, std::string dtype) {
  Array a;
  a.dtype = std::move(dtype);
  a.shape = std::move(shape);
  if (a.size() != values.size())
    throw std::invalid_argument("make_array: " + std::to_string(values.size()) +
                                " values do not fill shape " + shape_string(a.shape));
  a.data.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  return a;
}

}  // namespace

size_t Array::size() const {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  return n;
}

size_t Array::item_size() const {
  return static_cast<size_t>(dtype.at(2) - '0');
}

std::string shape_string(const std::vector<size_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += shape[i] == kAny ? "*" : std::to_string(shape[i]);
  }
  return s + "]";
}

Array parse_npy(std::string_view bytes, const std::string& where) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != kMagic)
    fail(where, "not a .npy array (bad magic, " + std::to_string(bytes.size()) + " bytes)");
  uint8_t major = static_cast<uint8_t>(bytes[6]);
  size_t header_len;
  size_t header_start;
  if (major == 1) {
    header_len = load<uint16_t>(bytes.data() + 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail(where, "truncated npy header");
    header_len = load<uint32_t>(bytes.data() + 8);
    header_start = 12;
  } else {
    fail(where, "unsupported npy version " + std::to_string(major));
  }
  if (header_start + header_len > bytes.size()) fail(where, "truncated npy header");
  std::string_view header = bytes.substr(header_start, header_len);

  Array a;
  std::string_view descr = header_value(header, "descr", where);
  if (descr.size() < 2 || descr.front() != '\'')
    fail(where,
         "unsupported npy dtype " + std::string(descr) + " (structured arrays are not read)");
  a.dtype = std::string(descr.substr(1, descr.size() - 2));
  dtype_size(a.dtype, where);
  std::string_view order = header_value(header, "fortran_order", where);
  if (order != "True" && order != "False") fail(where, "malformed npy fortran_order");
  a.fortran_order = order == "True";
  std::string_view shape = header_value(header, "shape", where);
  if (shape.empty() || shape.front() != '(') fail(where, "malformed npy shape");
  a.shape = parse_shape(shape, where);

  size_t payload = bytes.size() - header_start - header_len;
  size_t n = a.size();
  if (n > payload / a.item_size() + 1 || n * a.item_size() != payload) {
    fail(where, "array " + shape_string(a.shape) + " of " + a.dtype + " needs " +
                    std::to_string(n * a.item_size()) + " bytes, file holds " +
                    std::to_string(payload) + (payload < n * a.item_size() ? " (truncated)" : ""));
  }
  a.data.assign(bytes.substr(header_start + header_len));
  return a;
}

Array read_npy(const std::filesystem::path& path) {
  return parse_npy(read_file(path), path.string());
}

std::string serialize_npy(const Array& a) {
  std::string shape = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) shape += std::to_string(a.shape[i]) + ", ";
  if (a.shape.size() > 1) shape.resize(shape.size() - 2);
  if (a.shape.size() == 1) shape.resize(shape.size() - 1);
  shape += ")";
  std::string header = "{'descr': '" + a.dtype +
                       "', 'fortran_order': " + (a.fortran_order ? "True" : "False") +
                       ", 'shape': " + shape + ", }";
  // Pad so the data starts on a 64-byte boundary, header ending in '\n' (format 1.0).
  size_t total = kMagic.size() + 4 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out(kMagic);
  out += '\x01';
  out += '\x00';
  uint16_t len = static_cast<uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  out += header;
  out += a.data;
  return out;
}

void write_npy(const std::filesystem::path& path, const Array& array) {
  std::string bytes = serialize_npy(array);
  write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

Array make_array(std::span<const float> v, std::vector<size_t> s) {
  return make_typed(v, std::move(s), "<f4");
}
Array make_array(std::span<const double> v, std::vector<size_t> s) {
  return make_typed(v, std::move(s), "<f8");
}
Array make_array(std::span<const int32_t> v, std::vector<size_t> s) {
  return make_typed(v, std::move(s), "<i4");
}
Array make_array(std::span<const uint32_t> v, std::vector<size_t> s) {
  return make_typed(v, std::move(s), "<u4");
}
Array make_array(std::span<const int64_t> v, std::vector<size_t> s) {
  return make_typed(v, std::move(s), "<i8");
}

std::vector<double> to_double(const Array& a, const std::string& where) {
  dtype_size(a.dtype, where);
  StoredIndex stored(a);
  std::vector<double> out(a.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = element_as_double(a, stored(i));
  return out;
}

std::vector<float> to_float(const Array& a, const std::string& where) {
  dtype_size(a.dtype, where);
  StoredIndex stored(a);
  std::vector<float> out(a.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<float>(element_as_double(a, stored(i)));
  return out;
}

std::vector<int64_t> to_int(const Array& a, const std::string& where) {
  dtype_size(a.dtype, where);
  char kind = a.dtype[1];
  if (kind != 'i' && kind != 'u' && kind != 'b')
    fail(where, "expected an integer array, got dtype " + a.dtype);
  StoredIndex stored(a);
  std::vector<int64_t> out(a.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const char* p = a.data.data() + stored(i) * a.item_size();
    if (kind == 'u' && a.item_size() == 8) {
      out[i] = static_cast<int64_t>(load<uint64_t>(p));
    } else if (kind == 'i' && a.item_size() == 8) {
      out[i] = load<int64_t>(p);
    } else {
      out[i] = static_cast<int64_t>(element_as_double(a, stored(i)));
    }
  }
  return out;
}

void require_shape(const Array& a, const std::vector<size_t>& expected, const std::string& where) {
  bool ok = a.shape.size() == expected.size();
  for (size_t i = 0; ok && i < expected.size(); ++i)
    ok = expected[i] == kAny || expected[i] == a.shape[i];
  if (!ok)
    fail(where, "expected shape " + shape_string(expected) + ", got " + shape_string(a.shape));
}

template <typename T>
static void require_finite_impl(std::span<const T> values, const std::string& where) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      fail(where,
           "non-finite value " + std::to_string(values[i]) + " at element " + std::to_string(i));
}

void require_finite(std::span<const float> v, const std::string& where) {
  require_finite_impl(v, where);
}
void require_finite(std::span<const double> v, const std::string& where) {
  require_finite_impl(v, where);
}

}  // namespace vkg::io
