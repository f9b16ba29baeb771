// Issue 34 defect 6: a scene file or `extends` base that cannot be read is a read error naming
// the file (exit status 2); the base was read as an empty scene and the run went on with
// defaults (899 balls, no walls).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "robustness/robustness_common.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"

namespace dem::robustness {
namespace {

constexpr uid_t kNobody = 65534;

// Runs `load` where file modes apply: as root (who reads any file) in a child that drops to
// user nobody. The child's exit status: 0 the expected SceneError, 1 another outcome.
int load_as_unprivileged(const std::function<void()>& load, const std::string& must_name) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (geteuid() == 0 && (setgid(kNobody) != 0 || setuid(kNobody) != 0)) _exit(77);
    try {
      load();
    } catch (const SceneError& e) {
      const std::string what = e.what();
      _exit(what.find(must_name) != std::string::npos &&
                    what.find("cannot be opened") != std::string::npos
                ? 0
                : 1);
    } catch (...) {
    }
    _exit(1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A folder every user may enter, with a base scene nobody may read.
fs::path unreadable_base_dir() {
  const fs::path dir = e2e::test_dir();
  fs::permissions(dir, fs::perms::all);
  for (fs::path p = dir.parent_path(); p != p.root_path(); p = p.parent_path())
    if ((fs::status(p).permissions() & fs::perms::others_exec) == fs::perms::none)
      return {};  // a parent that user nobody cannot enter: the test cannot be set up
  dem::test::write_text_file(dir / "base.toml", dem::test::read_text_file(e2e::compress_smoke()));
  fs::permissions(dir / "base.toml", fs::perms::none);
  dem::test::write_text_file(dir / "scene.toml", "extends = \"base.toml\"\n[run]\nsteps = 10\n");
  fs::permissions(dir / "scene.toml", fs::perms::all);
  return dir;
}

TEST(SceneRead, UnreadableExtendsBaseIsAReadErrorNamingIt) {
  const fs::path dir = unreadable_base_dir();
  if (dir.empty()) GTEST_SKIP() << "a parent of the test folder is closed to other users";
  const int status = load_as_unprivileged(
      [&] { load_scene_file((dir / "scene.toml").string(), {}); }, "base.toml");
  if (status == 77) GTEST_SKIP() << "cannot drop root privileges here";
  EXPECT_EQ(status, 0) << "the unreadable base was not refused with a read error naming it";
}

TEST(SceneRead, UnreadableTopLevelSceneIsAReadError) {
  const fs::path dir = unreadable_base_dir();
  if (dir.empty()) GTEST_SKIP() << "a parent of the test folder is closed to other users";
  const int status =
      load_as_unprivileged([&] { load_scene_file((dir / "base.toml").string(), {}); }, "base.toml");
  if (status == 77) GTEST_SKIP() << "cannot drop root privileges here";
  EXPECT_EQ(status, 0);
}

}  // namespace
}  // namespace dem::robustness
