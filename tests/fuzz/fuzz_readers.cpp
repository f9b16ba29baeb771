// dem_fuzz_readers: a seeded mutation fuzzer of the two readers of user files (issue 34),
// the scene reader (load_scene_text) and the specimen reader (read_specimen). Built with the
// project's compiler (no libFuzzer needed); run it under the `debug` preset so that
// AddressSanitizer and UndefinedBehaviorSanitizer turn memory and UB errors into crashes.
//
//   dem_fuzz_readers --corpus DIR [--corpus DIR ...] [--seconds S] [--seed N] [--work DIR]
//
// The DIRs hold seed inputs: *.toml scenes and *.h5 specimens (tests/fuzz/corpus, committed,
// with configs/smoke and configs/verification for more scenes). Each iteration takes a seed and
// mutates it: scenes byte-wise and token-wise (flips, deletions, duplications, splices, TOML
// tokens and extreme numbers), specimens structurally through HDF5 (datasets replaced by
// other lengths, types and values: NaN, inf, negative, huge; datasets and attributes removed
// or garbled; the file truncated or bytes flipped). The oracle: the reader either accepts the
// input or refuses it with its documented error (SceneError; std::invalid_argument starting
// "specimen '"), and what it accepts reads back as the seed's content (the integrity check).
// Anything else (another exception, a sanitizer report, a crash) is a finding: the input is kept
// under WORK/findings/ and the exit status is 1. The input being read is always WORK/current.*
// first, so a crash leaves it behind. Deterministic for a seed: the same --seed and --seconds bound
// replay the same inputs (time only ends the loop).
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "output/specimen_file.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"

namespace fs = std::filesystem;

namespace {

using Rng = std::mt19937_64;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::size_t pick(Rng& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

// Tokens that reach the reader's branches: structure, types, extremes, known keys.
const std::vector<std::string> kTokens = {"=",
                                          "[",
                                          "]",
                                          "[[",
                                          "]]",
                                          "{",
                                          "}",
                                          ",",
                                          "\"",
                                          "'",
                                          "\n",
                                          "#",
                                          ".",
                                          "-",
                                          "+",
                                          "e",
                                          "0x",
                                          "true",
                                          "false",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "1e308",
                                          "-1e308",
                                          "1e-320",
                                          "0",
                                          "-1",
                                          "-0.0",
                                          "9223372036854775807",
                                          "99999999999999999999",
                                          "1.5",
                                          "\"\"",
                                          "[]",
                                          "{}",
                                          "[[wall]]",
                                          "[[ball]]",
                                          "[run]",
                                          "[pack]",
                                          "[material]",
                                          "[contact]",
                                          "[bonds]",
                                          "[prepare]",
                                          "[timestep]",
                                          "[motion]",
                                          "[clumps]",
                                          "[output]",
                                          "extends = \"missing.toml\"",
                                          "extends = \"/dev/null\"",
                                          "model = \"burgers\"",
                                          "model = \"hertz-mindlin\"",
                                          "stiffness = \"contact\"",
                                          "count = 100000000000",
                                          "radius = 1e-9",
                                          "steps = -5",
                                          "history_every = 0",
                                          "velocity = [1, 2]",
                                          "normal = [0, 0, 0]",
                                          "type = \"cylinder\"",
                                          "name = \"top\"",
                                          "file = \"missing.csv\"",
                                          "fixed = true",
                                          "scale = 0",
                                          "time = 1e300",
                                          "precision = \"float\""};

std::string mutate_text(Rng& rng, std::string s, const std::vector<std::string>& seeds) {
  const int n = 1 + static_cast<int>(pick(rng, 4));
  for (int m = 0; m < n; ++m) {
    const std::size_t at = pick(rng, s.size() + 1);
    switch (pick(rng, 7)) {
      case 0:  // flip a byte
        if (!s.empty()) s[pick(rng, s.size())] ^= static_cast<char>(1u << pick(rng, 8));
        break;
      case 1:  // delete a range
        if (!s.empty()) s.erase(at == s.size() ? at - 1 : at, 1 + pick(rng, 32));
        break;
      case 2: {  // duplicate a range
        const std::size_t len =
            std::min<std::size_t>(1 + pick(rng, 64), s.size() - std::min(at, s.size()));
        s.insert(at, s.substr(std::min(at, s.size()), len));
        break;
      }
      case 3:  // insert a token
      case 4:
        s.insert(at, kTokens[pick(rng, kTokens.size())]);
        break;
      case 5: {  // splice another seed's lines in
        const std::string& o = seeds[pick(rng, seeds.size())];
        const std::size_t from = pick(rng, o.size() + 1);
        s.insert(at, o.substr(from, pick(rng, 200)));
        break;
      }
      case 6: {  // replace a number-like run with an extreme
        const std::size_t d = s.find_first_of("0123456789", at);
        if (d != std::string::npos) {
          const std::size_t e = s.find_first_not_of("0123456789.e-+", d);
          s.replace(d, (e == std::string::npos ? s.size() : e) - d, kTokens[17 + pick(rng, 12)]);
        }
        break;
      }
    }
  }
  return s;
}

// ---- specimens: structural damage through the HDF5 C API --------------------------------

const std::vector<std::string> kDatasets = {"balls/position", "balls/radius", "balls/velocity",
                                            "balls/spin",     "walls/point",  "walls/normal",
                                            "walls/radius",   "walls/height", "walls/active",
                                            "bonds/ball_i",   "bonds/ball_j", "bonds/state"};
const std::vector<std::string> kAttributes = {"wall_names", "scene", "preparation",
                                              "engine_version", "content_hash"};

double extreme(Rng& rng) {
  const double v[] = {std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity(),
                      -1.0,
                      0.0,
                      -0.0,
                      1e30,
                      -1e30,
                      1e-310,
                      1.0,
                      2.0,
                      0.5,
                      3.0,
                      1e9};
  return v[pick(rng, std::size(v))];
}

void replace_dataset(hid_t file, const std::string& name, Rng& rng) {
  const bool as_int = pick(rng, 2) == 0;
  const hsize_t rows = pick(rng, 4) == 0 ? 0 : 1 + pick(rng, 300);
  const hsize_t width = pick(rng, 3) == 0 ? 1 + pick(rng, 4)
                                          : (name.find("position") != std::string::npos ||
                                                     name.find("velocity") != std::string::npos ||
                                                     name.find("spin") != std::string::npos ||
                                                     name.find("point") != std::string::npos ||
                                                     name.find("normal") != std::string::npos
                                                 ? 3
                                                 : 1);
  std::vector<double> d(rows * width);
  std::vector<std::int64_t> i(rows * width);
  for (std::size_t k = 0; k < d.size(); ++k) {
    d[k] =
        pick(rng, 3) == 0 ? extreme(rng) : std::uniform_real_distribution<double>(-0.1, 0.1)(rng);
    const std::int64_t iv[] = {0, 1, 2, 3, -1, 7, 1 << 30, INT64_MAX, INT64_MIN, 150};
    i[k] = iv[pick(rng, std::size(iv))];
  }
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, name.c_str(), H5P_DEFAULT);
  const hsize_t dims[2] = {rows, width};
  const hid_t space = H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr);
  const hid_t type = as_int ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  const hid_t ds =
      H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0 && rows > 0) {
    if (as_int)
      H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, i.data());
    else
      H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data());
  }
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
}

