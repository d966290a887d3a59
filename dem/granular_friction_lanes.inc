// Phase B of the frictional Tsuji loop (granular_friction_simd.hpp), written
// once for every vector width: included inside a target region, in an
// anonymous namespace that provides W (lanes a vector), the vector type V
// and mask type M with their IEEE operations (simd_avx2.hpp,
// simd_avx512.hpp), and kin_of, springs_of, any and andnot for that width.
// Not a header: each inclusion compiles the kernel for its region's target.

// u = (relative velocity) - a x n with its normal part removed (slip_velocity)
inline void slip(V vx, V vy, V vz, V ax, V ay, V az, V nx, V ny, V nz, V& u0, V& u1, V& u2) {
    const V ux = vx - (ay * nz - az * ny);
    const V uy = vy - (az * nx - ax * nz);
    const V uz = vz - (ax * ny - ay * nx);
    const V un = ux * nx + uy * ny + uz * nz;
    u0 = ux - un * nx, u1 = uy - un * ny, u2 = uz - un * nz;
}

// spow15 and spow025 of laws.hpp, copysign(|x| sqrt|x|, x) and
// copysign(sqrt sqrt|x|, x), from sq = sqrt|x| (computed once a pair)
inline V spow15(V x, V sq) {
    return copysign(vabs(x) * sq, x);
}
inline V spow025(V x, V sq) {
    return copysign(vsqrt(sq), x);
}

