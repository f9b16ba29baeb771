// `dem plot RUN_DIR`: runs tools/dem_plot.py (Python 3 with Debian's matplotlib and h5py)
// on a run directory and returns its exit status. The interpreter is $DEM_PYTHON, else
// /usr/bin/python3 (where Debian's python3-matplotlib lives), else python3 on the PATH;
// the script is $DEM_TOOLS_DIR/dem_plot.py, else the source tree's tools/ (DEM_TOOLS_DIR).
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

inline int run_plot_tool(const std::string& run_dir, const std::string& out_dir) {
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
  const std::string script = tools + "/dem_plot.py";
  if (!std::filesystem::is_regular_file(script)) {
    std::fprintf(stderr, "dem plot: the plotting script '%s' is missing (set DEM_TOOLS_DIR)\n",
                 script.c_str());
    return 1;
  }
  std::vector<std::string> args{python, script, run_dir};
  if (!out_dir.empty()) args.insert(args.end(), {"--out", out_dir});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "dem plot: cannot start '%s' (install python3-matplotlib python3-h5py)\n",
                 python.c_str());
    return 1;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace dem::driver
