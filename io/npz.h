#pragma once
// NumPy .npz archives (zip files of .npy members, stored or deflated) through libzip.
// Members are read on demand so that archives holding keys we cannot parse (the pickled
// objects some SMPL-X files carry) still load as long as the needed keys are plain arrays.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/npy.h"

struct zip;

namespace vkg::io {

class NpzReader {
 public:
  // Throws naming the file when it is missing or not a readable zip archive.
  explicit NpzReader(const std::filesystem::path& path);
  ~NpzReader();
  NpzReader(const NpzReader&) = delete;
  NpzReader& operator=(const NpzReader&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Member names without the ".npy" suffix, in archive order.
  const std::vector<std::string>& keys() const { return keys_; }
  bool contains(const std::string& key) const;
  // Throws "<file>: missing key '<key>'" or a parse/read error naming file and key.
  Array read(const std::string& key) const;
  // "<file>: <key>", the prefix every message about that member uses.
  std::string where(const std::string& key) const;

 private:
  std::filesystem::path path_;
  struct zip* archive_ = nullptr;
  std::vector<std::string> keys_;
};

enum class NpzCompression { Stored, Deflated };

// Writes every member (key without ".npy") through a temporary file renamed into place.
void write_npz(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, Array>>& members,
               NpzCompression compression = NpzCompression::Deflated);

}  // namespace vkg::io
