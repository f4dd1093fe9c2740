#include "geotet/atomic_output.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "geotet/error.hpp"

namespace geotet {

namespace {

// Temporary files alive right now, for the signal handler to unlink. Fixed
// storage, because a handler may not allocate.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];

int claim_slot(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

extern "C" void on_interrupt(int sig) {
  discard_temporary_outputs();
  // Die by the signal, as the shell and make expect of an interrupted command.
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Blocks the interrupting signals for its lifetime, so that a temporary file
// is never on disk without being in a slot the handler sees.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t held;
    sigemptyset(&held);
    sigaddset(&held, SIGINT);
    sigaddset(&held, SIGTERM);
    sigaddset(&held, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &held, &previous_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

// Forces a file's (or a folder's) data to the disk. The stream that wrote it
// is closed already; a read-only descriptor is enough for fsync on Linux.
// Returns 0 or the errno of the failure.
int sync_to_disk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  int failure = ::fsync(fd) == 0 ? 0 : errno;
  if (failure == EINVAL) failure = 0;  // a file system that cannot sync (a pipe-like special file)
  ::close(fd);
  return failure;
}

}  // namespace

AtomicOutput::AtomicOutput(std::string target, bool binary) : target_(std::move(target)) {
  if (is_stdout()) return;
  if (target_.empty()) throw Error("", "the output file name is empty");
  // A device or a pipe (/dev/null, a FIFO) is written in place: renaming over
  // it would replace it with a regular file.
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw Error(target_, "is a folder; give a file name");
    direct_ = true;
    file_.open(target_, binary ? std::ios::out | std::ios::binary : std::ios::out);
    if (!file_) throw Error(target_, "cannot write to it");
    temp_path_ = target_;
    return;
  }
  // The temporary file lives beside the target so that rename() is atomic.
  std::string pattern = directory_of(target_) + "/." + base_of(target_) + ".tmp.XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  {
    const SignalsHeld held;
    const int fd = ::mkstemp(buffer.data());
    if (fd < 0)
      throw Error(target_,
                  std::string("cannot create a file in ") + directory_of(target_) + ": " + std::strerror(errno));
    ::close(fd);
    temp_path_ = buffer.data();
    slot_ = claim_slot(temp_path_);
  }
  file_.open(temp_path_, binary ? std::ios::out | std::ios::binary | std::ios::trunc : std::ios::out | std::ios::trunc);
  if (!file_) {
    ::unlink(temp_path_.c_str());
    release_slot(slot_);
    throw Error(target_, "cannot write the file");
  }
}

AtomicOutput::~AtomicOutput() {
  if (is_stdout() || committed_ || direct_) return;
  file_.close();
  ::unlink(temp_path_.c_str());
  release_slot(slot_);
}

std::ostream& AtomicOutput::stream() { return is_stdout() ? std::cout : static_cast<std::ostream&>(file_); }

void AtomicOutput::commit() {
  if (committed_) return;
  if (is_stdout()) {
    std::cout.flush();
    if (!std::cout) throw Error("<stdout>", "write error (is the disk full or the pipe closed?)");
    committed_ = true;
    return;
  }
  if (file_.is_open()) {
    file_.flush();
    const bool ok = static_cast<bool>(file_);
    file_.close();
    if (!ok || file_.fail()) throw Error(target_, "write error (is the disk full?)");
  }
  if (direct_) {
    committed_ = true;
    return;
  }
  // mkstemp creates the file 0600; give the output the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temp_path_.c_str(), 0666 & ~mask);
  // The data on disk before the name: otherwise a power cut soon after the
  // rename can leave the target empty (ext4 and XFS order only metadata).
  if (const int failure = sync_to_disk(temp_path_))
    throw Error(target_, std::string("cannot flush the file to the disk: ") + std::strerror(failure));
  {
    const SignalsHeld held;  // the slot is released with the rename, not after
    if (std::rename(temp_path_.c_str(), target_.c_str()) != 0)
      throw Error(target_, std::string("cannot move the finished file into place: ") + std::strerror(errno));
    release_slot(slot_);
  }
  committed_ = true;
  // And the folder's entry, so that the new name itself survives a power cut.
  sync_to_disk(directory_of(target_));
}

void discard_temporary_outputs() {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load()) ::unlink(g_paths[i]);
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);
}

}  // namespace geotet
