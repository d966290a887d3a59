// The AVX2 kernel of the frictional Tsuji loop (granular_friction_simd.hpp)
// and the choice of kernel. The kernel is compiled inside a `#pragma GCC
// target("avx2")` region (clang: `#pragma clang attribute`), so that only it
// carries AVX2 code and the rest of the binary stays plain x86-64; AVX2 does not include FMA and
// this file is compiled with -ffp-contract=off (dem/CMakeLists.txt), so no multiply-add is fused:
// the lanes round as the scalar loop does.
#include "dem/granular_friction_simd.hpp"

#include "common/errors.hpp"

#include <cstdlib>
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
namespace {

// Four doubles, one pair a lane; every operation below is one IEEE
// operation per lane, as the scalar loop's.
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

// a[idx[0..3]] (four scalar loads: cheaper here than a gather)
inline V pick(const double* a, const std::int64_t (&idx)[4]) {
    return {_mm256_set_pd(a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]])};
}
// Rows r0..r3 of four doubles into columns c0..c3.
inline void transpose(__m256d r0, __m256d r1, __m256d r2, __m256d r3, V& c0, V& c1, V& c2, V& c3) {
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    c0.v = _mm256_permute2f128_pd(t0, t2, 0x20), c1.v = _mm256_permute2f128_pd(t1, t3, 0x20);
    c2.v = _mm256_permute2f128_pd(t0, t2, 0x31), c3.v = _mm256_permute2f128_pd(t1, t3, 0x31);
}
// The first nine doubles of four bodies' Bodies::kin records, by component.
inline void kin_of(const double* kin, const std::int64_t (&idx)[4], V (&c)[9]) {
    const double* r[4];
    for (int u = 0; u < 4; ++u)
        r[u] = kin + 10 * idx[u]; // Bodies::kin_stride
    transpose(_mm256_loadu_pd(r[0]), _mm256_loadu_pd(r[1]), _mm256_loadu_pd(r[2]),
              _mm256_loadu_pd(r[3]), c[0], c[1], c[2], c[3]);
    transpose(_mm256_loadu_pd(r[0] + 4), _mm256_loadu_pd(r[1] + 4), _mm256_loadu_pd(r[2] + 4),
              _mm256_loadu_pd(r[3] + 4), c[4], c[5], c[6], c[7]);
    c[8].v = _mm256_set_pd(r[3][8], r[2][8], r[1][8], r[0][8]);
}

// u = (relative velocity) - a x n with its normal part removed (slip_velocity)
inline void slip(V vx, V vy, V vz, V ax, V ay, V az, V nx, V ny, V nz, V& u0, V& u1, V& u2) {
    const V ux = vx - (ay * nz - az * ny);
    const V uy = vy - (az * nx - ax * nz);
    const V uz = vz - (ax * ny - ay * nx);
    const V un = ux * nx + uy * ny + uz * nz;
    u0 = ux - un * nx, u1 = uy - un * ny, u2 = uz - un * nz;
}

// spow15 and spow025 of laws.hpp: copysign(|x| sqrt|x|, x), copysign(sqrt sqrt|x|, x)
inline V spow15(V x) {
    const V a = vabs(x);
    return copysign(a * vsqrt(a), x);
}
inline V spow025(V x) {
    return copysign(vsqrt(vsqrt(vabs(x))), x);
}

