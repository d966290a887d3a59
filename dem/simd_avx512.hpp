// Eight doubles as one AVX-512 vector, with the operations of
// simd_avx2.hpp under the same names (masks are __mmask8), each one
// correctly rounded IEEE operation per lane as the scalar code's. Only
// AVX-512 F is used (the sign operations through integer ones). Included
// only inside a `#pragma GCC target("avx512f")` region (clang: `#pragma
// clang attribute`) of a file compiled with -ffp-contract=off, after
// defining DEMLAB_AVX512_REGION.
#pragma once
#ifndef DEMLAB_AVX512_REGION
#error "dem/simd_avx512.hpp belongs inside an AVX-512 target region"
#endif
#include <immintrin.h>

namespace demlab::dem::avx512 {

struct V {
    __m512d v;
};
using M = __mmask8; // a lane mask
inline V set(double x) {
    return {_mm512_set1_pd(x)};
}
inline V ld(const double* p) {
    return {_mm512_load_pd(p)};
}
inline void st(double* p, V a) {
    _mm512_store_pd(p, a.v);
}
inline V operator+(V a, V b) {
    return {_mm512_add_pd(a.v, b.v)};
}
inline V operator-(V a, V b) {
    return {_mm512_sub_pd(a.v, b.v)};
}
inline V operator*(V a, V b) {
    return {_mm512_mul_pd(a.v, b.v)};
}
inline V operator/(V a, V b) {
    return {_mm512_div_pd(a.v, b.v)};
}
inline __m512i bits(V a) {
    return _mm512_castpd_si512(a.v);
}
inline V from_bits(__m512i a) {
    return {_mm512_castsi512_pd(a)};
}
inline __m512i sign_bit() {
    return _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL));
}
inline V neg(V a) {
    return from_bits(_mm512_xor_si512(bits(a), sign_bit()));
} // exact, as unary -
inline V vabs(V a) {
    return from_bits(_mm512_andnot_si512(sign_bit(), bits(a)));
}
inline V copysign(V mag, V sgn) {
    return from_bits(_mm512_or_si512(_mm512_andnot_si512(sign_bit(), bits(mag)),
                                     _mm512_and_si512(sign_bit(), bits(sgn))));
}
inline V vsqrt(V a) {
    return {_mm512_sqrt_pd(a.v)};
}
inline M lt(V a, V b) {
    return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ);
}
inline M gt(V a, V b) {
    return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ);
}
inline M ne(V a, V b) {
    return _mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ);
} // as the scalar !=
inline M mand(M a, M b) {
    return static_cast<M>(a & b);
}
inline V sel(M m, V a, V b) {
    return {_mm512_mask_blend_pd(m, b.v, a.v)};
} // m ? a : b
inline bool any(M m) {
    return m != 0;
}
inline M andnot(M a, M b) {
    return static_cast<M>(~a & b);
} // ~a & b

// Rows z0..z3, each two rows of four doubles (lanes 0-3: rows of bodies
// 0-3; lanes 4-7: of bodies 4-7), into columns c0..c3 of eight lanes.
inline void transpose(__m512d z0, __m512d z1, __m512d z2, __m512d z3, V& c0, V& c1, V& c2, V& c3) {
    const __m512d t0 = _mm512_unpacklo_pd(z0, z1), t1 = _mm512_unpackhi_pd(z0, z1);
    const __m512d t2 = _mm512_unpacklo_pd(z2, z3), t3 = _mm512_unpackhi_pd(z2, z3);
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
    const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    c0.v = _mm512_permutex2var_pd(t0, lo, t2), c1.v = _mm512_permutex2var_pd(t1, lo, t3);
    c2.v = _mm512_permutex2var_pd(t0, hi, t2), c3.v = _mm512_permutex2var_pd(t1, hi, t3);
}
// Two rows of four doubles (bodies u and u + 4) as one vector.
inline __m512d rows(__m256d a, __m256d b) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(a), b, 1);
}

} // namespace demlab::dem::avx512
