// The AVX2 kernel of the frictional Tsuji loop (granular_friction_simd.hpp)
// and the choice of kernel. The kernel is compiled inside a `#pragma GCC
// target("avx2")` region (clang: `#pragma clang attribute`), so that only it
// carries AVX2 code and the rest of the binary stays plain x86-64; AVX2 does not include FMA and
// this file is compiled with -ffp-contract=off (dem/CMakeLists.txt), so no multiply-add is fused:
// the lanes round as the scalar loop does.
#include "dem/granular_friction_simd.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DEMLAB_FRICTION_SIMD 1
#endif

namespace demlab::dem {

#ifdef DEMLAB_FRICTION_SIMD

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
} // namespace demlab::dem (the vector type's header opens its own)
#define DEMLAB_AVX2_REGION
#include "dem/simd_avx2.hpp"
namespace demlab::dem {
namespace {
using namespace avx2;

// Four bodies' Bodies::kin records (sixteen doubles each, two cache lines,
// aligned), by component: c[0..13] (the last two doubles are unused).
inline void kin_of(const double* kin, const std::int64_t (&idx)[4], V (&c)[14]) {
    const double* r[4];
    for (int u = 0; u < 4; ++u)
        r[u] = kin + 16 * idx[u]; // Bodies::kin_stride
    V c14, c15;
    transpose(_mm256_load_pd(r[0]), _mm256_load_pd(r[1]), _mm256_load_pd(r[2]),
              _mm256_load_pd(r[3]), c[0], c[1], c[2], c[3]);
    transpose(_mm256_load_pd(r[0] + 4), _mm256_load_pd(r[1] + 4), _mm256_load_pd(r[2] + 4),
              _mm256_load_pd(r[3] + 4), c[4], c[5], c[6], c[7]);
    transpose(_mm256_load_pd(r[0] + 8), _mm256_load_pd(r[1] + 8), _mm256_load_pd(r[2] + 8),
              _mm256_load_pd(r[3] + 8), c[8], c[9], c[10], c[11]);
    transpose(_mm256_load_pd(r[0] + 12), _mm256_load_pd(r[1] + 12), _mm256_load_pd(r[2] + 12),
              _mm256_load_pd(r[3] + 12), c[12], c[13], c14, c15);
}

constexpr int W = 4; // lanes a vector
inline bool any(M m) {
    return _mm256_movemask_pd(m) != 0;
}
inline M andnot(M a, M b) {
    return _mm256_andnot_pd(a, b);
} // ~a & b
// The springs at slots[0..3] (PairSet::spring, three doubles a slot) by
// component (masked loads: the fourth double is not read).
inline void springs_of(const double* spring, const std::int32_t* slots, V& sx, V& sy, V& sz) {
    const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1);
    V unused;
    transpose(_mm256_maskload_pd(spring + 3 * std::int64_t{slots[0]}, xyz),
              _mm256_maskload_pd(spring + 3 * std::int64_t{slots[1]}, xyz),
              _mm256_maskload_pd(spring + 3 * std::int64_t{slots[2]}, xyz),
              _mm256_maskload_pd(spring + 3 * std::int64_t{slots[3]}, xyz), sx, sy, sz, unused);
}

#include "dem/granular_friction_lanes.inc"

// For each 4-bit mask of lanes: the int32 elements (two a double) that
// move the masked lanes of a vector of four doubles to its front, in order.
struct Compaction {
    alignas(32) std::int32_t d[16][8];
    alignas(16) std::int32_t w[16][4]; // the same for four int32
    std::int32_t count[16];
    constexpr Compaction() : d{}, w{}, count{} {
        for (int m = 0; m < 16; ++m) {
            int c = 0;
            for (int u = 0; u < 4; ++u)
                if (m >> u & 1) {
                    d[m][2 * c] = 2 * u, d[m][2 * c + 1] = 2 * u + 1, w[m][c] = u;
                    ++c;
                }
            count[m] = c;
        }
    }
};
constexpr Compaction compaction;

inline void store_front(double* p, __m256d v, __m256i idx) {
    _mm256_storeu_pd(p, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), idx)));
}
inline void store_front(std::int32_t* p, __m128i v, __m128i idx) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p),
                     _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(v), idx)));
}

// groups of four pairs between a pos prefetch and its use (FrictionScan::far):
// 64 pairs, about a line's latency from memory at the scan's pace
// (docs/friction.md)
constexpr std::size_t scan_ahead = 16;

