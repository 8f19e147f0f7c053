#include "io/npy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/error.h"
#include "io/input_file.h"

namespace vkg::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

// The header is a Python dict literal: {'descr': '<f4', 'fortran_order': False,
// 'shape': (2, 3), }. It is tokenized rather than searched, so that text inside one value
// (a descr string holding "'shape': (...)") is never taken for another key.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& where) : text_(text), where_(where) {}

  struct Fields {
    std::optional<std::string> descr;
    std::optional<bool> fortran_order;
    std::optional<std::vector<size_t>> shape;
  };

  Fields parse() {
    Fields fields;
    expect('{');
    while (!accept('}')) {
      std::string key = string_literal();
      expect(':');
      if (key == "descr") {
        if (fields.descr) duplicate(key);
        if (peek() != '\'' && peek() != '"')
          bad("unsupported npy dtype (structured arrays are not read)");
        fields.descr = string_literal();
      } else if (key == "fortran_order") {
        if (fields.fortran_order) duplicate(key);
        fields.fortran_order = boolean();
      } else if (key == "shape") {
        if (fields.shape) duplicate(key);
        fields.shape = tuple();
      } else {
        bad("unexpected npy header key '" + key + "'");
      }
      if (!accept(',')) {
        expect('}');
        break;
      }
    }
    skip_space();
    if (pos_ != text_.size()) bad("text after the npy header dict");
    if (!fields.descr || !fields.fortran_order || !fields.shape)
      bad("npy header lacks 'descr', 'fortran_order' or 'shape'");
    return fields;
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError(where_ + ": " + what + " (at byte " + std::to_string(pos_) +
                     " of the npy header)");
  }
  [[noreturn]] void duplicate(const std::string& key) const {
    bad("npy header repeats '" + key + "'");
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' ||
                                   text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
  }
  char peek() {
    skip_space();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  bool accept(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void expect(char c) {
    if (!accept(c)) bad(std::string("malformed npy header: expected '") + c + "'");
  }
  std::string string_literal() {
    char quote = peek();
    if (quote != '\'' && quote != '"') bad("malformed npy header: expected a quoted string");
    size_t end = text_.find(quote, ++pos_);
    if (end == std::string_view::npos) bad("malformed npy header: unterminated string");
    std::string value(text_.substr(pos_, end - pos_));
    if (value.find('\\') != std::string::npos) bad("malformed npy header: escaped string");
    pos_ = end + 1;
    return value;
  }
  bool boolean() {
    skip_space();
    for (auto [word, value] : {std::pair{"True", true}, std::pair{"False", false}}) {
      std::string_view w(word);
      if (text_.substr(pos_, w.size()) == w) {
        pos_ += w.size();
        return value;
      }
    }
    bad("malformed npy fortran_order (expected True or False)");
  }
  std::vector<size_t> tuple() {
    expect('(');
    std::vector<size_t> shape;
    while (!accept(')')) {
      shape.push_back(integer());
      accept('L');  // Python 2 long literals
      if (!accept(',')) {
        expect(')');
        break;
      }
      if (shape.size() > 32) bad("npy shape has more than 32 dimensions");
    }
    return shape;
  }
  size_t integer() {
    skip_space();
    size_t value = 0, digits = 0;
    while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
      if (__builtin_mul_overflow(value, size_t{10}, &value) ||
          __builtin_add_overflow(value, size_t(text_[pos_] - '0'), &value))
        bad("npy shape extent overflows");
      ++pos_;
      ++digits;
    }
    if (digits == 0) bad("malformed npy shape (expected a non-negative integer)");
    return value;
  }

  std::string_view text_;
  const std::string& where_;
  size_t pos_ = 0;
};

// A NumPy descr we read: byte order, kind and a decimal size ("<f4", "|u1", "<U7", "|S12").
struct DType {
  char kind = 0;
  size_t size = 0;       // the number after the kind (characters for 'U', bytes otherwise)
  size_t item_size = 0;  // bytes per element
};

std::optional<DType> parse_dtype(std::string_view dtype) {
  if (dtype.size() < 3 || dtype.size() > 12) return std::nullopt;
  if (dtype[0] != '<' && dtype[0] != '|' && dtype[0] != '=') return std::nullopt;
  DType d;
  d.kind = dtype[1];
  for (char c : dtype.substr(2)) {
    if (c < '0' || c > '9') return std::nullopt;
    d.size = d.size * 10 + static_cast<size_t>(c - '0');
  }
  bool ok = (d.kind == 'f' && (d.size == 4 || d.size == 8)) ||
            ((d.kind == 'i' || d.kind == 'u') &&
             (d.size == 1 || d.size == 2 || d.size == 4 || d.size == 8)) ||
            (d.kind == 'b' && d.size == 1) || ((d.kind == 'U' || d.kind == 'S') && d.size >= 1);
  if (!ok) return std::nullopt;
  d.item_size = d.kind == 'U' ? 4 * d.size : d.size;
  return d;
}

DType require_dtype(std::string_view dtype, const std::string& where) {
  auto d = parse_dtype(dtype);
  if (!d)
    fail(where, "unsupported dtype '" + std::string(dtype) +
                    "' (expected little-endian numbers or strings)");
  return *d;
}

