// ManyRun's state to and from a checkpoint (granular_run.hpp, save and
// load; the file format: common/checkpoint.hpp). Every value is written in
// full bits; load checks each size and index against the scene and the
// options, so a checkpoint of another run is refused by name.
#pragma once
#include "dem/granular_run.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic, bool Fric>
void ManyRun<W, ForceEnd, Periodic, Fric>::save(ByteWriter& w, long step) const {
    w.put(std::string("many-body run"));
    w.put(opt.method), w.put(static_cast<std::int64_t>(nsteps)), w.put(B.n);
    w.put(static_cast<std::int64_t>(step));
    // a rotating run's accelerations are interleaved (Bodies::acc): written
    // as the columns a frictionless run holds, ax, ay, az, then awx, awy, awz
    std::vector<double> a[6];
    if constexpr (Fric)
        for (std::size_t c = 0; c < 6; ++c) {
            a[c].resize(static_cast<std::size_t>(B.n));
            for (std::size_t k = 0; k < a[c].size(); ++k)
                a[c][k] = B.acc_of(k)[c];
        }
    using Column = const std::vector<double>*;
    const Column ax = Fric ? &a[0] : &B.ax, ay = Fric ? &a[1] : &B.ay, az = Fric ? &a[2] : &B.az;
    for (const Column v :
         {&B.x, &B.y, &B.z, &B.vx, &B.vy, &B.vz, ax, ay, az, &B.px, &B.py, &B.pz, &x0, &y0, &z0})
        w.put(*v);
    if constexpr (Fric)
        for (const Column v :
             {Column{&B.wx}, Column{&B.wy}, Column{&B.wz}, Column{&a[3]}, Column{&a[4]},
              Column{&a[5]}, Column{&B.pwx}, Column{&B.pwy}, Column{&B.pwz}})
            w.put(*v);
    w.put(B.id);
    w.put(static_cast<std::uint64_t>(C.pairs.size()));
    for (const Candidate& c : C.pairs.keys)
        w.put(c.i), w.put(c.j), w.put(c.image);
    const auto put_state = [&](const auto& set) {
        w.put(set.rule), w.put(set.last), w.put(set.episode), w.put(set.pool);
        w.put(set.free_slots);
        if constexpr (Fric) w.put(set.spring);
    };
    put_state(C.pairs);
    w.put(C.walls.keys);
    put_state(C.walls);
    w.put(static_cast<std::int64_t>(out.rebuilds)), w.put(sys.pair_evals), w.put(sorted_t),
        w.put(out.sorts);
    w.put(static_cast<std::int64_t>(out.statistics.episodes));
    impact.save(w), restitution.save(w), overlap.save(w);
    w.put(total0), w.put(supply), w.put(static_cast<std::uint64_t>(next));
    w.put(static_cast<std::uint64_t>(out.result.episodes.size()));
    for (const Episode& ep : out.result.episodes)
        w.put(ep.pair.a), w.put(ep.pair.b), w.put(ep.pair.wall), w.put(ep.onset),
            w.put(ep.separation), w.put(ep.max_overlap), w.put(ep.t_max_overlap),
            w.put(ep.impact_speed), w.put(ep.rebound_speed), w.put(ep.restitution);
    const Trajectory& tr = out.result.trajectory;
    w.put(tr.t), w.put(tr.x), w.put(tr.v);
    if constexpr (Fric) w.put(tr.w);
}