void replace_attribute(hid_t file, const std::string& name, Rng& rng) {
  if (H5Aexists(file, name.c_str()) > 0) H5Adelete(file, name.c_str());
  if (pick(rng, 3) == 0) return;  // removed
  const char* values[] = {"",
                          "top\nbottom",
                          "top\ntop\nbottom\ncylinder",
                          "\n\n\n",
                          "x",
                          "[run]\nsteps = 1\n",
                          "not toml [[[",
                          "0000000000000000"};
  const std::string v = values[pick(rng, std::size(values))];
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, v.empty() ? 1 : v.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, type, v.empty() ? "" : v.data());
    H5Aclose(a);
  }
  H5Sclose(space);
  H5Tclose(type);
}

void mutate_specimen(Rng& rng, const fs::path& path) {
  const std::size_t kind = pick(rng, 10);
  if (kind >= 8) {  // byte damage of the file itself
    std::string bytes = slurp(path);
    if (kind == 8 && !bytes.empty()) {
      bytes.resize(pick(rng, bytes.size()));
    } else {
      for (int k = 0; k < 1 + static_cast<int>(pick(rng, 8)) && !bytes.empty(); ++k)
        bytes[pick(rng, bytes.size())] ^= static_cast<char>(1u << pick(rng, 8));
    }
    spit(path, bytes);
    return;
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) return;
  const int n = 1 + static_cast<int>(pick(rng, 3));
  for (int m = 0; m < n; ++m) {
    if (pick(rng, 4) == 0) {
      replace_attribute(file, kAttributes[pick(rng, kAttributes.size())], rng);
    } else if (pick(rng, 6) == 0) {
      const std::string& name = kDatasets[pick(rng, kDatasets.size())];
      if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0)
        H5Ldelete(file, name.c_str(), H5P_DEFAULT);
    } else {
      replace_dataset(file, kDatasets[pick(rng, kDatasets.size())], rng);
    }
  }
  H5Fclose(file);
}

struct Stats {
  long inputs = 0, accepted = 0, refused = 0, findings = 0;
};

void finding(const fs::path& work, const fs::path& input, const std::string& what, Stats& st) {
  const fs::path dir = work / "findings";
  fs::create_directories(dir);
  const fs::path kept =
      dir / ("finding-" + std::to_string(st.findings) + input.extension().string());
  fs::copy_file(input, kept, fs::copy_options::overwrite_existing);
  std::cerr << "finding: " << kept.string() << ": " << what << "\n";
  ++st.findings;
}

