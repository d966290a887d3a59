// The frictional kick and drift (ManySystem::kick_drift) four bodies a
// vector: the same operations on the same operands as the scalar pass, lane
// by lane (AVX2 without FMA, -ffp-contract=off: nothing is contracted), with
// the records (acc, kin, pos) read and written whole through 4x4 transposes
// instead of one double at a time. The scalar pass is about 120 scalar
// instructions a body over 25 streams, too many pointers for the compiler to
// vectorise it; here a body costs about a quarter of that.
#include "dem/granular_friction_simd.hpp"

#include <cstdint>
#include <cstdlib>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DEMLAB_KICK_SIMD 1
#endif

namespace demlab::dem {

#ifdef DEMLAB_KICK_SIMD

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

inline V ldu(const double* p) {
    return {_mm256_loadu_pd(p)};
}
inline void stu(double* p, V a) {
    _mm256_storeu_pd(p, a.v);
}
// Columns c0..c3 (one body a lane) into the four bodies' rows at p, p +
// stride, ... (each 32-byte aligned).
// With Stream, as non-temporal stores (no read of the lines first).
template <bool Stream>
inline void store_rows(double* p, std::size_t stride, V c0, V c1, V c2, V c3) {
    V r[4];
    transpose(c0.v, c1.v, c2.v, c3.v, r[0], r[1], r[2], r[3]);
    for (std::size_t u = 0; u < 4; ++u)
        if constexpr (Stream)
            _mm256_stream_pd(p + u * stride, r[u].v);
        else
            st(p + u * stride, r[u]);
}

template <bool H0, bool H2, bool Reset, bool Stream>
double kick(const FrictionKick& a, std::size_t b0, std::size_t groups) {
    constexpr std::size_t ks = 16, ps = 4, as = 8; // Bodies::kin_stride, pos_stride, acc_stride
    const V h0 = set(a.h0), h1 = set(a.h1), dt = set(a.dt), h2 = set(a.h2), zero = set(0.0);
    const __m256d g0 = _mm256_set_pd(0.0, a.gz, a.gy, a.gx); // a reset record's first half
    __m256d m = _mm256_setzero_pd();
    for (std::size_t k = b0; k < b0 + 4 * groups; k += 4) {
        double* acc = a.acc + as * k;
        __m256d lo[4], hi[4]; // each body's a, alpha and two unused doubles
        for (std::size_t u = 0; u < 4; ++u)
            lo[u] = _mm256_load_pd(acc + as * u), hi[u] = _mm256_load_pd(acc + as * u + 4);
        V a0, a1, a2, a3, a4, a5, a6, a7;
        transpose(lo[0], lo[1], lo[2], lo[3], a0, a1, a2, a3);
        transpose(hi[0], hi[1], hi[2], hi[3], a4, a5, a6, a7);
        V vx = ldu(a.vx + k), vy = ldu(a.vy + k), vz = ldu(a.vz + k);
        V wx = ldu(a.wx + k), wy = ldu(a.wy + k), wz = ldu(a.wz + k);
        if constexpr (H0) {
            vx = vx + h0 * a0, vy = vy + h0 * a1, vz = vz + h0 * a2;
            wx = wx + h0 * a3, wy = wy + h0 * a4, wz = wz + h0 * a5;
        }
        vx = vx + h1 * a0, vy = vy + h1 * a1, vz = vz + h1 * a2;
        const V x = ldu(a.x + k) + dt * vx, y = ldu(a.y + k) + dt * vy, z = ldu(a.z + k) + dt * vz;
        wx = wx + h1 * a3, wy = wy + h1 * a4, wz = wz + h1 * a5;
        stu(a.vx + k, vx), stu(a.vy + k, vy), stu(a.vz + k, vz);
        stu(a.wx + k, wx), stu(a.wy + k, wy), stu(a.wz + k, wz);
        stu(a.x + k, x), stu(a.y + k, y), stu(a.z + k, z);
        const V r = ldu(a.r + k);
        const V q3 = r * wx, q4 = r * wy, q5 = r * wz;
        V q6 = q3, q7 = q4, q8 = q5, q10 = vx, q11 = vy, q12 = vz;
        if constexpr (H2) {
            q10 = vx + h2 * a0, q11 = vy + h2 * a1, q12 = vz + h2 * a2;
            const V px = wx + h2 * a3, py = wy + h2 * a4, pz = wz + h2 * a5;
            if (a.keep_p) {
                stu(a.px + k, q10), stu(a.py + k, q11), stu(a.pz + k, q12);
                stu(a.qx + k, px), stu(a.qy + k, py), stu(a.qz + k, pz);
            }
            q6 = r * px, q7 = r * py, q8 = r * pz;
        }
        const V q9 = r * ldu(a.inv_I + k), q13 = ldu(a.inv_m + k);
        double* kin = a.kin + ks * k;
        store_rows<Stream>(kin, ks, vx, vy, vz, q3);
        store_rows<Stream>(kin + 4, ks, q4, q5, q6, q7);
        store_rows<Stream>(kin + 8, ks, q8, q9, q10, q11);
        store_rows<Stream>(kin + 12, ks, q12, q13, zero, zero); // the two unused doubles stay 0
        store_rows<Stream>(a.pos + ps * k, ps, x, y, z, r);
        if constexpr (Reset)
            for (std::size_t u = 0; u < 4; ++u) { // the unused a[6], a[7] kept
                _mm256_store_pd(acc + as * u, g0);
                _mm256_store_pd(acc + as * u + 4, _mm256_blend_pd(_mm256_setzero_pd(), hi[u], 0xC));
            }
        const V dx = x - ldu(a.x0 + k), dy = y - ldu(a.y0 + k), dz = z - ldu(a.z0 + k);
        const V d = dx * dx + dy * dy + dz * dz;
        m = _mm256_max_pd(d.v, m); // std::max(m, d): m where d is NaN, as the scalar pass
    }
    if constexpr (Stream) _mm_sfence(); // the streamed records seen before the forces read them
    alignas(32) double lanes[4];
    _mm256_store_pd(lanes, m);
    double best = 0;
    for (const double l : lanes)
        best = best < l ? l : best;
    return best;
}

} // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace {
// f(std::true_type) or f(std::false_type): a run-time flag as a template's
// compile-time one
template <class F>
decltype(auto) with_flag(bool on, F&& f) {
    return on ? f(std::true_type{}) : f(std::false_type{});
}
} // namespace

double friction_kick_avx2(const FrictionKick& a, std::size_t b0, std::size_t groups) {
    return with_flag(a.h0 != 0, [&](auto h0) {
        return with_flag(a.h2 != 0, [&](auto h2) {
            return with_flag(a.reset, [&](auto reset) {
                return with_flag(a.stream, [&](auto stream) {
                    return kick<decltype(h0)::value, decltype(h2)::value, decltype(reset)::value,
                                decltype(stream)::value>(a, b0, groups);
                });
            });
        });
    });
}

#else // no vector kernel on this platform: pick_friction_kernel never picks one

double friction_kick_avx2(const FrictionKick&, std::size_t, std::size_t) {
    std::abort();
}

#endif

} // namespace demlab::dem