template <class W, bool ForceEnd, bool Periodic, bool Fric>
long ManyRun<W, ForceEnd, Periodic, Fric>::load(ByteReader& r) {
    std::string tag, method;
    r.get(tag), r.get(method);
    if (tag != "many-body run") r.mismatch("engine state");
    if (method != opt.method) r.mismatch("method");
    if (r.get<std::int64_t>() != nsteps) r.mismatch("step count");
    if (r.get<int>() != B.n) r.mismatch("number of bodies");
    const auto step = r.get<std::int64_t>();
    if (step < 0 || step > nsteps) r.mismatch("step");
    std::vector<double> a[6]; // a rotating run's accelerations, by column (as save writes them)
    if constexpr (Fric)
        for (auto& c : a)
            c.resize(static_cast<std::size_t>(B.n));
    auto* ax = Fric ? &a[0] : &B.ax;
    auto* ay = Fric ? &a[1] : &B.ay;
    auto* az = Fric ? &a[2] : &B.az;
    for (auto* v :
         {&B.x, &B.y, &B.z, &B.vx, &B.vy, &B.vz, ax, ay, az, &B.px, &B.py, &B.pz, &x0, &y0, &z0})
        r.get_sized(*v, "body state");
    if constexpr (Fric) {
        for (auto* v : {&B.wx, &B.wy, &B.wz, &a[3], &a[4], &a[5], &B.pwx, &B.pwy, &B.pwz})
            r.get_sized(*v, "body rotation");
        for (std::size_t c = 0; c < 6; ++c)
            for (std::size_t k = 0; k < a[c].size(); ++k)
                B.acc_of(k)[c] = a[c][k];
    }
    r.get_sized(B.id, "body order");
    // what follows the id (the bodies are sorted in memory from time to time)
    for (int k = 0; k < B.n; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (B.id[u] < 0 || static_cast<std::size_t>(B.id[u]) >= scene.bodies.size())
            r.mismatch("body order");
        const Body& b = scene.bodies[static_cast<std::size_t>(B.id[u])];
        if (b.fixed() != (k >= B.nfree)) r.mismatch("body order");
        B.r[u] = b.radius, B.m[u] = b.mass, B.inv_m[u] = b.fixed() ? 0.0 : 1.0 / b.mass;
        if constexpr (Fric) B.inv_I[u] = inverse_inertia(b);
        B.group[u] = rt.class_of(b);
    }
    const auto np = r.get<std::uint64_t>();
    if (np > (std::uint64_t{1} << 40)) r.mismatch("contact set");
    C.pairs.keys.resize(static_cast<std::size_t>(np));
    for (Candidate& c : C.pairs.keys) {
        r.get(c.i), r.get(c.j), r.get(c.image);
        if (c.i < 0 || c.j < 0 || c.i >= B.n || c.j >= B.n) r.mismatch("contact set");
    }
    const auto get_state = [&](auto& set) {
        r.get(set.rule), r.get(set.last), r.get(set.episode), r.get(set.pool);
        r.get(set.free_slots);
        if constexpr (Fric) r.get(set.spring);
    };
    get_state(C.pairs);
    r.get(C.walls.keys);
    get_state(C.walls);
    const std::size_t nw = sys.walls.nx.size();
    for (const WallCandidate& c : C.walls.keys)
        if (c.body < 0 || c.body >= B.n || c.wall < 0 || static_cast<std::size_t>(c.wall) >= nw)
            r.mismatch("wall contacts");
    const auto rules_ok = [&](const auto& set, std::size_t nrules) {
        if (set.last.size() != set.size() || set.episode.size() != set.size() ||
            (!set.rule.empty() && set.rule.size() != set.size()))
            return false;
        for (std::uint8_t q : set.rule)
            if (q >= nrules) return false;
        for (std::int32_t q : set.episode)
            if (q < no_episode || q >= static_cast<std::int64_t>(set.pool.size())) return false;
        for (std::int32_t q : set.free_slots)
            if (q < 0 || q >= static_cast<std::int64_t>(set.pool.size())) return false;
        if (set.springs && set.spring.size() != set.pool.size()) return false;
        return true;
    };
    if (!rules_ok(C.pairs, sys.laws.size()) || !rules_ok(C.walls, sys.wall_laws.size()))
        r.mismatch("contact set");
    pair_scales(rt, B, C); // derived from the radii, not saved
    if (opt.threads > 1) index_layer(C, B.n, opt.threads);
    out.rebuilds = static_cast<long>(r.get<std::int64_t>());
    r.get(sys.pair_evals), r.get(sorted_t), r.get(out.sorts);
    out.statistics.episodes = static_cast<long>(r.get<std::int64_t>());
    impact.load(r), restitution.load(r), overlap.load(r);
    r.get(total0), r.get(supply);
    times = sample_times(scene.end_time, opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt);
    next = static_cast<std::size_t>(r.get<std::uint64_t>());
    if (next > times.size()) r.mismatch("sample count");
    const auto ne = r.get<std::uint64_t>();
    if (ne > (std::uint64_t{1} << 40)) r.mismatch("episodes");
    out.result.episodes.resize(static_cast<std::size_t>(ne));
    for (Episode& ep : out.result.episodes)
        r.get(ep.pair.a), r.get(ep.pair.b), r.get(ep.pair.wall), r.get(ep.onset),
            r.get(ep.separation), r.get(ep.max_overlap), r.get(ep.t_max_overlap),
            r.get(ep.impact_speed), r.get(ep.rebound_speed), r.get(ep.restitution);
    Trajectory& tr = out.result.trajectory;
    r.get(tr.t), r.get(tr.x), r.get(tr.v);
    if constexpr (Fric) r.get(tr.w);
    if (tr.x.size() != tr.t.size() * static_cast<std::size_t>(opt.keep_trajectory ? B.n : 0) ||
        tr.v.size() != tr.x.size() || (Fric && tr.w.size() != tr.x.size()))
        r.mismatch("trajectory");
    e.b = &B;
    e.vx = B.vx.data(), e.vy = B.vy.data(), e.vz = B.vz.data();
    if constexpr (Fric) e.wx = B.wx.data(), e.wy = B.wy.data(), e.wz = B.wz.data();
    release_scene_bodies();
    return static_cast<long>(step);
}

} // namespace demlab::dem
