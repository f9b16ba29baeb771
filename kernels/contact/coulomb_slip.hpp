// Coulomb slip of a contact whose shear force has an elastic part fs and a viscous part
// (fs_total = fs + viscous; SPEC 5.1): above the limit mu |Fn| the total shear is scaled onto
// the limit and the elastic part kept consistent with it, fs = scaled total - viscous (as
// LAMMPS gran/hooke/history does). Shared by the linear and Hertz-Mindlin laws.
#pragma once

#include "kernels/contact/geometry.hpp"

namespace dem {

// Returns whether the contact slipped.
KOKKOS_FORCEINLINE_FUNCTION bool coulomb_slip(Real limit, V3& fs, V3& fs_total) {
  const Real ft2 = norm2(fs_total);
  if (!(ft2 > limit * limit)) return false;
  const Real scale = ft2 > 0 ? limit / dsqrt(ft2) : Real(0);
  const V3 viscous = fs_total - fs;
  fs_total = scale * fs_total;
  fs = fs_total - viscous;
  return true;
}

}  // namespace dem
