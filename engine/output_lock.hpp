// Engine: an exclusive lock on an output folder, so that two long commands never write
// into the same folder at once (a second `decant experiment --out DIR` would duplicate the
// first one's work and interleave its files).
//
// The lock is flock(2) on DIR/.decant-lock. The kernel drops it when the holding process
// ends in any way, SIGKILL included, so a lock left by a killed run is stale by
// construction and the next writer simply takes it over: there is no PID to check for
// liveness and no race between "is it alive?" and "take it". The file's content, the
// holder's PID, is only for the message the second writer gets.
#pragma once

#include <string>
#include <sys/types.h>
#include <stdexcept>

namespace decant {

// The folder cannot be created or written, or another process holds its lock. Bad input
// for the command line (exit 2): the user chose the folder.
class OutputFolderError : public std::runtime_error {
 public:
  OutputFolderError(const std::string& message, pid_t holder = 0) : std::runtime_error(message), holder_(holder) {}
  pid_t holder() const { return holder_; }  // the PID holding the lock, 0 if that is not the problem

 private:
  pid_t holder_;
};

class OutputLock {
 public:
  // Creates the folder if needed and takes its lock without waiting. Within one process
  // the lock is shared: a library call may lock the folder its caller already holds.
  // Taking it removes the temporaries (NAME.tmp.PID.N) of writers that died mid-write,
  // in the folder and two levels of subfolders.
  explicit OutputLock(const std::string& directory);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&&) = delete;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& directory() const { return directory_; }
  static constexpr const char* kFileName = ".decant-lock";

 private:
  std::string directory_, key_;  // key_: the canonical folder; empty once moved from
};

}  // namespace decant
