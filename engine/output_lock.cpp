#include "engine/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

namespace fs = std::filesystem;

namespace decant {
namespace {

// Locks this process holds, by canonical folder: flock conflicts between two descriptors
// of one process too, so a nested lock of the same folder shares the first one.
struct Held {
  int fd = -1;
  int users = 0;
};
std::mutex& held_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, Held>& held_locks() {
  static std::map<std::string, Held> locks;
  return locks;
}

pid_t recorded_holder(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  pid_t pid = 0;
  if (n > 0) std::from_chars(text, text + n, pid);
  return pid;
}

}  // namespace

OutputLock::OutputLock(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw OutputFolderError(directory + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(directory, ec)) throw OutputFolderError(directory + ": is not a folder");
  const std::string key = fs::canonical(directory, ec).string();
  if (ec) throw OutputFolderError(directory + ": cannot resolve the output folder: " + ec.message());

  const std::lock_guard guard(held_mutex());
  if (auto it = held_locks().find(key); it != held_locks().end()) {
    ++it->second.users;
    key_ = key;
    return;
  }
  const std::string path = (fs::path(key) / kFileName).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::access(key.c_str(), W_OK) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw OutputFolderError(directory + ": cannot write in the output folder: " + std::strerror(error));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const pid_t holder = error == EWOULDBLOCK ? recorded_holder(fd) : 0;
    ::close(fd);
    if (error != EWOULDBLOCK)
      throw OutputFolderError(directory + ": cannot lock the output folder: " + std::strerror(error));
    throw OutputFolderError(directory + ": in use by another decant process (" +
                                (holder > 0 ? "PID " + std::to_string(holder) : std::string("PID not yet recorded")) +
                                "); wait for it to finish or choose another folder",
                            holder);
  }
  // Ours now (a previous holder that was killed left only its PID behind): record our PID.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::close(fd);
    throw OutputFolderError(directory + ": cannot write in the output folder: " + std::strerror(error));
  }
  held_locks()[key] = {fd, 1};
  key_ = key;
}

OutputLock::OutputLock(OutputLock&& other) noexcept
    : directory_(std::move(other.directory_)), key_(std::move(other.key_)) {
  other.key_.clear();
}

OutputLock::~OutputLock() {
  if (key_.empty()) return;
  const std::lock_guard guard(held_mutex());
  auto it = held_locks().find(key_);
  if (it == held_locks().end() || --it->second.users > 0) return;
  // Closing drops the lock. The file stays: removing it would let a writer that opened it
  // just before lock a file no one else sees.
  ::close(it->second.fd);
  held_locks().erase(it);
}

}  // namespace decant
