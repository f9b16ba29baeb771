// The Applies conditions of the scene schema (scene_schema.hpp).
#include "scene/scene_schema.hpp"

namespace dem::scene_schema {

bool applies(Applies a, const Context& c) {
  switch (a) {
    case Applies::always:
      return true;
    case Applies::stiffness_models:
      return !c.hertz;
    case Applies::hertz:
      return c.hertz;
    case Applies::platen:
      return c.platen;
    case Applies::cylinder:
      return !c.platen;
    case Applies::packed:
      return !c.ball_file;
    case Applies::ball_file:
      return c.ball_file;
  }
  return false;
}

std::string_view applies_text(Applies a) {
  switch (a) {
    case Applies::always:
      return "";
    case Applies::stiffness_models:
      return "not `hertz-mindlin`";
    case Applies::hertz:
      return "`hertz-mindlin`";
    case Applies::platen:
      return "platen";
    case Applies::cylinder:
      return "cylinder";
    case Applies::packed:
      return "packed balls";
    case Applies::ball_file:
      return "a ball file";
  }
  return "";
}

}  // namespace dem::scene_schema