// Every line mirrors the scalar loop (granular_forces.hpp pair_contact,
// laws.hpp Tsuji::force, granular_friction.hpp slip_velocity and
// tangential) operation for operation; its branches are selects, the
// untaken side's lanes discarded, so each lane is the scalar loop's bits.
void lanes(FrictionBatch& b, const FrictionBatchParams& p) {
    const int n = b.n, nw = (n + 3) / 4 * 4;
    for (int l = n; l < nw; ++l) { // padding lanes: copies of lane 0, results unused
        b.i[l] = b.i[0], b.j[l] = b.j[0], b.slot[l] = b.slot[0];
        b.dx[l] = b.dx[0], b.dy[l] = b.dy[0], b.dz[l] = b.dz[0];
        b.d2[l] = b.d2[0], b.R[l] = b.R[0];
    }
    const V zero = set(0.0), one = set(1.0), half = set(0.5), eighth = set(0.125), tiny = set(1e-5);
    const V k = set(p.k), a = set(p.a), fl = set(p.floor), mu = set(p.mu), kt0 = set(p.kt),
            damping = set(p.damping), dt = set(p.dt);
    const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1);
    for (int l = 0; l < nw; l += 4) {
        std::int64_t ii[4], jj[4];
        for (int u = 0; u < 4; ++u)
            ii[u] = b.i[l + u], jj[u] = b.j[l + u];
        // the normal contact (pair_contact)
        const V dist = vsqrt(ld(b.d2 + l)), inv = one / dist;
        const V nx = ld(b.dx + l) * inv, ny = ld(b.dy + l) * inv, nz = ld(b.dz + l) * inv;
        const V ov = ld(b.R + l) - dist;
        const V dvx = pick(p.vx, ii) - pick(p.vx, jj), dvy = pick(p.vy, ii) - pick(p.vy, jj),
                dvz = pick(p.vz, ii) - pick(p.vz, jj);
        const V rate = neg(dvx * nx + dvy * ny + dvz * nz);
        const V m = one / (pick(p.inv_m, ii) + pick(p.inv_m, jj));
        V F = k * spow15(ov) + a * vsqrt(m * k) * spow025(ov) * rate; // Tsuji::force
        if (p.force_end) F = sel(lt(F, fl), fl, F);                   // std::max(F, floor)
        V fx = F * nx, fy = F * ny, fz = F * nz;
        // the slip velocities (pair_force_friction)
        V ki[9], kj[9];
        kin_of(p.kin, ii, ki);
        kin_of(p.kin, jj, kj);
        V d0, d1, d2, p0, p1, p2;
        slip(ki[0] - kj[0], ki[1] - kj[1], ki[2] - kj[2], ki[3] + kj[3], ki[4] + kj[4],
             ki[5] + kj[5], nx, ny, nz, d0, d1, d2);
        slip(dvx, dvy, dvz, ki[6] + kj[6], ki[7] + kj[7], ki[8] + kj[8], nx, ny, nz, p0, p1, p2);
        // the spring carried into the tangent plane and grown (tangential)
        V sx, sy, sz, unused;
        transpose(_mm256_maskload_pd(p.spring + 3 * std::int64_t{b.slot[l]}, xyz),
                  _mm256_maskload_pd(p.spring + 3 * std::int64_t{b.slot[l + 1]}, xyz),
                  _mm256_maskload_pd(p.spring + 3 * std::int64_t{b.slot[l + 2]}, xyz),
                  _mm256_maskload_pd(p.spring + 3 * std::int64_t{b.slot[l + 3]}, xyz), sx, sy, sz,
                  unused);
        const V sn = sx * nx + sy * ny + sz * nz;
        const M turned = ne(sn, zero);
        const V px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
        const V after = px * px + py * py + pz * pz;
        const M rescale = mand(turned, gt(after, zero));
        const V e2 = sn * sn / after;
        const V qs = sel(lt(e2, tiny), one + e2 * (half - eighth * e2), vsqrt(one + e2));
        sx = sel(turned, px, sx), sy = sel(turned, py, sy), sz = sel(turned, pz, sz);
        sx = sel(rescale, sx * qs, sx), sy = sel(rescale, sy * qs, sy),
        sz = sel(rescale, sz * qs, sz);
        sx = sx + dt * d0, sy = sy + dt * d1, sz = sz + dt * d2;
        // the trial force, the Coulomb test and the slip branch
        const V kt = p.mindlin ? kt0 * vsqrt(sel(lt(ov, zero), zero, ov)) : kt0;
        const V g = p.damping != 0 ? damping * vsqrt(m * kt) : zero;
        const V nkt = neg(kt);
        V tx = nkt * sx - g * p0, ty = nkt * sy - g * p1, tz = nkt * sz - g * p2;
        const V limit = mu * sel(lt(F, zero), zero, F);
        const V t2 = tx * tx + ty * ty + tz * tz;
        const M slips = gt(t2, limit * limit);
        const V qc = limit / vsqrt(t2);
        tx = sel(slips, tx * qc, tx), ty = sel(slips, ty * qc, ty), tz = sel(slips, tz * qc, tz);
        const M share = mand(slips, gt(kt, zero));
        const V ik = one / kt;
        sx = sel(share, neg(tx) * ik, sx), sy = sel(share, neg(ty) * ik, sy),
        sz = sel(share, neg(tz) * ik, sz);
        fx = fx + tx, fy = fy + ty, fz = fz + tz;
        st(b.fx + l, fx), st(b.fy + l, fy), st(b.fz + l, fz);
        st(b.cx + l, ny * tz - nz * ty), st(b.cy + l, nz * tx - nx * tz);
        st(b.cz + l, nx * ty - ny * tx);
        st(b.sx + l, sx), st(b.sy + l, sy), st(b.sz + l, sz);
        st(b.ov + l, ov);
    }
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

#else // no vector kernel on this platform: pick_friction_kernel never picks one

void friction_batch_avx2(FrictionBatch&, const FrictionBatchParams&) {
    std::abort();
}

#endif

const char* friction_kernel_name(FrictionKernel k) {
    return k == FrictionKernel::avx2 ? "avx2" : "scalar";
}

FrictionKernel pick_friction_kernel() {
    bool avx2 = false;
#ifdef DEMLAB_FRICTION_SIMD
    __builtin_cpu_init();
    avx2 = __builtin_cpu_supports("avx2");
#endif
    const char* env = std::getenv("DEMLAB_FRICTION_KERNEL");
    const std::string_view want = env ? env : "";
    if (want.empty() || want == "auto") return avx2 ? FrictionKernel::avx2 : FrictionKernel::scalar;
    if (want == "scalar") return FrictionKernel::scalar;
    if (want == "avx2" && avx2) return FrictionKernel::avx2;
    if (want == "avx2")
        throw InputError("DEMLAB_FRICTION_KERNEL=avx2: this CPU lacks AVX2 (auto or scalar run "
                         "the scalar loop)");
    throw InputError("DEMLAB_FRICTION_KERNEL=" + std::string(want) +
                     ": expected scalar, avx2 or auto");
}

} // namespace demlab::dem
