#pragma once
// Which options of which command name files, so that every command's outputs are checked in
// one place (check_files, which main runs before any command) against every input and every
// other output, as io/outputs.h checks them. Every text option of every command is listed,
// files or not: tests/cli/command_line_test.cpp walks the command line and fails on one that
// is not, so a new command or option cannot skip the checks.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace vkg::cli {

enum class FileRole {
  Text,    // not a file (--size, --camera, --text, ...)
  Input,   // a file or folder the command reads
  Output,  // a file the command writes, or a folder it fills (given as DIR/ or existing)
  Folder,  // a folder the command fills
};

// The role of `option` (as CLI11 names it: "--out", or "input" for a positional) of
// `command`; nothing when the table does not list it.
std::optional<FileRole> file_role(const std::string& command, const std::string& option);

// Every output given to `command` against its inputs, the other outputs and what is already
// there (io/outputs.h). Throws vkg::InputError naming the option.
void check_files(const CLI::App& command);

}  // namespace vkg::cli
