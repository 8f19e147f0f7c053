#pragma once
// The whole command line: every subcommand of tools/commands.h, with what applies to all of
// them. main parses it; tests/cli/command_line_test.cpp walks it.
#include <CLI/CLI.hpp>

namespace vkg::cli {

// Adds every subcommand, then a check to every floating-point option that refuses NaN and
// infinities (CLI11's range checks let NaN through: every comparison with it is false).
void add_commands(CLI::App& app);

// What main runs once the command line is parsed, before the command: check_files
// (tools/file_options.h) on the chosen subcommand.
void check_command(const CLI::App& app);

}  // namespace vkg::cli
