// The engine is compiled with -ffp-contract=off so that a * b + c rounds twice on every
// backend and instruction set: the AVX-512 fast paths, the generic kernels and a GPU build
// give the same bits only if none of them fuses (ARCHITECTURE.md, determinism). A library's
// explicit FMA kernels ignore that flag (Eigen's matrix products did, in
// Engine::set_clump_spin), so the built binary is read back: no fused multiply-add
// instruction anywhere in `dem`.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <regex>
#include <string>

namespace {

TEST(NoFusedMultiplyAdd, TheDemBinaryHasNoFmaInstruction) {
  const std::string cmd = std::string("objdump -d --no-show-raw-insn -C '") + DEM_BINARY + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe) << "cannot run: " << cmd;
  // vfmadd231pd, vfnmsub213sd, vfmaddsub132pd, ... (FMA3 and AVX-512, any width).
  const std::regex fma(R"(\bvfn?m(add|sub)(sub|add)?[0-9]{3}[ps][sdh]\b)");
  const std::regex function(R"(^[0-9a-f]+ <(.*)>:$)");
  std::string line, current, found;
  long lines = 0, hits = 0;
  char buf[4096];
  while (fgets(buf, sizeof buf, pipe.get())) {
    line = buf;
    if (!line.empty() && line.back() == '\n') line.pop_back();
    ++lines;
    std::smatch m;
    if (std::regex_match(line, m, function)) {
      current = m[1];
    } else if (line.find("vf") != std::string::npos && std::regex_search(line, fma)) {
      if (hits++ < 5) found += "\n  in " + current + ":" + line;
    }
  }
  ASSERT_GT(lines, 10000) << "objdump printed too little of " << DEM_BINARY << " (" << cmd << ")";
  EXPECT_EQ(hits, 0) << "fused multiply-add instructions in " << DEM_BINARY << found;
}

}  // namespace