void check_scene(const std::string& text, const fs::path& work, Stats& st) {
  const fs::path current = work / "current.toml";
  spit(current, text);
  try {
    (void)dem::load_scene_text(text, current.string());
    ++st.accepted;
  } catch (const dem::SceneError&) {
    ++st.refused;
  } catch (const std::exception& e) {
    finding(work, current, std::string("not a SceneError: ") + e.what(), st);
  }
}

// Bitwise equality of what the reader returns (NaN included).
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool same_content(const dem::Specimen& a, const dem::Specimen& b) {
  if (!same_bytes(a.balls.x, b.balls.x) || !same_bytes(a.balls.r, b.balls.r) ||
      !same_bytes(a.balls.v, b.balls.v) || !same_bytes(a.balls.w, b.balls.w) ||
      a.walls.size() != b.walls.size() || a.bonds.size() != b.bonds.size() || a.scene != b.scene ||
      a.preparation != b.preparation || a.engine_version != b.engine_version)
    return false;
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    const auto &u = a.walls[k], &w = b.walls[k];
    if (u.name != w.name || u.point != w.point || u.normal != w.normal || u.radius != w.radius ||
        u.height != w.height || u.active != w.active)
      return false;
  }
  for (std::size_t k = 0; k < a.bonds.size(); ++k)
    if (a.bonds[k].gi != b.bonds[k].gi || a.bonds[k].gj != b.bonds[k].gj ||
        a.bonds[k].state != b.bonds[k].state)
      return false;
  return true;
}

// `seed`: the specimen the input was made from, as the reader returns it.
void check_specimen(const fs::path& current, const dem::Specimen& seed, const fs::path& work,
                    Stats& st) {
  try {
    const dem::Specimen got = dem::read_specimen(current.string());
    ++st.accepted;
    if (!same_content(got, seed))
      finding(work, current, "a changed specimen passed the integrity check", st);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("specimen '", 0) == 0)
      ++st.refused;
    else
      finding(work, current, std::string("message does not name the specimen: ") + e.what(), st);
  } catch (const std::exception& e) {
    finding(work, current, std::string("not an invalid_argument: ") + e.what(), st);
  }
}

int usage() {
  std::cerr << "usage: dem_fuzz_readers --corpus DIR [--corpus DIR ...] [--seconds S] "
               "[--seed N] [--work DIR]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> corpora;
  fs::path work = fs::temp_directory_path() / "dem-fuzz";
  double seconds = 10;
  std::uint64_t seed = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (k + 1 >= argc) return usage();
    const std::string v = argv[++k];
    try {
      if (a == "--corpus")
        corpora.push_back(v);
      else if (a == "--work")
        work = v;
      else if (a == "--seconds")
        seconds = std::stod(v);
      else if (a == "--seed")
        seed = std::stoull(v);
      else
        return usage();
    } catch (const std::exception&) {
      return usage();
    }
  }
  if (corpora.empty()) return usage();
  std::vector<std::string> scenes;
  std::vector<fs::path> specimens;
  for (const fs::path& dir : corpora) {
    if (!fs::is_directory(dir)) {
      std::cerr << "dem_fuzz_readers: --corpus " << dir << ": not a directory\n";
      return 2;
    }
    std::vector<fs::path> files;  // sorted: the same seed replays the same inputs
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      if (f.extension() == ".toml") scenes.push_back(slurp(f));
      if (f.extension() == ".h5") specimens.push_back(f);
    }
  }
  if (scenes.empty() || specimens.empty()) {
    std::cerr << "dem_fuzz_readers: the corpora need *.toml and *.h5 seeds\n";
    return 2;
  }
  fs::create_directories(work);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::vector<dem::Specimen> seed_content;
  for (const fs::path& p : specimens) {
    try {
      seed_content.push_back(dem::read_specimen(p.string()));
    } catch (const std::exception& e) {
      std::cerr << "dem_fuzz_readers: seed " << p << " is not a good specimen: " << e.what()
                << "\n";
      return 2;
    }
  }
  Rng rng(seed);
  Stats scene_stats, specimen_stats;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (elapsed() < seconds) {
    if (pick(rng, 2) == 0) {
      const std::string& s = scenes[pick(rng, scenes.size())];
      check_scene(mutate_text(rng, s, scenes), work, scene_stats);
      ++scene_stats.inputs;
    } else {
      const std::size_t k = pick(rng, specimens.size());
      const fs::path current = work / "current.h5";
      fs::copy_file(specimens[k], current, fs::copy_options::overwrite_existing);
      mutate_specimen(rng, current);
      check_specimen(current, seed_content[k], work, specimen_stats);
      ++specimen_stats.inputs;
    }
  }
  std::printf(
      "dem_fuzz_readers: seed %llu, %.0f s: scenes %ld inputs (%ld accepted, %ld refused), "
      "specimens %ld inputs (%ld accepted, %ld refused), %ld findings\n",
      static_cast<unsigned long long>(seed), elapsed(), scene_stats.inputs, scene_stats.accepted,
      scene_stats.refused, specimen_stats.inputs, specimen_stats.accepted, specimen_stats.refused,
      scene_stats.findings + specimen_stats.findings);
  return scene_stats.findings + specimen_stats.findings > 0 ? 1 : 0;
}
