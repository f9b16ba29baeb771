// Test helper (header-only): runs the `dem` executable as a child process (fork/execve) with
// given arguments and extra environment variables, stdout and stderr redirected to files, and
// returns the exit status and both outputs. Also small file helpers for end-to-end tests: a
// per-test scratch directory under DEM_TEST_TMP, reading and writing text files.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace dem::test {

// One environment change for the child: a value sets (or replaces) the variable, no value
// removes it.
struct EnvVar {
  std::string name;
  std::optional<std::string> value;
};

struct DemResult {
  int status = -1;      // exit status; 128 + signal number when killed by a signal
  std::string out;      // everything the child wrote to stdout
  std::string err;      // everything the child wrote to stderr
  std::string command;  // the command line, for failure messages

  // "command -> status N\nstdout:...\nstderr:..." for EXPECT_... << diagnostics.
  std::string describe() const {
    return command + " -> status " + std::to_string(status) + "\n--- stdout:\n" + out +
           "\n--- stderr:\n" + err;
  }
};

// The `dem` executable under test (the DEM_BINARY compile definition).
inline std::string dem_binary() {
#ifdef DEM_BINARY
  return DEM_BINARY;
#else
  const char* p = std::getenv("DEM_BINARY");
  if (!p) throw std::runtime_error("run_dem: DEM_BINARY is not defined");
  return p;
#endif
}

// Root of the scratch space of the tests (DEM_TEST_TMP, else the system temp directory).
inline std::filesystem::path test_tmp_root() {
#ifdef DEM_TEST_TMP
  return std::filesystem::path(DEM_TEST_TMP);
#else
  return std::filesystem::temp_directory_path() / "dem-test-tmp";
#endif
}

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// A fresh, empty directory `<test tmp>/<group>/<name>` (removed first if present). Use a
// name unique to the test: CTest may run tests in parallel.
inline std::filesystem::path fresh_dir(const std::string& group, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = test_tmp_root() / group / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

namespace detail {

// `name=value` strings for execve: the current environment with `changes` applied (a later
// change of the same variable wins).
inline std::vector<std::string> child_environment(const std::vector<EnvVar>& changes) {
  auto changed = [&](const std::string& name) {
    for (const EnvVar& c : changes)
      if (c.name == name) return true;
    return false;
  };
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    if (!changed(entry.substr(0, entry.find('=')))) env.push_back(entry);
  }
  for (std::size_t i = 0; i < changes.size(); ++i) {
    bool overridden = false;
    for (std::size_t j = i + 1; j < changes.size(); ++j)
      overridden = overridden || changes[j].name == changes[i].name;
    if (!overridden && changes[i].value) env.push_back(changes[i].name + "=" + *changes[i].value);
  }
  return env;
}

inline std::string quote(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\n'\"\\$*?[]{}()<>|&;") == std::string::npos) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace detail

// Called in the parent while the child runs: its pid and the file its stdout goes to (to
// signal it when it has printed something).
using WhileRunning = std::function<void(pid_t, const std::filesystem::path& stdout_file)>;

// Runs `program args...` with the environment changes `env`, waits for it and returns its
// status and output. The outputs go through files in a private temporary directory, so a
// child writing a lot to both streams cannot block. Throws std::runtime_error when the
// child cannot be started at all.
inline DemResult run_program(const std::string& program, const std::vector<std::string>& args,
                             const std::vector<EnvVar>& env = {},
                             const WhileRunning& while_running = {}) {
  namespace fs = std::filesystem;
  DemResult result;
  result.command = "";
  for (const EnvVar& e : env)
    result.command += e.value ? e.name + "=" + detail::quote(*e.value) + " " : "-u " + e.name + " ";
  result.command += detail::quote(program);
  for (const std::string& a : args) result.command += " " + detail::quote(a);

  fs::create_directories(test_tmp_root());
  std::string dir_template = (test_tmp_root() / "run-dem-XXXXXX").string();
  if (!::mkdtemp(dir_template.data()))
    throw std::runtime_error("run_dem: mkdtemp failed: " + std::string(std::strerror(errno)));
  const fs::path io_dir = dir_template;
  const std::string out_path = (io_dir / "stdout").string();
  const std::string err_path = (io_dir / "stderr").string();

  // Everything the child needs is prepared before fork (no allocation after it).
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text = detail::child_environment(env);
  std::vector<char*> envp;
  for (std::string& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);

  const int out_fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (out_fd < 0 || err_fd < 0) {
    if (out_fd >= 0) ::close(out_fd);
    if (err_fd >= 0) ::close(err_fd);
    fs::remove_all(io_dir);
    throw std::runtime_error("run_dem: cannot create output files in " + io_dir.string());
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out_fd);
    ::close(err_fd);
    fs::remove_all(io_dir);
    throw std::runtime_error("run_dem: fork failed: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: stdin from /dev/null, stdout/stderr to the files, then exec.
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    ::execve(program.c_str(), argv.data(), envp.data());
    const char msg[] = "run_dem: execve failed\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out_fd);
  ::close(err_fd);
  if (while_running) while_running(pid, out_path);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0) {
    if (errno != EINTR) {
      fs::remove_all(io_dir);
      throw std::runtime_error("run_dem: waitpid failed: " + std::string(std::strerror(errno)));
    }
  }
  if (WIFEXITED(wstatus))
    result.status = WEXITSTATUS(wstatus);
  else if (WIFSIGNALED(wstatus))
    result.status = 128 + WTERMSIG(wstatus);
  result.out = read_text_file(out_path);
  result.err = read_text_file(err_path);
  fs::remove_all(io_dir);
  return result;
}

// Runs the `dem` executable under test: run_dem({"run", "scene.toml", "--out", dir}).
inline DemResult run_dem(const std::vector<std::string>& args, const std::vector<EnvVar>& env = {},
                         const WhileRunning& while_running = {}) {
  return run_program(dem_binary(), args, env, while_running);
}

}  // namespace dem::test
