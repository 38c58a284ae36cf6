#include "engine/output_lock.hpp"

#include <fcntl.h>
#include <signal.h>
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

// The PID in the name of a temporary of write_file_atomically, "<target>.tmp.<pid>.<n>",
// or 0 when `name` is not one.
pid_t temporary_writer(const std::string& name) {
  const std::size_t n_at = name.rfind('.');
  if (n_at == std::string::npos || n_at == 0) return 0;
  const std::size_t pid_at = name.rfind('.', n_at - 1);
  if (pid_at == std::string::npos || pid_at < 4 || name.compare(pid_at - 4, 4, ".tmp") != 0) return 0;
  const auto digits = [&](std::size_t from, std::size_t to) {
    return to > from && name.find_first_not_of("0123456789", from) >= to;
  };
  if (!digits(pid_at + 1, n_at) || !digits(n_at + 1, name.size())) return 0;
  pid_t pid = 0;
  std::from_chars(name.data() + pid_at + 1, name.data() + n_at, pid);
  return pid;
}

// Removes the temporaries that writers killed mid-write (SIGKILL, a full disk) left in the
// folder and its subfolders (models/, frames/): their writer is gone, so nobody will rename
// or remove them. A live writer's (another process of an MPI run) is left alone.
void remove_stale_temporaries(const fs::path& folder, int depth) {
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& path = it->path();
    std::error_code type_ec;
    if (it->is_directory(type_ec) && !it->is_symlink(type_ec)) {
      if (depth > 0) remove_stale_temporaries(path, depth - 1);
      continue;
    }
    const pid_t pid = temporary_writer(path.filename().string());
    if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(path, type_ec);
  }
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
  remove_stale_temporaries(key, 2);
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
