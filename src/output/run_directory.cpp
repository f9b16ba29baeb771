#include "output/run_directory.hpp"

#include <stdlib.h>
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
  throw std::runtime_error("run directory '" + dir + "': " + why);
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

}  // namespace dem
