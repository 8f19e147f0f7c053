#pragma once
// The one exception type for a problem with what the user gave us (a file, a key, a value,
// an option), as opposed to a failure of our own or of the machine. Messages name the file,
// the key or field and what was expected. The command line exits 2 on an InputError and 1 on
// anything else (docs/cli.md "Exit codes").
#include <stdexcept>
#include <string>

namespace vkg {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace vkg
