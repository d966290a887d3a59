// The frictional Tsuji pair loop over vector lanes (AVX2: 4 pairs a
// vector; phase B also on AVX-512: 8), for the splitting schemes' scatter
// (granular_system.hpp), and the frictional kick and drift on AVX2 lanes.
//
// The loop runs in three phases over a chunk of the pair list:
//   A (AVX2, list order): each pair's separation and the touch test; a
//     pair that opens or ends an episode goes through the scalar loop
//     (pair_force_friction) whole, as does every episode bookkeeping; a
//     touching pair with an open episode joins the batch.
//   B (vector, granular_friction_lanes.inc, compiled for AVX2 in
//     granular_friction_simd.cpp and for AVX-512 in
//     granular_friction_avx512.cpp): the batch's normal contact, Tsuji
//     force, slip velocities, spring carry, Coulomb test and torques, each
//     lane the scalar loop's operations in the scalar loop's order (no
//     multiply-add is contracted: -ffp-contract=off, and for AVX-512, whose
//     target brings FMA, the same again by pragma); branches become selects.
//   C (scalar, list order): the springs written back, the episodes' largest
//     overlaps, and the forces added to the bodies exactly as the scalar
//     loop adds them.
// So a run's bits are the scalar loop's on every kernel and thread count
// (tests/dem/test_granular_simd.cpp compares whole runs).
//
// Which kernel a run uses is chosen once per run (pick_friction_kernel: the
// widest the CPU has, or DEMLAB_FRICTION_KERNEL = scalar | avx2 | avx512 |
// auto); the released binary is plain x86-64 and runs the vector code only
// where the CPU has it. (With phase B on AVX-512, the records transposed, a
// settled bed's whole step is 10-20 % faster than on AVX2 on the AMD EPYC
// of the measurements, the only CPU it was measured on; an earlier AVX-512
// build that gathered every value was slower: docs/friction.md.)
#pragma once

#include <cstddef>
#include <cstdint>

