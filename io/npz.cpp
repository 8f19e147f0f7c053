#include "io/npz.h"

#include <zip.h>

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/error.h"
#include "io/input_file.h"

namespace vkg::io {
namespace {

constexpr std::string_view kSuffix = ".npy";
// Deflate cannot expand data by more than about 1032:1; a member claiming more than this
// over its compressed size is a lie, refused before anything is allocated.
constexpr uint64_t kMaxDeflateRatio = 1032;

std::string zip_error_text(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

using MemberFile = std::unique_ptr<zip_file_t, int (*)(zip_file_t*)>;

// Reads up to `count` bytes; fewer only where the member ends.
size_t read_some(zip_file_t* file, char* out, size_t count, const std::string& where) {
  size_t done = 0;
  while (done < count) {
    zip_int64_t got = zip_fread(file, out + done, count - done);
    if (got < 0)
      throw InputError(
          where + ": cannot read member (truncated or corrupt file): " + zip_file_strerror(file));
    if (got == 0) break;
    done += static_cast<size_t>(got);
  }
  return done;
}

}  // namespace

NpzReader::NpzReader(const std::filesystem::path& path, size_t max_member_bytes)
    : path_(path), max_member_bytes_(max_member_bytes) {
  InputFile file(path);
  int code = 0;
  // ZIP_CHECKCONS catches archives cut short after their central directory was found.
  archive_ = zip_fdopen(file.fd(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (!archive_) {
    if (code == ZIP_ER_EXISTS)
      throw InputError(path.string() + ": two members of the npz archive have the same name");
    throw InputError(path.string() + ": not a readable npz (zip) archive: " + zip_error_text(code));
  }
  file.release();  // the archive owns the descriptor now
  zip_int64_t count = zip_get_num_entries(archive_, 0);
  std::set<std::string> seen;
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(archive_, static_cast<zip_uint64_t>(i), 0);
    if (!name) continue;
    std::string key = name;
    if (key.size() > kSuffix.size() && key.ends_with(kSuffix))
      key.resize(key.size() - kSuffix.size());
    if (!seen.insert(key).second)
      throw InputError(path.string() + ": the archive holds key '" + key +
                       "' twice; expected each member once");
    keys_.push_back(key);
  }
}

NpzReader::~NpzReader() {
  if (archive_) zip_discard(archive_);
}

bool NpzReader::contains(const std::string& key) const {
  return std::find(keys_.begin(), keys_.end(), key) != keys_.end();
}

std::string NpzReader::where(const std::string& key) const {
  return path_.string() + ": " + key;
}

NpzReader::Member NpzReader::open_member(const std::string& key) const {
  std::string name = key + std::string(kSuffix);
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat(archive_, name.c_str(), 0, &stat) != 0) {
    name = key;  // some writers omit the suffix
    if (zip_stat(archive_, name.c_str(), 0, &stat) != 0)
      throw InputError(path_.string() + ": missing key '" + key + "'");
  }
  const std::string at = where(key);
  if (!(stat.valid & ZIP_STAT_SIZE) || !(stat.valid & ZIP_STAT_COMP_SIZE))
    throw InputError(at + ": member size unknown");
  bool stored = (stat.valid & ZIP_STAT_COMP_METHOD) && stat.comp_method == ZIP_CM_STORE;
  uint64_t plausible = stored ? stat.comp_size : stat.comp_size * kMaxDeflateRatio + 4096;
  if (stat.size > plausible)
    throw InputError(at + ": the archive claims " + std::to_string(stat.size) + " bytes from " +
                     std::to_string(stat.comp_size) +
                     " compressed (impossible; corrupt or hostile file)");
  Member member{MemberFile(zip_fopen(archive_, name.c_str(), 0), zip_fclose), stat.size};
  if (!member.file) throw InputError(at + ": cannot open member: " + zip_strerror(archive_));
  return member;
}

std::string NpzReader::read_header_bytes(Member& member, const std::string& key) const {
  const std::string at = where(key);
  std::string head(12, '\0');
  head.resize(read_some(member.file.get(), head.data(), head.size(), at));
  size_t header_end = npy_header_end(head, at);
  if (header_end > kMaxNpyHeader)
    throw InputError(at + ": npy header of " + std::to_string(header_end) +
                     " bytes is implausibly long");
  size_t have = head.size();
  if (header_end > have) {
    head.resize(header_end);
    if (read_some(member.file.get(), head.data() + have, header_end - have, at) !=
        header_end - have)
      throw InputError(at + ": truncated npy header");
  }
  return head;
}

NpyHeader NpzReader::header(const std::string& key) const {
  Member member = open_member(key);
  return parse_npy_header(read_header_bytes(member, key), where(key));
}

Array NpzReader::read(const std::string& key) const {
  const std::string at = where(key);
  Member member = open_member(key);
  std::string head = read_header_bytes(member, key);
  NpyHeader h = parse_npy_header(head, at);
  // Everything is checked against the header's shape before the data is allocated.
  uint64_t needed = h.data_offset + uint64_t(h.data_bytes);
  if (needed < h.data_bytes || member.claimed_size != needed)
    throw InputError(at + ": array " + shape_string(h.shape) + " of " + h.dtype + " needs " +
                     std::to_string(h.data_bytes) + " bytes, the archive claims " +
                     std::to_string(member.claimed_size -
                                    std::min<uint64_t>(member.claimed_size, h.data_offset)) +
                     (member.claimed_size < needed ? " (truncated)" : ""));
  if (h.data_bytes > max_member_bytes_)
    throw InputError(at + ": array " + shape_string(h.shape) + " of " + h.dtype + " needs " +
                     std::to_string(h.data_bytes) + " bytes, more than the " +
                     std::to_string(max_member_bytes_) + " this reader takes");
  Array a;
  a.dtype = std::move(h.dtype);
  a.shape = std::move(h.shape);
  a.fortran_order = h.fortran_order;
  a.data.resize(h.data_bytes);
  // Never more than the header asked for: a member that inflates beyond it stops here.
  size_t got = read_some(member.file.get(), a.data.data(), a.data.size(), at);
  if (got != a.data.size())
    throw InputError(at + ": member ends after " + std::to_string(h.data_offset + got) + " of " +
                     std::to_string(needed) + " bytes (truncated file)");
  char extra;
  if (read_some(member.file.get(), &extra, 1, at) != 0)
    throw InputError(at + ": member holds more data than its npy header's shape " +
                     shape_string(a.shape) + " needs");
  return a;
}

void write_npz(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression) {
  AtomicFile out(path);
  write_npz(out, members, compression);
  out.commit();
}

void write_npz(AtomicFile& out, const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression) {
  const std::filesystem::path& path = out.destination();
  int code = 0;
  zip_t* archive = zip_open(out.temp_path().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!archive)
    throw std::runtime_error(path.string() + ": cannot create archive: " + zip_error_text(code));
  // libzip reads the sources at zip_close, so the serialized bytes must outlive the loop.
  std::vector<std::string> payloads;
  payloads.reserve(members.size());
  auto fail = [&](const std::string& what) {
    std::string message = path.string() + ": " + what + ": " + zip_strerror(archive);
    zip_discard(archive);
    throw std::runtime_error(message);
  };
  for (const auto& [key, array] : members) {
    payloads.push_back(serialize_npy(array));
    const std::string& bytes = payloads.back();
    zip_source_t* source = zip_source_buffer(archive, bytes.data(), bytes.size(), 0);
    if (!source) fail("cannot add " + key);
    zip_int64_t index =
        zip_file_add(archive, (key + std::string(kSuffix)).c_str(), source, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(source);
      fail("cannot add " + key);
    }
    // A fixed time stamp (the DOS epoch) so that the same arrays give the same bytes.
    if (zip_file_set_dostime(archive, static_cast<zip_uint64_t>(index), 0, (1 << 5) | 1, 0) != 0)
      fail("cannot set the time stamp of " + key);
    zip_int32_t method = compression == NpzCompression::Deflated ? ZIP_CM_DEFLATE : ZIP_CM_STORE;
    // Level 1: model files are mostly zeros, which the fastest level already squeezes.
    if (zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), method, 1) != 0)
      fail("cannot set compression of " + key);
  }
  if (zip_close(archive) != 0) fail("cannot write archive");
}

}  // namespace vkg::io
