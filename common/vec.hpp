// Vectors. Every scene is stored in 3-D; a 2-D scene has z = 0 throughout
// and its outputs omit the z columns.
#pragma once
#include <Eigen/Core>

// The engine's hot functions (a step, the accelerations, the per-step
// tracking) are compiled with every call inside them inlined: the kernel
// files instantiate many of them, and GCC's unit-growth limit otherwise stops
// inlining even Vec3 arithmetic and the pair kinematics (docs/schemes.md,
// "Cost per contact-step").
#if defined(__GNUC__)
#define DEMLAB_HOT [[gnu::flatten]]
#else
#define DEMLAB_HOT
#endif

namespace demlab {
using Vec3 = Eigen::Vector3d;
} // namespace demlab
