#include "output/run_directory.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace dem {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& dir, const std::string& why) {
  throw std::invalid_argument("run directory '" + dir + "': " + why);
}

// The pid a holder wrote into the lock file ("" when unreadable).
std::string holder_pid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "";
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

void prepare_run_directory(const std::string& dir) {
  if (dir.empty()) fail(dir, "empty path");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) fail(dir, "exists and is not a directory");
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) fail(dir, "cannot create: " + ec.message());
  }
  // Creating a file is the one test that covers modes, ACLs, read-only mounts and NFS root
  // squashing alike; access(2) misses some of these.
  std::string probe = (fs::path(dir) / ".write-test-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) fail(dir, std::string("not writable: ") + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

RunDirectoryLock::RunDirectoryLock(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  created_ = !fs::exists(fs::symlink_status(dir, ec));
  prepare_run_directory(dir);
  const std::string path = (fs::path(dir) / kFileName).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(dir, "cannot open the lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string pid = holder_pid(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      fail(dir, "in use by another dem run" + (pid.empty() ? "" : " (pid " + pid + ")") +
                    ", which holds " + path +
                    "; wait for it to end or write to another --out directory");
    fail(dir, "cannot lock " + path + ": " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    fail(dir, "cannot write the lock file " + path + ": " + std::strerror(err));
  }
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  const fs::path lock = fs::path(dir_) / kFileName;
  if (created_) {
    // Refused before its first output: leave no empty directory behind.
    bool only_lock = true;
    for (const auto& entry : fs::directory_iterator(dir_, ec))
      only_lock = only_lock && entry.path().filename() == kFileName;
    if (only_lock && !ec) {
      fs::remove(lock, ec);
      fs::remove(dir_, ec);
    }
  }
  ::close(fd_);
}

}  // namespace dem
