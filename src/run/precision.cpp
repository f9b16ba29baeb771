#include "run/precision.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "kernels/types.hpp"

extern char** environ;

namespace dem {

const char* built_precision() { return sizeof(Real) == sizeof(double) ? "double" : "float"; }

bool needs_other_precision(const std::string& precision) {
  return !precision.empty() && precision != built_precision();
}

std::string precision_binary(const std::string& precision) {
  namespace fs = std::filesystem;
  const fs::path self = fs::read_symlink("/proc/self/exe");
  if (precision == "float") {
    const fs::path sibling = self.parent_path() / "dem-float";
    if (fs::is_regular_file(sibling)) return sibling.string();
    throw std::runtime_error(
        "run.precision = \"float\": this dem is built with double and there is no float "
        "engine at " +
        sibling.string() + "; build it with `cmake --build " +
        self.parent_path().parent_path().string() + " --target dem-float`");
  }
  throw std::runtime_error("run.precision = \"" + precision + "\": this dem (" + self.string() +
                           ") is built with " + built_precision() +
                           "; run the double build (the openmp preset's build/openmp/bin/dem)");
}

void require_specimen_for_other_precision(const Scene& scene, const std::string& specimen) {
  if (!needs_other_precision(scene.run.precision) || !scene.prepare.enabled || !specimen.empty())
    return;
  throw std::invalid_argument(
      "run.precision = \"" + scene.run.precision + "\" starts from a specimen prepared in " +
      built_precision() +
      " (the float engine cannot settle a specimen to prepare.equilibrium_ratio): "
      "`dem prepare SCENE --out S`, then `dem run SCENE --specimen S/specimen.h5` with "
      "run.precision set, or `dem tradeoff SCENE --vary 'run.precision=\"float\",\"double\"'`");
}

int run_process(const std::string& binary, const std::vector<std::string>& args) {
  std::vector<std::string> all{binary};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid;
  if (posix_spawn(&pid, binary.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start '" + binary + "'");
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw std::runtime_error("lost the process '" + binary + "'");
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace dem
