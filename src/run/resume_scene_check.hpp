// `dem run --resume DIR`: the scene a run goes on with (DIR/scene.toml with the --set
// overrides) must be the one its checkpoint recorded (RunCheckpoint::scene, show_scene of
// the scene the run started with), except for the keys an extension may change. A
// hand-edited DIR/scene.toml with other physics would silently mix two models in one run.
#pragma once

#include <string>

namespace dem {

// The keys (table.key) that give a run's length, the only ones `--set` may change when a run
// goes on: run.steps, run.time, run.max_axial_strain, run.max_distortional_strain.
bool resume_may_extend(const std::string& key_path);

// The keys a resumed scene may differ in: its length (resume_may_extend) and run.backend
// (`--backend`; results are bit-identical across backends).
bool resume_may_change(const std::string& section, const std::string& key);

// Compares two show_scene texts key by key (comments aside) outside resume_may_change (those
// keys may also be missing from `recorded`: an earlier engine's scene); throws
// std::invalid_argument naming `scene_file`, the first differing key and both values.
void check_resume_scene(const std::string& recorded, const std::string& current,
                        const std::string& scene_file, const std::string& checkpoint_file);

}  // namespace dem
