// Kernels of one ball-ball contact law (src/engine/ball_law.hpp), compiled on their own.
#include "engine/ball_contacts_impl.hpp"
#include "engine/ball_law.hpp"

namespace dem {
template class BallContacts<HertzMindlinLaw>;
}  // namespace dem