template <bool Periodic>
std::size_t scan(const FrictionScan& a, std::size_t k, std::size_t k1, FrictionBatch& b,
                 std::int32_t* items, int& ni_out, int items_cap) {
    // (locals: the batch's stores could otherwise alias every pointer of a)
    const auto* keys = static_cast<const std::int32_t*>(a.keys); // 3 words a pair
    const std::int32_t* episode = a.episode;
    double* last = a.last;
    const double* pos = a.pos;
    const V lx = set(a.lx), ly = set(a.ly), lz = set(a.lz);
    const __m128i jlast = _mm_set1_epi32(a.jend - 1), none = _mm_set1_epi32(-1);
    const __m128i zero = _mm_setzero_si128(), up = _mm_set_epi32(3, 2, 1, 0);
    const auto* pool = static_cast<const char*>(a.pool);
    const auto* spring = static_cast<const char*>(a.spring);
    int n = b.n, ni = ni_out;
    while (k + 4 <= k1 && n <= friction_batch - 4 && ni <= items_cap - 4) {
        const std::int32_t* w = keys + 3 * k;
        if (a.far && k + 4 * scan_ahead + 4 <= k1) {     // the second bodies' pos, groups ahead,
            const std::int32_t* q = w + 12 * scan_ahead; // and their kin for phase B
            for (const int u : {1, 4, 7, 10}) {
                __builtin_prefetch(pos + 4 * std::int64_t{q[u]});
                const double* r = a.kin + 16 * std::int64_t{q[u]};
                __builtin_prefetch(r), __builtin_prefetch(r + 8);
            }
        }
        const __m128i w0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w));
        const __m128i w1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 4));
        const __m128i w2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 8));
        // (i0 j0 m0 i1) (j1 m1 i2 j2) (m2 i3 j3 m3) -> i, j, images
        const __m128i iv = _mm_shuffle_epi32(_mm_blend_epi32(_mm_blend_epi32(w0, w1, 0x4), w2, 0x2),
                                             _MM_SHUFFLE(1, 2, 3, 0));
        const __m128i jv = _mm_shuffle_epi32(_mm_blend_epi32(_mm_blend_epi32(w0, w1, 0x9), w2, 0x4),
                                             _MM_SHUFFLE(2, 3, 0, 1));
        const __m128i slots = _mm_loadu_si128(reinterpret_cast<const __m128i*>(episode + k));
        const std::int64_t i0 = w[0], i1 = w[3], i2 = w[6], i3 = w[9];
        const std::int64_t j0 = w[1], j1 = w[4], j2 = w[7], j3 = w[10];
        V xi, yi, zi, ri, xj, yj, zj, rj; // the bodies' pos records by component
        transpose(_mm256_load_pd(pos + 4 * i0), _mm256_load_pd(pos + 4 * i1),
                  _mm256_load_pd(pos + 4 * i2), _mm256_load_pd(pos + 4 * i3), xi, yi, zi, ri);
        transpose(_mm256_load_pd(pos + 4 * j0), _mm256_load_pd(pos + 4 * j1),
                  _mm256_load_pd(pos + 4 * j2), _mm256_load_pd(pos + 4 * j3), xj, yj, zj, rj);
        V dx = xi - xj, dy = yi - yj, dz = zi - zj;
        if constexpr (Periodic) { // the image bytes, sign-extended: image[u] * l
            const __m128i m = _mm_shuffle_epi32(
                _mm_blend_epi32(_mm_blend_epi32(w0, w1, 0x2), w2, 0x9), _MM_SHUFFLE(3, 0, 1, 2));
            const V mx = {_mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(m, 24), 24))};
            const V my = {_mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(m, 16), 24))};
            const V mz = {_mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(m, 8), 24))};
            dx = dx - mx * lx, dy = dy - my * ly, dz = dz - mz * lz;
        }
        const V d2 = dx * dx + dy * dy + dz * dz;
        const V R = ri + rj;
        const int touching = _mm256_movemask_pd(lt(d2, R * R));
        const int open = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(slots, none)));
        const int cross = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(jv, jlast)));
        if ((touching ^ open) | cross) break; // an opening or ending pair, or a cross pair
        _mm256_storeu_pd(last + k, d2.v);
        const __m256i di =
            _mm256_load_si256(reinterpret_cast<const __m256i*>(compaction.d[touching]));
        const __m128i wi = _mm_load_si128(reinterpret_cast<const __m128i*>(compaction.w[touching]));
        store_front(b.i + n, iv, wi), store_front(b.j + n, jv, wi);
        store_front(b.slot + n, slots, wi);
        store_front(b.dx + n, dx.v, di), store_front(b.dy + n, dy.v, di);
        store_front(b.dz + n, dz.v, di), store_front(b.d2 + n, d2.v, di);
        store_front(b.R + n, R.v, di);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(items + ni),
                         _mm_add_epi32(_mm_set1_epi32(n), up));
        const int c = compaction.count[touching];
        n += c, ni += c;
        // phases B and C read the contact set at these slots: started now
        // (no episode: the pool's first record instead)
        const __m128i ps = _mm_max_epi32(slots, zero);
        const auto p0 = static_cast<std::size_t>(_mm_extract_epi32(ps, 0));
        const auto p1 = static_cast<std::size_t>(_mm_extract_epi32(ps, 1));
        const auto p2 = static_cast<std::size_t>(_mm_extract_epi32(ps, 2));
        const auto p3 = static_cast<std::size_t>(_mm_extract_epi32(ps, 3));
        for (const std::size_t u : {p0, p1, p2, p3}) {
            __builtin_prefetch(pool + u * friction_episode_bytes);
            __builtin_prefetch(spring + u * friction_spring_bytes);
        }
        k += 4;
    }
    b.n = n, ni_out = ni;
    return k;
}

} // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

