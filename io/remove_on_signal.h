#pragma once
// What a command makes for itself and must not outlive it: temporary files beside outputs,
// a private scratch folder, ffmpeg's log, the ffmpeg process. Each is registered here while
// it exists; install_signal_cleanup() (main) makes SIGINT, SIGTERM and SIGHUP kill the
// registered processes, remove the registered files and folders, and then end the process
// by that signal, so an interrupted command leaves nothing behind (exit status 128 + N).
#include <sys/types.h>

#include <filesystem>

namespace vkg::io {

void install_signal_cleanup();

// `handler` for SIGINT, SIGTERM and SIGHUP instead (each one the shell made us ignore stays
// ignored), for a command that stops gracefully: train saves its checkpoint on a first
// signal and calls cleanup_and_die on a second.
void handle_interrupts(void (*handler)(int));

// The cleanup above, then death by `signal`; async-signal-safe, for handlers of their own.
[[noreturn]] void cleanup_and_die(int signal);

class RemoveOnSignal {
 public:
  RemoveOnSignal() = default;
  // A file, or a folder and everything in it (links inside are removed, not followed).
  RemoveOnSignal(const std::filesystem::path& path, bool folder);
  explicit RemoveOnSignal(pid_t child);  // killed (SIGKILL) first
  ~RemoveOnSignal();
  RemoveOnSignal(RemoveOnSignal&& other) noexcept;
  RemoveOnSignal& operator=(RemoveOnSignal&& other) noexcept;
  // No longer removed (renamed into place, or removed already).
  void release();

 private:
  int slot_ = -1;
};

}  // namespace vkg::io