// Numbers only: the conversions below refuse strings.
DType numeric_dtype(std::string_view dtype, const std::string& where) {
  DType d = require_dtype(dtype, where);
  if (d.kind == 'U' || d.kind == 'S')
    fail(where, "expected a numeric array, got strings (dtype '" + std::string(dtype) + "')");
  return d;
}

template <typename T>
T load(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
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

// Calls put(i, value) for each element in C order, its value as a double (exact for every
// stored type but 64-bit integers past 2^53), booleans as 0 or 1. The dtype is parsed once
// for the array rather than once per element.
template <typename Put>
void for_each_number(const Array& a, const DType& d, Put put) {
  StoredIndex stored(a);
  const char* data = a.data.data();
  const size_t n = a.size();
  auto each = [&]<typename T>(T) {
    for (size_t i = 0; i < n; ++i)
      put(i, static_cast<double>(load<T>(data + stored(i) * sizeof(T))));
  };
  // Signed or unsigned by the types given, one per size.
  auto each_integer = [&](size_t size, auto i8, auto i16, auto i32, auto i64) {
    if (size == 1) return each(i8);
    if (size == 2) return each(i16);
    return size == 4 ? each(i32) : each(i64);
  };
  switch (d.kind) {
    case 'f':
      return d.size == 4 ? each(float{}) : each(double{});
    case 'b':
      for (size_t i = 0; i < n; ++i) put(i, load<uint8_t>(data + stored(i)) != 0 ? 1.0 : 0.0);
      return;
    case 'i':
      return each_integer(d.size, int8_t{}, int16_t{}, int32_t{}, int64_t{});
    default:
      return each_integer(d.size, uint8_t{}, uint16_t{}, uint32_t{}, uint64_t{});
  }
}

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
  auto d = parse_dtype(dtype);
  return d ? d->item_size : 0;
}

std::string shape_string(const std::vector<size_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += shape[i] == kAny ? "*" : std::to_string(shape[i]);
  }
  return s + "]";
}

namespace {

std::optional<size_t> checked_product(const std::vector<size_t>& shape, size_t item_size) {
  size_t n = item_size;
  for (size_t d : shape)
    if (__builtin_mul_overflow(n, d, &n)) return std::nullopt;
  return n;
}

}  // namespace

NpyHeader parse_npy_header(std::string_view bytes, const std::string& where) {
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
  if (header_len > bytes.size() - header_start) fail(where, "truncated npy header");
  HeaderParser::Fields fields = HeaderParser(bytes.substr(header_start, header_len), where).parse();
  NpyHeader h;
  h.dtype = *fields.descr;
  DType d = require_dtype(h.dtype, where);
  h.fortran_order = *fields.fortran_order;
  h.shape = *fields.shape;
  h.data_offset = header_start + header_len;
  auto bytes_needed = checked_product(h.shape, d.item_size);
  if (!bytes_needed)
    fail(where,
         "array " + shape_string(h.shape) + " of " + h.dtype + " overflows a 64-bit byte count");
  h.data_bytes = *bytes_needed;
  return h;
}

namespace {

// An Array of the header's dtype, shape and order, once the `payload` bytes after the
// header are exactly what its shape needs; the data is the caller's to fill.
Array array_for(NpyHeader&& h, size_t payload, const std::string& where) {
  if (h.data_bytes != payload)
    fail(where, "array " + shape_string(h.shape) + " of " + h.dtype + " needs " +
                    std::to_string(h.data_bytes) + " bytes, file holds " + std::to_string(payload) +
                    (payload < h.data_bytes ? " (truncated)" : ""));
  Array a;
  a.dtype = std::move(h.dtype);
  a.shape = std::move(h.shape);
  a.fortran_order = h.fortran_order;
  return a;
}

}  // namespace

Array parse_npy(std::string_view bytes, const std::string& where) {
  NpyHeader h = parse_npy_header(bytes, where);
  size_t offset = h.data_offset;
  Array a = array_for(std::move(h), bytes.size() - offset, where);
  a.data.assign(bytes.substr(offset));
  return a;
}

size_t npy_header_end(std::string_view prefix, const std::string& where) {
  if (prefix.size() < 12 || prefix.substr(0, 6) != kMagic)
    return parse_npy_header(prefix, where).data_offset;  // throws the precise message
  uint8_t major = static_cast<uint8_t>(prefix[6]);
  if (major == 1) return 10 + size_t{load<uint16_t>(prefix.data() + 8)};
  return 12 + size_t{load<uint32_t>(prefix.data() + 8)};
}

