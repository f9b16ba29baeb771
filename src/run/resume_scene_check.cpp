#include "run/resume_scene_check.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

namespace dem {

namespace {

struct Entry {
  std::string section, key, line;
};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// show_scene prints one `key = value  # unit, meaning` per line under `[table]` or
// `[[array]]` headers; the comment is the same on both sides (the same code printed it).
std::vector<Entry> entries(const std::string& text) {
  std::vector<Entry> out;
  std::istringstream in(text);
  std::string section, counted;
  int index = -1;
  for (std::string line; std::getline(in, line);) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (t[0] == '[') {
      // Array tables are told apart by their position: wall[0], wall[1], ...
      if (t.rfind("[[", 0) == 0) {
        index = t == counted ? index + 1 : 0;
        counted = t;
        section = t.substr(2, t.find("]]") - 2) + "[" + std::to_string(index) + "]";
      } else {
        section = t.substr(1, t.find(']') - 1);
      }
      continue;
    }
    out.push_back({section, trim(t.substr(0, t.find('='))), t});
  }
  return out;
}

// The value of a `key = value  # comment` line, for messages.
std::string value(const std::string& line) {
  const std::string v = line.substr(line.find('=') + 1);
  return trim(v.substr(0, v.find("  #")));
}

}  // namespace

bool resume_may_extend(const std::string& key_path) {
  return key_path == "run.steps" || key_path == "run.time" || key_path == "run.max_axial_strain" ||
         key_path == "run.max_distortional_strain";
}

bool resume_may_change(const std::string& section, const std::string& key) {
  return resume_may_extend(section + "." + key) || (section == "run" && key == "backend");
}

void check_resume_scene(const std::string& recorded, const std::string& current,
                        const std::string& scene_file, const std::string& checkpoint_file) {
  auto refuse = [&](const std::string& what) {
    throw std::invalid_argument(
        "--resume: " + scene_file + " differs from the scene the checkpoint " + checkpoint_file +
        " recorded: " + what +
        "; only run.steps, run.time, run.max_axial_strain, run.max_distortional_strain (and "
        "run.backend) may change when a run goes on");
  };
  // The keys that may change are left out of the comparison, so a scene recorded before one
  // of them existed (a checkpoint of an earlier engine) still fits.
  const auto fixed = [](std::vector<Entry> all) {
    std::erase_if(all, [](const Entry& e) { return resume_may_change(e.section, e.key); });
    return all;
  };
  const std::vector<Entry> a = fixed(entries(recorded)), b = fixed(entries(current));
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i].section != b[i].section || a[i].key != b[i].key)
      refuse("its keys differ from " + a[i].section + "." + a[i].key + " on");
    if (a[i].line != b[i].line)
      refuse(a[i].section + "." + a[i].key + " was " + value(a[i].line) + ", is " +
             value(b[i].line));
  }
  if (a.size() != b.size())
    refuse(std::to_string(a.size()) + " keys recorded, " + std::to_string(b.size()) + " now");
}

}  // namespace dem
