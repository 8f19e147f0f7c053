// The command line walked as it is built (tools/app.h), so that a new command or option is
// covered without being listed here: every text option has a file role
// (tools/file_options.h); every output is refused when it is one of the command's inputs,
// another of its outputs, or a device; every floating-point option refuses NaN and
// infinities. Each case runs vkgesture and must exit 2 with one line naming the option,
// before any work, leaving the input as it was.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/input_file.h"
#include "tools/app.h"
#include "tools/file_options.h"

extern char** environ;

namespace vkg {
namespace {

namespace fs = std::filesystem;
using cli::FileRole;

const fs::path& scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("vkg_command_line_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

const CLI::App& app() {
  static const std::unique_ptr<CLI::App> a = [] {
    auto made = std::make_unique<CLI::App>();
    cli::add_commands(*made);
    return made;
  }();
  return *a;
}

std::vector<const CLI::App*> commands() {
  std::vector<const CLI::App*> all;
  for (const CLI::App* c : app().get_subcommands({})) all.push_back(c);
  return all;
}

std::optional<FileRole> role(const CLI::App& command, const CLI::Option& option) {
  return cli::file_role(command.get_name(), option.get_name());
}

bool is_output(const CLI::App& command, const CLI::Option& option) {
  auto r = role(command, option);
  return r == FileRole::Output || r == FileRole::Folder;
}

bool is_flag(const CLI::Option& option) {
  return option.get_expected_max() == 0 || option.get_type_name().empty();
}

bool is_number(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  return type.starts_with("INT") || type.starts_with("UINT") || type.starts_with("FLOAT");
}

struct Result {
  int code = -1;
  std::string error;
};

Result run(const std::vector<std::string>& args) {
  const fs::path err = scratch() / "stderr.txt";
  std::vector<char*> argv{const_cast<char*>(VKGESTURE_BINARY)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = -1;
  Result r;
  if (posix_spawn(&pid, VKGESTURE_BINARY, &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&actions);
  r.error = io::read_file(err);
  return r;
}

std::string joined(const std::vector<std::string>& args) {
  std::string s = "vkgesture";
  for (const auto& a : args) s += " " + a;
  return s;
}

// A command line for `command` giving `values` and whatever is required, with placeholders:
// a small regular file for an input, a fresh name for an output, 1 for a number.
class Line {
 public:
  explicit Line(const CLI::App& command) : command_(command) {}

  void set(const CLI::Option& option, const std::string& value) {
    values_.emplace_back(&option, value);
  }

  std::vector<std::string> args() {
    std::vector<std::pair<const CLI::Option*, std::string>> all = values_;
    std::set<const CLI::Option*> given;
    for (const auto& [o, v] : values_) given.insert(o);
    std::vector<const CLI::Option*> wanted;
    for (const CLI::Option* o : command_.get_options())
      if (o->get_required()) wanted.push_back(o);
    for (const auto& [o, v] : values_)
      for (const CLI::Option* n : o->get_needs()) wanted.push_back(n);
    for (const CLI::Option* o : wanted)
      if (given.insert(o).second) all.emplace_back(o, placeholder(*o));
    std::vector<std::string> out{command_.get_name()};
    for (const auto& [o, v] : all) {
      if (!o->get_positional()) out.push_back(o->get_name());
      out.push_back(v);
    }
    return out;
  }

  std::string placeholder(const CLI::Option& option) {
    const auto r = role(command_, option);
    const fs::path path = scratch() / (command_.get_name() + "_" + std::to_string(++count_));
    if (r == FileRole::Input) std::ofstream(path) << "placeholder";
    if (r) return path.string();
    return "1";
  }

 private:
  const CLI::App& command_;
  std::vector<std::pair<const CLI::Option*, std::string>> values_;
  int count_ = 0;
};

void expect_refused(const std::vector<std::string>& args, const std::string& option,
                    const std::string& fragment) {
  SCOPED_TRACE(joined(args));
  const Result r = run(args);
  EXPECT_EQ(r.code, 2) << r.error;
  EXPECT_NE(r.error.find(option), std::string::npos) << r.error;
  EXPECT_NE(r.error.find(fragment), std::string::npos) << r.error;
  EXPECT_EQ(std::count(r.error.begin(), r.error.end(), '\n'), 1) << r.error;
}

bool exclusive(const CLI::Option& a, const CLI::Option& b) {
  auto ea = a.get_excludes(), eb = b.get_excludes();
  return ea.count(const_cast<CLI::Option*>(&b)) || eb.count(const_cast<CLI::Option*>(&a));
}

TEST(CommandLine, EveryTextOptionHasAFileRole) {
  size_t outputs = 0;
  for (const CLI::App* c : commands())
    for (const CLI::Option* o : c->get_options()) {
      if (o->get_name().empty() || is_flag(*o) || is_number(*o)) continue;  // --help; flags
      EXPECT_TRUE(role(*c, *o).has_value())
          << c->get_name() << " " << o->get_name()
          << ": list it in tools/file_options.cpp (a file it reads, one it writes, or text)";
      outputs += is_output(*c, *o);
    }
  EXPECT_GE(outputs, 20u);  // the walk found the commands
}

TEST(CommandLine, NoOutputMayBeAnInput) {
  for (const CLI::App* c : commands())
    for (const CLI::Option* out : c->get_options()) {
      if (!is_output(*c, *out)) continue;
      for (const CLI::Option* in : c->get_options()) {
        if (role(*c, *in) != FileRole::Input || exclusive(*in, *out)) continue;
        const fs::path input = scratch() / (c->get_name() + "_input.bin");
        std::ofstream(input) << "precious";
        Line line(*c);
        line.set(*in, input.string());
        line.set(*out, input.string());
        // A folder output named as an existing file is refused as that.
        expect_refused(line.args(), out->get_name(),
                       role(*c, *out) == FileRole::Folder ? "is not a folder" : "also an input");
        EXPECT_EQ(io::read_file(input), "precious") << c->get_name() << " " << out->get_name();
      }
    }
}

TEST(CommandLine, NoTwoOutputsMayBeOneFile) {
  for (const CLI::App* c : commands())
    for (const CLI::Option* a : c->get_options())
      for (const CLI::Option* b : c->get_options()) {
        if (a >= b || !is_output(*c, *a) || !is_output(*c, *b) || exclusive(*a, *b)) continue;
        const std::string same = (scratch() / (c->get_name() + "_same")).string();
        Line line(*c);
        line.set(*a, same);
        line.set(*b, same);
        expect_refused(line.args(), same, "also");
        EXPECT_FALSE(fs::exists(same));
      }
}

TEST(CommandLine, NoOutputReplacesADevice) {
  for (const CLI::App* c : commands())
    for (const CLI::Option* out : c->get_options()) {
      if (!is_output(*c, *out)) continue;
      Line line(*c);
      line.set(*out, "/dev/null");
      expect_refused(line.args(), out->get_name() + " /dev/null", "is not a");
      EXPECT_TRUE(fs::is_character_file("/dev/null"));
    }
}

TEST(CommandLine, EveryFloatingOptionRefusesNanAndInfinity) {
  size_t options = 0;
  for (const CLI::App* c : commands())
    for (const CLI::Option* o : c->get_options()) {
      if (!o->get_type_name().starts_with("FLOAT")) continue;
      ++options;
      for (const char* value : {"nan", "inf", "-inf", "1e999"}) {
        Line line(*c);
        line.set(*o, value);
        expect_refused(line.args(), o->get_name() + ": value " + value, "is not a finite number");
      }
    }
  EXPECT_GE(options, 15u);  // the walk found them
}

}  // namespace
}  // namespace vkg
