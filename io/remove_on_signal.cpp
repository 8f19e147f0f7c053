#include "io/remove_on_signal.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>

namespace vkg::io {
namespace {

enum class Kind { File, Folder, Process };
enum State : int { kFree, kWriting, kArmed };

struct Slot {
  std::atomic<int> state{kFree};
  Kind kind = Kind::File;
  pid_t pid = -1;
  char path[PATH_MAX] = {};
};

// Fixed storage: the handler may neither allocate nor lock. More than a command ever holds
// at once (a few outputs, a scratch folder, one encoder); beyond it, registering is a no-op.
constexpr int kSlots = 64;
Slot g_slots[kSlots];

int claim() {
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kWriting)) return i;
  }
  return -1;
}

// Deep enough for any folder a command makes (demo: DIR/data/keypoints/clip/); each level
// takes a 4 KiB buffer of the handler's stack.
constexpr int kMaxDepth = 8;

// A folder's entries and then the folder, with raw system calls only (opendir allocates);
// links are removed, never followed.
void remove_tree(int parent, const char* name, int depth) {
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
  if (fd < 0) return;
  alignas(8) char buffer[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
    if (n <= 0) break;
    for (long at = 0; at < n;) {
      struct Entry {
        ino64_t inode;
        off64_t offset;
        unsigned short length;
        unsigned char type;
        char name[1];
      };
      const auto* e = reinterpret_cast<const Entry*>(buffer + at);
      // Linux refuses a folder with EISDIR (d_type may be DT_UNKNOWN on some file systems).
      if (std::strcmp(e->name, ".") != 0 && std::strcmp(e->name, "..") != 0 &&
          ::unlinkat(fd, e->name, 0) != 0 && errno == EISDIR && depth < kMaxDepth)
        remove_tree(fd, e->name, depth + 1);
      at += e->length;
    }
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}

void run_cleanup() {
  for (Kind kind : {Kind::Process, Kind::File, Kind::Folder})
    for (Slot& s : g_slots) {
      if (s.state.load() != kArmed || s.kind != kind) continue;
      if (kind == Kind::Process) ::kill(s.pid, SIGKILL);
      if (kind == Kind::File) ::unlink(s.path);
      if (kind == Kind::Folder) remove_tree(AT_FDCWD, s.path, 0);
    }
}

extern "C" void on_signal(int signal) {
  cleanup_and_die(signal);
}

}  // namespace

void install_signal_cleanup() {
  handle_interrupts(on_signal);
}

void handle_interrupts(void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    // One the shell made us ignore (a background job's SIGINT, nohup's SIGHUP) stays ignored.
    struct sigaction old {};
    if (::sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(signal, &action, nullptr);
  }
}

void cleanup_and_die(int signal) {
  run_cleanup();
  ::signal(signal, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);  // a handler runs with its signal blocked
  ::raise(signal);
  ::_exit(128 + signal);  // only if the signal is ignored by default (it is not)
}

RemoveOnSignal::RemoveOnSignal(const std::filesystem::path& path, bool folder) {
  const std::string text = std::filesystem::absolute(path).string();
  if (text.size() >= PATH_MAX || (slot_ = claim()) < 0) return;
  Slot& s = g_slots[slot_];
  s.kind = folder ? Kind::Folder : Kind::File;
  std::memcpy(s.path, text.c_str(), text.size() + 1);
  s.state.store(kArmed);
}

RemoveOnSignal::RemoveOnSignal(pid_t child) {
  if ((slot_ = claim()) < 0) return;
  g_slots[slot_].kind = Kind::Process;
  g_slots[slot_].pid = child;
  g_slots[slot_].state.store(kArmed);
}

RemoveOnSignal::~RemoveOnSignal() {
  release();
}

RemoveOnSignal::RemoveOnSignal(RemoveOnSignal&& other) noexcept : slot_(other.slot_) {
  other.slot_ = -1;
}

RemoveOnSignal& RemoveOnSignal::operator=(RemoveOnSignal&& other) noexcept {
  if (this != &other) {
    release();
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void RemoveOnSignal::release() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree);
  slot_ = -1;
}

}  // namespace vkg::io