namespace demlab::dem {

enum class FrictionKernel : std::uint8_t { scalar, avx2, avx512 };

/// The kernel of this run: DEMLAB_FRICTION_KERNEL when set (InputError,
/// exit 2, for an unknown name or a kernel this CPU lacks), else the widest
/// the CPU has (scalar off x86-64).
FrictionKernel pick_friction_kernel();
const char* friction_kernel_name(FrictionKernel k);

/// Lanes of one phase-B call (a multiple of 8).
inline constexpr int friction_batch = 64;

/// Touching pairs with an open episode: inputs from phase A, outputs of
/// phase B, lane by lane.
struct FrictionBatch {
    int n = 0;
    alignas(64) std::int32_t i[friction_batch], j[friction_batch], slot[friction_batch];
    alignas(64) double dx[friction_batch], dy[friction_batch], dz[friction_batch];
    alignas(64) double d2[friction_batch], R[friction_batch];
    // outputs: what the scatter adds to body i's acceleration (m_i^-1 f)
    // and j's (m_j^-1 (-f)) and subtracts from their angular accelerations
    // ((r/I) n x Ft), each the scalar loop's product; the spring and the
    // overlap
    alignas(64) double aix[friction_batch], aiy[friction_batch], aiz[friction_batch];
    alignas(64) double ajx[friction_batch], ajy[friction_batch], ajz[friction_batch];
    alignas(64) double wix[friction_batch], wiy[friction_batch], wiz[friction_batch];
    alignas(64) double wjx[friction_batch], wjy[friction_batch], wjz[friction_batch];
    alignas(64) double sx[friction_batch], sy[friction_batch], sz[friction_batch];
    alignas(64) double ov[friction_batch];
};

/// What phase B reads besides the batch: the Tsuji law (k, a), the force
/// floor (force_end: F = max(F, floor)), the one friction rule (mindlin or
/// linear kt, mu, damping), the step, and the bodies' arrays.
struct FrictionBatchParams {
    double k, a, floor;
    bool force_end;
    double mu, kt, damping;
    bool mindlin;
    double dt;
    const double* kin;    // Bodies::kin, 16 doubles (two cache lines) a body, 64-byte aligned
    const double* spring; // PairSet::spring as x, y, z by slot
};

/// Phase B on lanes [0, b.n) (lanes beyond n up to the next multiple of 4
/// are filled from lane 0 first).
void friction_batch_avx2(FrictionBatch& b, const FrictionBatchParams& p);
/// The same eight pairs a vector (AVX-512 F; lanes up to the next multiple
/// of 8 filled from lane 0): granular_friction_avx512.cpp. Phases A and C
/// are the AVX2 kernel's.
void friction_batch_avx512(FrictionBatch& b, const FrictionBatchParams& p);

/// What phase A reads and writes of the bodies and the pair list. `keys`
/// are PairSet<Candidate>::keys (i and j as int32, then the three image
/// bytes, 12 bytes a pair).
struct FrictionScan {
    const void* keys;
    const std::int32_t* episode;
    double* last;
    const double* pos; // Bodies::pos: x, y, z, r a body, 32-byte aligned
    double lx, ly, lz;
    bool periodic;
    std::int32_t jend;         // a pair whose second body is here or beyond is a cross pair
    const void *pool, *spring; // the episodes' and springs' records (prefetched by slot)
    // the bodies' records are far beyond the caches (friction_far_bodies):
    // the second bodies' pos and kin are prefetched a few groups ahead
    bool far = false;
    const double* kin = nullptr; // Bodies::kin (prefetched only)
};

/// Bodies from which a frictional run takes its records to be beyond the
/// caches: their kin, pos and acc (224 bytes a body) are then beyond about
/// 8 MB. It then prefetches the second bodies' records at random (pos and
/// kin from phase A, acc before phase B) and the wall pairs' bodies, and the
/// kick streams kin and pos (docs/friction.md: the prefetches gain at 10^5
/// spheres and cost at 10^4).
inline constexpr int friction_far_bodies = 1 << 15;
/// friction_far_bodies, or DEMLAB_FRICTION_FAR_BODIES when set (a count
/// >= 0; InputError, exit 2, otherwise): the tests run the far paths on
/// small scenes with it.
int pick_friction_far_bodies();
/// The sizes of PairSet's OpenEpisode and Spring (asserted where the scan is called).
inline constexpr std::size_t friction_episode_bytes = 32, friction_spring_bytes = 24;

/// Phase A four pairs at a time from pair k on (vector lanes): each pair's
/// separation as the scalar loop computes it (pair_gap), `last` written,
/// the touching pairs appended to b and to `items` (lane numbers) in list
/// order, as long as every pair of a group of four either touches with an
/// open episode or neither touches nor has one, and none is a cross pair,
/// and the batch has room for four more (b.n <= friction_batch - 4, ni <=
/// items_cap - 4). Returns the first pair not taken: the scalar loop takes
/// the next group, or flushes.
std::size_t friction_scan_avx2(const FrictionScan& a, std::size_t k, std::size_t k1,
                               FrictionBatch& b, std::int32_t* items, int& ni, int items_cap);

/// What the frictional kick and drift (ManySystem::kick_drift) reads and
/// writes: the bodies' arrays (p* as px.., pw* as qx..), their records
/// (Bodies::kin, pos, acc: 64-byte aligned) and the step's coefficients;
/// with reset, the accelerations are then set to (g, 0) as init_accel
/// sets a free body's.
struct FrictionKick {
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *px, *py, *pz, *qx, *qy, *qz;
    const double *x0, *y0, *z0, *r, *inv_I, *inv_m;
    double *kin, *pos, *acc;
    double h0, h1, dt, h2;
    bool reset;
    double gx, gy, gz;
    // kin and pos written with non-temporal stores: for bodies beyond the
    // caches (friction_far_bodies), whose records would be evicted before
    // the forces read them, so that reading the lines first is only traffic
    bool stream;
    // p* and pw* written to their arrays too (else only into kin, which is
    // all the pair and wall loops read of them)
    bool keep_p;
};

/// The frictional kick_drift of bodies [b0, b0 + 4 groups) on vector lanes,
/// each body's results the scalar pass's bits; returns their largest
/// squared displacement from (x0, y0, z0) (NaN ones ignored, as the scalar
/// pass's std::max ignores them).
double friction_kick_avx2(const FrictionKick& a, std::size_t b0, std::size_t groups);

} // namespace demlab::dem