Array read_npy(const std::filesystem::path& path) {
  const std::string where = path.string();
  InputFile file(path);
  // The header first: the file's size must match what its shape needs before the data is
  // read, so that a header claiming terabytes costs nothing.
  std::string head(std::min<size_t>(file.size(), 12), '\0');
  file.read_at(0, head.data(), head.size());
  size_t header_end = npy_header_end(head, where);
  if (header_end > file.size()) fail(where, "truncated npy header");
  if (header_end > kMaxNpyHeader)
    fail(where, "npy header of " + std::to_string(header_end) + " bytes is implausibly long");
  head.resize(header_end);
  file.read_at(0, head.data(), head.size());
  NpyHeader h = parse_npy_header(head, where);
  size_t offset = h.data_offset;
  Array a = array_for(std::move(h), file.size() - offset, where);
  a.data.resize(file.size() - offset);
  file.read_at(offset, a.data.data(), a.data.size());
  return a;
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

void write_npy(AtomicFile& file, const Array& array) {
  std::string bytes = serialize_npy(array);
  write_to(file,
           [&](std::ostream& out) { out.write(bytes.data(), std::streamsize(bytes.size())); });
}

NpyStreamWriter::NpyStreamWriter(AtomicFile& file, std::string dtype, std::vector<size_t> shape)
    : file_(file), out_(file.temp_path(), std::ios::binary | std::ios::trunc) {
  if (dtype != "<f4") throw std::invalid_argument("NpyStreamWriter: only <f4 is streamed");
  if (!out_) throw std::runtime_error(file.destination().string() + ": cannot open for writing");
  Array header_only;
  header_only.dtype = std::move(dtype);
  header_only.shape = std::move(shape);
  auto count = checked_product(header_only.shape, 1);
  if (!count) throw std::invalid_argument("NpyStreamWriter: the shape overflows");
  expected_ = *count;
  std::string header = serialize_npy(header_only);  // no data yet: the header alone
  out_.write(header.data(), std::streamsize(header.size()));
}

void NpyStreamWriter::append(std::span<const float> values) {
  if (values.size() > expected_ - written_)
    throw std::logic_error(file_.destination().string() + ": more values than the shape holds");
  out_.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size_bytes()));
  if (!out_) throw std::runtime_error(file_.destination().string() + ": write failed (disk full?)");
  written_ += values.size();
}

void NpyStreamWriter::finish() {
  if (written_ != expected_)
    throw std::logic_error(file_.destination().string() + ": " + std::to_string(written_) + " of " +
                           std::to_string(expected_) + " values written");
  out_.close();
  if (!out_) throw std::runtime_error(file_.destination().string() + ": write failed (disk full?)");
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

Array make_string(const std::string& text) {
  Array a;
  a.dtype = "<U" + std::to_string(std::max<size_t>(text.size(), 1));
  // UTF-32 little-endian, one code unit per character: the texts we write are ASCII.
  for (unsigned char c : text) {
    if (c >= 0x80) throw std::invalid_argument("make_string: only ASCII text is written");
    a.data.push_back(static_cast<char>(c));
    a.data.append(3, '\0');
  }
  if (text.empty()) a.data.assign(4, '\0');
  return a;
}

std::string to_string_value(const Array& a, const std::string& where) {
  DType d = require_dtype(a.dtype, where);
  if (d.kind != 'U' && d.kind != 'S') fail(where, "expected a string, got dtype '" + a.dtype + "'");
  if (a.size() != 1) fail(where, "expected one string, got shape " + shape_string(a.shape));
  std::string text;
  for (size_t i = 0; i < d.size; ++i) {
    uint32_t code = d.kind == 'S' ? static_cast<unsigned char>(a.data[i])
                                  : load<uint32_t>(a.data.data() + 4 * i);
    if (code == 0) break;  // NumPy pads shorter strings with NULs
    if (code >= 0x80) fail(where, "expected ASCII text");
    text.push_back(static_cast<char>(code));
  }
  return text;
}

std::vector<double> to_double(const Array& a, const std::string& where) {
  std::vector<double> out(a.size());
  for_each_number(a, numeric_dtype(a.dtype, where), [&](size_t i, double v) { out[i] = v; });
  return out;
}

std::vector<float> to_float(const Array& a, const std::string& where) {
  std::vector<float> out(a.size());
  for_each_number(a, numeric_dtype(a.dtype, where),
                  [&](size_t i, double v) { out[i] = static_cast<float>(v); });
  return out;
}

std::vector<int64_t> to_int(const Array& a, const std::string& where) {
  DType d = numeric_dtype(a.dtype, where);
  if (d.kind != 'i' && d.kind != 'u' && d.kind != 'b')
    fail(where, "expected an integer array, got dtype " + a.dtype);
  std::vector<int64_t> out(a.size());
  if (d.size == 8 && d.kind != 'b') {  // all 64 bits, not through a double
    StoredIndex stored(a);
    for (size_t i = 0; i < out.size(); ++i) {
      const char* p = a.data.data() + stored(i) * 8;
      out[i] = d.kind == 'u' ? static_cast<int64_t>(load<uint64_t>(p)) : load<int64_t>(p);
    }
    return out;
  }
  for_each_number(a, d, [&](size_t i, double v) { out[i] = static_cast<int64_t>(v); });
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

std::vector<float> finite_floats(const Array& array, const std::vector<size_t>& shape,
                                 const std::string& where) {
  require_shape(array, shape, where);
  std::vector<float> values = to_float(array, where);
  require_finite(values, where);
  return values;
}

}  // namespace vkg::io
