#include "synthetic/espeak.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "io/error.h"
#include "io/remove_on_signal.h"

extern char** environ;

namespace vkg::synthetic {
namespace {

// Runs argv[0] found on PATH with its output and errors discarded; returns the exit status, or
// throws when it cannot be started.
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  // Its errors would be a second line beside ours (the caller names the cause).
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started == ENOENT)
    throw std::runtime_error(args[0] +
                             " not found: the synthetic speaker needs the Debian package espeak-ng "
                             "(apt-get install espeak-ng)");
  if (started != 0)
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(started));
  int status = 0;
  {
    const io::RemoveOnSignal kill_on_signal(pid);  // it writes into a folder removed then
    while (waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) throw std::runtime_error("waiting for " + args[0] + " failed");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

audio::Audio speak(const Utterance& u, const std::filesystem::path& scratch,
                   const std::string& program) {
  const std::string stem = "espeak_" + std::to_string(getpid());
  const auto text_path = scratch / (stem + ".txt");
  const auto wav_path = scratch / (stem + ".wav");
  {
    std::ofstream text(text_path);
    text << u.text << "\n";
    if (!text) throw std::runtime_error(text_path.string() + ": cannot write the text");
  }
  const int status =
      run({program, "-v", u.voice, "-s", std::to_string(u.words_per_minute), "-p",
           std::to_string(u.pitch), "-w", wav_path.string(), "-f", text_path.string()});
  std::filesystem::remove(text_path);
  if (status != 0) {
    std::filesystem::remove(wav_path);
    // espeak-ng exits 1 for a voice it does not have: say which, not the whole text.
    throw InputError("--voice " + u.voice + ": " + program + " failed (exit status " +
                     std::to_string(status) + "); `" + program +
                     " --voices` lists the voices it has");
  }
  audio::Audio speech = audio::decode(wav_path);
  std::filesystem::remove(wav_path);
  return speech;
}

}  // namespace vkg::synthetic
