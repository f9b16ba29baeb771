// The embedded default scene (configs/default.toml, compiled into the binary).
#pragma once
#include <string_view>

namespace dem {
std::string_view default_scene_toml();
}
