#pragma once
// vkgesture run as a child process for the interrupt and fault tests: started directly (not
// through a shell, whose background jobs have SIGINT ignored), its output in a log file, its
// exit status as a shell reports it, and the files it leaves listed.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>
#include <vector>

namespace vkg::test {

struct Child {
  pid_t pid = -1;
  std::filesystem::path log;  // stdout and stderr together
};

// vkgesture `args` in `cwd` with $TMPDIR `tmp` and the "NAME=value" of `env`; SIGINT, SIGTERM
// and SIGHUP at their defaults whatever this process had, as a user's command gets them.
inline Child start(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                   const std::filesystem::path& tmp, const std::filesystem::path& log,
                   const std::vector<std::string>& env = {}) {
  std::vector<std::string> all{VKGESTURE_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> variables = env;
  Child c{::fork(), log};
  if (c.pid == 0) {
    for (int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    for (std::string& v : variables) ::putenv(v.data());
    if (::chdir(cwd.c_str()) != 0 || ::setenv("TMPDIR", tmp.c_str(), 1) != 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return c;
}

// A folder for this test process under the temporary folder, with $TMPDIR "tmp" inside, made
// afresh on first use and removed when the process exits.
inline const std::filesystem::path& work_folder(const std::string& name) {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder{[&] {
    auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d / "tmp");
    return d;
  }()};
  return folder.path;
}

// 128 + N for a child killed by signal N, as a shell reports it.
inline int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Every path under `root`, relative to it (links not followed; the names in `skip` and what
// they hold left out).
inline std::set<std::string> tree(const std::filesystem::path& root,
                                  const std::set<std::string>& skip = {}) {
  std::set<std::string> paths;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
       it != std::filesystem::end(it); it.increment(ec)) {
    const std::string relative = std::filesystem::relative(it->path(), root).string();
    if (skip.count(relative)) {
      it.disable_recursion_pending();
      continue;
    }
    paths.insert(relative);
  }
  return paths;
}

}  // namespace vkg::test
