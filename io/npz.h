#pragma once
// NumPy .npz archives (zip files of .npy members, stored or deflated) through libzip.
// Members are read on demand so that archives holding keys we cannot parse (the pickled
// objects some SMPL-X files carry) still load as long as the needed keys are plain arrays.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/npy.h"

struct zip;
struct zip_file;

namespace vkg::io {

class NpzReader {
 public:
  // Throws vkg::InputError naming the file when it is missing, not a regular file, not a
  // readable zip archive, or holds a key twice. No member may hold more than
  // max_member_bytes of array data.
  explicit NpzReader(const std::filesystem::path& path,
                     size_t max_member_bytes = kDefaultMaxMemberBytes);
  static constexpr size_t kDefaultMaxMemberBytes = size_t(1) << 30;
  ~NpzReader();
  NpzReader(const NpzReader&) = delete;
  NpzReader& operator=(const NpzReader&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Member names without the ".npy" suffix, in archive order.
  const std::vector<std::string>& keys() const { return keys_; }
  bool contains(const std::string& key) const;
  // Throws "<file>: missing key '<key>'" or a parse/read error naming file and key. The
  // sizes the archive claims are checked against the npy header's shape and dtype before
  // anything is allocated, and no more than the header needs is ever inflated.
  Array read(const std::string& key) const;
  // The member's npy header alone (cheap: only its first bytes are inflated).
  NpyHeader header(const std::string& key) const;
  // "<file>: <key>", the prefix every message about that member uses.
  std::string where(const std::string& key) const;

 private:
  struct Member {
    std::unique_ptr<struct zip_file, int (*)(struct zip_file*)> file;
    uint64_t claimed_size;
  };
  Member open_member(const std::string& key) const;
  std::string read_header_bytes(Member& member, const std::string& key) const;

  std::filesystem::path path_;
  size_t max_member_bytes_;
  struct zip* archive_ = nullptr;
  std::vector<std::string> keys_;
};

enum class NpzCompression { Stored, Deflated };

// Writes every member (key without ".npy") through a temporary file renamed into place.
void write_npz(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression = NpzCompression::Deflated);
// Into `file`'s temporary file, not committed (io/outputs.h).
void write_npz(AtomicFile& file, const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression = NpzCompression::Deflated);

}  // namespace vkg::io