// Every line mirrors the scalar loop (granular_forces.hpp pair_contact,
// laws.hpp Tsuji::force, granular_friction.hpp slip_velocity and
// tangential) operation for operation; its branches are selects, the
// untaken side's lanes discarded, so each lane is the scalar loop's bits.
void lanes(FrictionBatch& b, const FrictionBatchParams& p) {
    const int n = b.n, nw = (n + W - 1) / W * W;
    for (int l = n; l < nw; ++l) { // padding lanes: copies of lane 0, results unused
        b.i[l] = b.i[0], b.j[l] = b.j[0], b.slot[l] = b.slot[0];
        b.dx[l] = b.dx[0], b.dy[l] = b.dy[0], b.dz[l] = b.dz[0];
        b.d2[l] = b.d2[0], b.R[l] = b.R[0];
    }
    const V zero = set(0.0), one = set(1.0), half = set(0.5), eighth = set(0.125), tiny = set(1e-5);
    const V k = set(p.k), a = set(p.a), fl = set(p.floor), mu = set(p.mu), kt0 = set(p.kt),
            damping = set(p.damping), dt = set(p.dt);
    // the second bodies' kin records, lanes ahead (the first bodies' come
    // in list order)
    constexpr int ahead = 16;
    const auto fetch = [&](int l) {
        const double* q = p.kin + 16 * std::int64_t{b.j[l]};
        __builtin_prefetch(q), __builtin_prefetch(q + 8);
    };
    for (int l = 0; l < std::min(n, ahead); ++l)
        fetch(l);
    for (int l = 0; l < nw; l += W) {
        for (int u = l + ahead; u < std::min(n, l + ahead + W); ++u)
            fetch(u);
        std::int64_t ii[W], jj[W];
        for (int u = 0; u < W; ++u)
            ii[u] = b.i[l + u], jj[u] = b.j[l + u];
        // the normal contact (pair_contact)
        const V dist = vsqrt(ld(b.d2 + l)), inv = one / dist;
        const V nx = ld(b.dx + l) * inv, ny = ld(b.dy + l) * inv, nz = ld(b.dz + l) * inv;
        const V ov = ld(b.R + l) - dist;
        V ki[14], kj[14]; // kin: 0-2 v, 3-5 r w, 6-8 r pw, 9 r/I, 10-12 pv, 13 1/m
        kin_of(p.kin, ii, ki);
        kin_of(p.kin, jj, kj);
        const V dvx = ki[10] - kj[10], dvy = ki[11] - kj[11], dvz = ki[12] - kj[12];
        const V rate = neg(dvx * nx + dvy * ny + dvz * nz);
        const V mi = ki[13], mj = kj[13];
        const V m = one / (mi + mj);
        const V sq = vsqrt(vabs(ov));
        V F = k * spow15(ov, sq) + a * vsqrt(m * k) * spow025(ov, sq) * rate; // Tsuji::force
        if (p.force_end) F = sel(lt(F, fl), fl, F);                           // std::max(F, floor)
        V fx = F * nx, fy = F * ny, fz = F * nz;
        // the slip velocities (pair_force_friction)
        V d0, d1, d2, p0, p1, p2;
        slip(ki[0] - kj[0], ki[1] - kj[1], ki[2] - kj[2], ki[3] + kj[3], ki[4] + kj[4],
             ki[5] + kj[5], nx, ny, nz, d0, d1, d2);
        slip(dvx, dvy, dvz, ki[6] + kj[6], ki[7] + kj[7], ki[8] + kj[8], nx, ny, nz, p0, p1, p2);
        // the spring carried into the tangent plane and grown (tangential)
        V sx, sy, sz;
        springs_of(p.spring, b.slot + l, sx, sy, sz);
        const V sn = sx * nx + sy * ny + sz * nz;
        const M turned = ne(sn, zero);
        const V px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
        const V after = px * px + py * py + pz * pz;
        const M rescale = mand(turned, gt(after, zero));
        const V e2 = sn * sn / after;
        // the series, or the root where a rescaled lane needs it (a normal
        // turning by more than 3e-3 rad in a step: rare, so the root is
        // taken only then; the other lanes' qs is unused)
        const M series = lt(e2, tiny);
        V qs = one + e2 * (half - eighth * e2);
        if (any(andnot(series, rescale))) qs = sel(series, qs, vsqrt(one + e2));
        sx = sel(turned, px, sx), sy = sel(turned, py, sy), sz = sel(turned, pz, sz);
        sx = sel(rescale, sx * qs, sx), sy = sel(rescale, sy * qs, sy),
        sz = sel(rescale, sz * qs, sz);
        sx = sx + dt * d0, sy = sy + dt * d1, sz = sz + dt * d2;
        // the trial force, the Coulomb test and the slip branch
        // Mindlin's kt0 sqrt(max(ov, 0)): sq where ov > 0, else max(ov, 0)
        // itself (+0, -0 or NaN, each its own root)
        const V kt = p.mindlin ? kt0 * sel(gt(ov, zero), sq, sel(lt(ov, zero), zero, ov)) : kt0;
        const V g = p.damping != 0 ? damping * vsqrt(m * kt) : zero;
        const V nkt = neg(kt);
        V tx = nkt * sx - g * p0, ty = nkt * sy - g * p1, tz = nkt * sz - g * p2;
        const V limit = mu * sel(lt(F, zero), zero, F);
        const V t2 = tx * tx + ty * ty + tz * tz;
        const M slips = gt(t2, limit * limit);
        if (any(slips)) {                   // the slip branch when a lane slips (its root and
            const V qc = limit / vsqrt(t2); // divisions skipped in a group that sticks)
            tx = sel(slips, tx * qc, tx), ty = sel(slips, ty * qc, ty),
            tz = sel(slips, tz * qc, tz);
            const M share = mand(slips, gt(kt, zero));
            const V ik = one / kt;
            sx = sel(share, neg(tx) * ik, sx), sy = sel(share, neg(ty) * ik, sy),
            sz = sel(share, neg(tz) * ik, sz);
        }
        fx = fx + tx, fy = fy + ty, fz = fz + tz;
        // the scatter's products (add_friction_pair): m^-1 f, -(m^-1) f for
        // j as -(x) * y, and (r/I) (n x Ft)
        st(b.aix + l, mi * fx), st(b.aiy + l, mi * fy), st(b.aiz + l, mi * fz);
        st(b.ajx + l, mj * neg(fx)), st(b.ajy + l, mj * neg(fy)), st(b.ajz + l, mj * neg(fz));
        const V cx = ny * tz - nz * ty, cy = nz * tx - nx * tz, cz = nx * ty - ny * tx;
        st(b.wix + l, ki[9] * cx), st(b.wiy + l, ki[9] * cy), st(b.wiz + l, ki[9] * cz);
        st(b.wjx + l, kj[9] * cx), st(b.wjy + l, kj[9] * cy), st(b.wjz + l, kj[9] * cz);
        st(b.sx + l, sx), st(b.sy + l, sy), st(b.sz + l, sz);
        st(b.ov + l, ov);
    }
}
