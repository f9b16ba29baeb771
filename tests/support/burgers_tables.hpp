// Scene text shared by the scene tests: the tension and shear Burgers sets every Burgers
// model needs (Table 6.3 values, N/m and N s/m), to append to a scene.
#pragma once

namespace dem::testing {

inline constexpr const char* kBurgersTensionAndShear = R"(
[contact.burgers.tension]
km = 6e5
cm = 4.5e6
kk = 4.5e5
ck = 3.5e6
[contact.burgers.shear]
km = 6e5
cm = 4.5e6
kk = 4.5e5
ck = 3.5e6
)";

}  // namespace dem::testing
