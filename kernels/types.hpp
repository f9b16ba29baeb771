// Scalar and View types shared by every kernel. Real is the precision of state and forces;
// reductions always accumulate in double (kernels/reduce.hpp).
#pragma once

#include <Kokkos_Core.hpp>

#include <cstdint>

namespace dem {

#ifdef DEM_SINGLE_PRECISION
using Real = float;
#else
using Real = double;
#endif

// All compiled backends of one build share one memory space: HostSpace for Serial/OpenMP
// builds, the default execution space's for a device build (DEM_DEVICE_MEMORY, set by CMake).
// 3-vectors: the three components of one item share a cache line on CPUs (pairs read the
// other ball's state at random); on a device the component-major layout coalesces.
#if defined(DEM_DEVICE_MEMORY)
using MemSpace = Kokkos::DefaultExecutionSpace::memory_space;
using Vec3Layout = Kokkos::LayoutLeft;
#else
using MemSpace = Kokkos::HostSpace;
using Vec3Layout = Kokkos::LayoutRight;
#endif

using RealView = Kokkos::View<Real*, MemSpace>;
using Vec3View = Kokkos::View<Real* [3], Vec3Layout, MemSpace>;
using IntView = Kokkos::View<int*, MemSpace>;
using DoubleView = Kokkos::View<double*, MemSpace>;

// A ball's global id: 64-bit and separate from its local index (the place of its data in this
// process's arrays, which a reordering or a migration changes). Contacts, bonds and break
// records are keyed by global ids (kernels/contact_set.hpp).
using GlobalId = std::int64_t;
using GidView = Kokkos::View<GlobalId*, MemSpace>;

}  // namespace dem
