// Phase B of the frictional Tsuji loop on AVX-512 (eight pairs a vector):
// the kernel of granular_friction_lanes.inc compiled inside a `#pragma GCC
// target("avx512f")` region (clang: `#pragma clang attribute`), so that only
// it carries AVX-512 code; -ffp-contract=off (dem/CMakeLists.txt), so the
// lanes round as the scalar loop does. The bodies' records are read whole
// and transposed (two rows of four doubles a vector), as the AVX2 kernel
// reads them; phases A and C stay the AVX2 kernel's.
#include "dem/granular_friction_simd.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DEMLAB_FRICTION_AVX512 1
#endif

namespace demlab::dem {

#ifdef DEMLAB_FRICTION_AVX512

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
// AVX-512 F brings FMA, and the target pragma puts the command line's
// -ffp-contract=off aside: contraction off again, so that no multiply-add
// is fused (the AVX2 kernels' target has no FMA to fuse with)
#pragma GCC optimize("fp-contract=off")
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which its
// -Wmaybe-uninitialized reports at every inlined use (GCC bug 105593, fixed
// in GCC 13)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
} // namespace demlab::dem (the vector type's header opens its own)
#define DEMLAB_AVX512_REGION
#include "dem/simd_avx512.hpp"
namespace demlab::dem {
namespace {
using namespace avx512;

constexpr int W = 8; // lanes a vector

// Eight bodies' Bodies::kin records (sixteen doubles each, two cache lines,
// aligned), by component: c[0..13] (the last two doubles are unused).
inline void kin_of(const double* kin, const std::int64_t (&idx)[8], V (&c)[14]) {
    const double* r[8];
    for (int u = 0; u < 8; ++u)
        r[u] = kin + 16 * idx[u]; // Bodies::kin_stride
    const auto block = [&](int q, V& c0, V& c1, V& c2, V& c3) {
        transpose(rows(_mm256_load_pd(r[0] + q), _mm256_load_pd(r[4] + q)),
                  rows(_mm256_load_pd(r[1] + q), _mm256_load_pd(r[5] + q)),
                  rows(_mm256_load_pd(r[2] + q), _mm256_load_pd(r[6] + q)),
                  rows(_mm256_load_pd(r[3] + q), _mm256_load_pd(r[7] + q)), c0, c1, c2, c3);
    };
    V c14, c15;
    block(0, c[0], c[1], c[2], c[3]);
    block(4, c[4], c[5], c[6], c[7]);
    block(8, c[8], c[9], c[10], c[11]);
    block(12, c[12], c[13], c14, c15);
}

// The springs at slots[0..7] (PairSet::spring, three doubles a slot) by
// component (masked loads: the fourth double is not read).
inline void springs_of(const double* spring, const std::int32_t* slots, V& sx, V& sy, V& sz) {
    const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1);
    const auto at = [&](int u) {
        return _mm256_maskload_pd(spring + 3 * std::int64_t{slots[u]}, xyz);
    };
    V unused;
    transpose(rows(at(0), at(4)), rows(at(1), at(5)), rows(at(2), at(6)), rows(at(3), at(7)), sx,
              sy, sz, unused);
}

#include "dem/granular_friction_lanes.inc"

} // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

void friction_batch_avx512(FrictionBatch& b, const FrictionBatchParams& p) {
    lanes(b, p);
}

#else // no vector kernel on this platform: pick_friction_kernel never picks one

void friction_batch_avx512(FrictionBatch&, const FrictionBatchParams&) {
    std::abort();
}

#endif

} // namespace demlab::dem
