// Four doubles as one AVX2 vector, with the IEEE operations the vector
// kernels of the frictional loop use (granular_friction_simd.cpp,
// granular_kick_simd.cpp): each is one correctly rounded operation per lane,
// as the scalar code's, so a lane's bits are the scalar code's. Included only
// inside a `#pragma GCC target("avx2")` region (clang: `#pragma clang
// attribute`) of a file compiled with -ffp-contract=off, after defining
// DEMLAB_AVX2_REGION; the rest of the binary stays plain x86-64.
#pragma once
#ifndef DEMLAB_AVX2_REGION
#error "dem/simd_avx2.hpp belongs inside an AVX2 target region"
#endif
#include <immintrin.h>

namespace demlab::dem::avx2 {

struct V {
    __m256d v;
};
using M = __m256d; // a lane mask
inline V set(double x) {
    return {_mm256_set1_pd(x)};
}
inline V ld(const double* p) {
    return {_mm256_load_pd(p)};
}
inline void st(double* p, V a) {
    _mm256_store_pd(p, a.v);
}
inline V operator+(V a, V b) {
    return {_mm256_add_pd(a.v, b.v)};
}
inline V operator-(V a, V b) {
    return {_mm256_sub_pd(a.v, b.v)};
}
inline V operator*(V a, V b) {
    return {_mm256_mul_pd(a.v, b.v)};
}
inline V operator/(V a, V b) {
    return {_mm256_div_pd(a.v, b.v)};
}
inline V neg(V a) {
    return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))};
} // exact, as unary -
inline V vabs(V a) {
    return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)};
}
inline V copysign(V mag, V sgn) {
    const __m256d s = _mm256_set1_pd(-0.0);
    return {_mm256_or_pd(_mm256_andnot_pd(s, mag.v), _mm256_and_pd(s, sgn.v))};
}
inline V vsqrt(V a) {
    return {_mm256_sqrt_pd(a.v)};
}
inline M lt(V a, V b) {
    return _mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ);
}
inline M gt(V a, V b) {
    return _mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ);
}
inline M ne(V a, V b) {
    return _mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ);
} // as the scalar !=
inline M mand(M a, M b) {
    return _mm256_and_pd(a, b);
}
inline V sel(M m, V a, V b) {
    return {_mm256_blendv_pd(b.v, a.v, m)};
} // m ? a : b

// Rows r0..r3 of four doubles into columns c0..c3.
inline void transpose(__m256d r0, __m256d r1, __m256d r2, __m256d r3, V& c0, V& c1, V& c2, V& c3) {
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    c0.v = _mm256_permute2f128_pd(t0, t2, 0x20), c1.v = _mm256_permute2f128_pd(t1, t3, 0x20);
    c2.v = _mm256_permute2f128_pd(t0, t2, 0x31), c3.v = _mm256_permute2f128_pd(t1, t3, 0x31);
}

} // namespace demlab::dem::avx2
