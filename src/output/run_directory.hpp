// The directory a run writes its outputs (history.h5, summary.json) into. Host-only.
#pragma once

#include <string>

namespace dem {

// Creates `dir` and its parents if missing. Throws std::invalid_argument (bad input, exit
// status 2), naming the path, if it is empty, exists as something other than a directory,
// cannot be created or is not writable; checked up front so a run does not fail at its first
// output, hours in.
void prepare_run_directory(const std::string& dir);

// A run's claim on its directory for the run's lifetime (`dem run`, `dem prepare`, every
// sweep member, --resume): prepare_run_directory, then an exclusive flock(2) on DIR/.lock
// holding the owner's pid. A second claim while the first is held (another process) throws
// std::invalid_argument naming the directory and the holder's pid. The kernel drops the lock
// when the process ends, however it ends (SIGKILL included), so a stale lock file never
// blocks a later run. A directory the claim created and that holds nothing but the lock file
// when the claim ends (the run was refused before its first output) is removed again.
class RunDirectoryLock {
 public:
  explicit RunDirectoryLock(const std::string& dir);
  ~RunDirectoryLock();
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

  static constexpr const char* kFileName = ".lock";

 private:
  std::string dir_;
  int fd_ = -1;
  bool created_ = false;
};

}  // namespace dem