void friction_batch_avx2(FrictionBatch& b, const FrictionBatchParams& p) {
    lanes(b, p);
}

std::size_t friction_scan_avx2(const FrictionScan& a, std::size_t k, std::size_t k1,
                               FrictionBatch& b, std::int32_t* items, int& ni, int items_cap) {
    return a.periodic ? scan<true>(a, k, k1, b, items, ni, items_cap)
                      : scan<false>(a, k, k1, b, items, ni, items_cap);
}

#else // no vector kernel on this platform: pick_friction_kernel never picks one

void friction_batch_avx2(FrictionBatch&, const FrictionBatchParams&) {
    std::abort();
}
std::size_t friction_scan_avx2(const FrictionScan&, std::size_t, std::size_t, FrictionBatch&,
                               std::int32_t*, int&, int) {
    std::abort();
}

#endif

const char* friction_kernel_name(FrictionKernel k) {
    switch (k) {
    case FrictionKernel::avx2:
        return "avx2";
    case FrictionKernel::avx512:
        return "avx512";
    default:
        return "scalar";
    }
}

int pick_friction_far_bodies() {
    const char* env = std::getenv("DEMLAB_FRICTION_FAR_BODIES");
    if (!env || !*env) return friction_far_bodies;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0' || errno != 0 || v < 0 || v > std::numeric_limits<int>::max())
        throw InputError("DEMLAB_FRICTION_FAR_BODIES=" + std::string(env) +
                         ": expected a count of bodies (an integer >= 0)");
    return static_cast<int>(v);
}

FrictionKernel pick_friction_kernel() {
    bool avx2 = false, avx512 = false;
#ifdef DEMLAB_FRICTION_SIMD
    __builtin_cpu_init();
    avx2 = __builtin_cpu_supports("avx2");
    avx512 = avx2 && __builtin_cpu_supports("avx512f");
#endif
    const char* env = std::getenv("DEMLAB_FRICTION_KERNEL");
    const std::string_view want = env ? env : "";
    if (want.empty() || want == "auto")
        return avx512 ? FrictionKernel::avx512
               : avx2 ? FrictionKernel::avx2
                      : FrictionKernel::scalar;
    if (want == "scalar") return FrictionKernel::scalar;
    if (want == "avx2" || want == "avx512") {
        const bool has = want == "avx2" ? avx2 : avx512;
        if (has) return want == "avx2" ? FrictionKernel::avx2 : FrictionKernel::avx512;
        throw InputError("DEMLAB_FRICTION_KERNEL=" + std::string(want) + ": this CPU lacks " +
                         (want == "avx2" ? "AVX2" : "AVX-512 F") +
                         " (auto picks what it has; scalar runs the scalar loop)");
    }
    throw InputError("DEMLAB_FRICTION_KERNEL=" + std::string(want) +
                     ": expected scalar, avx2, avx512 or auto");
}

} // namespace demlab::dem
