#include "io/npz.h"

#include <zip.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.h"

namespace vkg::io {
namespace {

constexpr std::string_view kSuffix = ".npy";

std::string zip_error_text(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

}  // namespace

NpzReader::NpzReader(const std::filesystem::path& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  int code = 0;
  // ZIP_CHECKCONS catches archives cut short after their central directory was found.
  archive_ = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (!archive_)
    throw std::runtime_error(path.string() +
                             ": not a readable npz (zip) archive: " + zip_error_text(code));
  zip_int64_t count = zip_get_num_entries(archive_, 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(archive_, static_cast<zip_uint64_t>(i), 0);
    if (!name) continue;
    std::string key = name;
    if (key.size() > kSuffix.size() && key.ends_with(kSuffix))
      key.resize(key.size() - kSuffix.size());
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

Array NpzReader::read(const std::string& key) const {
  std::string name = key + std::string(kSuffix);
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat(archive_, name.c_str(), 0, &stat) != 0) {
    name = key;  // some writers omit the suffix
    if (zip_stat(archive_, name.c_str(), 0, &stat) != 0)
      throw std::runtime_error(path_.string() + ": missing key '" + key + "'");
  }
  if (!(stat.valid & ZIP_STAT_SIZE)) throw std::runtime_error(where(key) + ": member size unknown");
  std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> file(zip_fopen(archive_, name.c_str(), 0),
                                                         zip_fclose);
  if (!file)
    throw std::runtime_error(where(key) + ": cannot open member: " + zip_strerror(archive_));
  std::string bytes(stat.size, '\0');
  zip_uint64_t done = 0;
  while (done < stat.size) {
    zip_int64_t got = zip_fread(file.get(), bytes.data() + done, stat.size - done);
    if (got < 0)
      throw std::runtime_error(where(key) + ": cannot read member (truncated or corrupt file): " +
                               zip_file_strerror(file.get()));
    if (got == 0) break;
    done += static_cast<zip_uint64_t>(got);
  }
  if (done != stat.size)
    throw std::runtime_error(where(key) + ": member ends after " + std::to_string(done) + " of " +
                             std::to_string(stat.size) + " bytes (truncated file)");
  return parse_npy(bytes, where(key));
}

void write_npz(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression) {
  AtomicFile out(path);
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
  out.commit();
}

}  // namespace vkg::io
