// `dem plot RUN_DIR` and `dem report RUN_DIR`: run tools/dem_plot.py or tools/dem_report.py
// (Python 3 with Debian's matplotlib and h5py) on a run directory and return its exit
// status. The interpreter is $DEM_PYTHON, else /usr/bin/python3 (where Debian's
// python3-matplotlib lives), else python3 on the PATH; the scripts are in $DEM_TOOLS_DIR,
// else the source tree's tools/ (DEM_TOOLS_DIR).
#pragma once

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace dem::driver {

// `command` names the subcommand in messages; `script` is the file name in tools/.
inline int run_python_tool(const char* command, const char* script_name,
                           std::vector<std::string> tool_args) {
  const char* py_env = std::getenv("DEM_PYTHON");
  const std::string python =
      py_env ? py_env
             : (std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
  const char* tools_env = std::getenv("DEM_TOOLS_DIR");
#ifdef DEM_TOOLS_DIR
  const std::string tools = tools_env ? tools_env : DEM_TOOLS_DIR;
#else
  const std::string tools = tools_env ? tools_env : "tools";
#endif
  const std::string script = tools + "/" + script_name;
  if (!std::filesystem::is_regular_file(script)) {
    std::fprintf(stderr, "dem %s: the script '%s' is missing (set DEM_TOOLS_DIR)\n", command,
                 script.c_str());
    return 1;
  }
  std::vector<std::string> args{python, script};
  args.insert(args.end(), tool_args.begin(), tool_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);  // our lines first, then the script's
  pid_t pid;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "dem %s: cannot start '%s' (install python3-matplotlib python3-h5py)\n",
                 command, python.c_str());
    return 1;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

inline int run_plot_tool(const std::string& run_dir, const std::string& out_dir) {
  std::vector<std::string> args{run_dir};
  if (!out_dir.empty()) args.insert(args.end(), {"--out", out_dir});
  return run_python_tool("plot", "dem_plot.py", args);
}

inline int run_report_tool(const std::string& run_dir) {
  return run_python_tool("report", "dem_report.py", {run_dir});
}

}  // namespace dem::driver
