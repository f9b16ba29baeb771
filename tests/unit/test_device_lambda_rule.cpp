// nvcc's rule for device lambdas (docs/gpu.md): none may be defined inside the generic
// lambdas that with_backend() calls. scripts/check_cuda_build.sh is the real check, but it
// needs nvcc and about an hour on two cores; this scan of src/ and kernels/ catches the
// pattern in every CPU build (8d1eb95 broke the CUDA build with it, unnoticed for days).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string without_line_comments(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::size_t slash = line.find("//");
    out += (slash == std::string::npos ? line : line.substr(0, slash)) + "\n";
  }
  return out;
}

// Line numbers of the device lambdas in the bodies of lambdas passed to with_backend().
std::vector<int> device_lambdas_in_with_backend(const std::string& source) {
  const std::string text = without_line_comments(source);
  std::vector<int> lines;
  for (std::size_t at = text.find("with_backend("); at != std::string::npos;
       at = text.find("with_backend(", at + 1)) {
    const std::size_t open = text.find('{', at);
    if (open == std::string::npos) break;
    std::size_t end = open;
    for (int depth = 0; end < text.size(); ++end) {
      if (text[end] == '{') ++depth;
      if (text[end] == '}' && --depth == 0) break;
    }
    for (const char* macro : {"KOKKOS_LAMBDA", "KOKKOS_CLASS_LAMBDA"})
      for (std::size_t p = text.find(macro, open); p < end; p = text.find(macro, p + 1))
        lines.push_back(1 + static_cast<int>(std::count(text.begin(), text.begin() + p, '\n')));
  }
  return lines;
}

TEST(DeviceLambdaRule, TheScanFindsADeviceLambdaInsideWithBackend) {
  const std::string bad =
      "void f() {\n"
      "  with_backend(backend_, [&](auto exec) {\n"
      "    Kokkos::parallel_reduce(\"n\", Policy(exec, 0, n),\n"
      "        KOKKOS_LAMBDA(const int k, int& sum) { sum += 1; }, total);\n"
      "  });\n"
      "}\n";
  EXPECT_EQ(device_lambdas_in_with_backend(bad), std::vector<int>{4});
  const std::string good =
      "template <class Exec> int count(const Exec& exec) {\n"
      "  return reduce(exec, KOKKOS_LAMBDA(int k) { return k; });\n"
      "}\n"
      "void f() { with_backend(backend_, [&](auto exec) { n = count(exec); }); }\n"
      "// with_backend(b, [&](auto exec) { KOKKOS_LAMBDA in a comment });\n";
  EXPECT_TRUE(device_lambdas_in_with_backend(good).empty());
}

TEST(DeviceLambdaRule, NoSourceDefinesADeviceLambdaInsideWithBackend) {
  const fs::path root = fs::path(DEM_CONFIGS_DIR).parent_path();
  int files = 0;
  for (const char* dir : {"src", "kernels"})
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".hpp" && ext != ".cpp") continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      ++files;
      for (int line : device_lambdas_in_with_backend(text.str()))
        ADD_FAILURE() << entry.path().string() << ":" << line
                      << ": a device lambda inside with_backend's generic lambda (nvcc refuses "
                         "it): move the kernel into a function template of the execution space";
    }
  EXPECT_GT(files, 50);
}

}  // namespace
