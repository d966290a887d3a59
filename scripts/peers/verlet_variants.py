"""Two velocity Verlet variants in 1-D, to explain the damped-case difference.

Both kick-drift-kick; they differ only in the velocity the closing kick's
dashpot sees:
- "half": v_{n+1/2}, the velocity after the first kick. This is what
  LIGGGHTS does: fix nve/sphere's initial_integrate kicks and drifts, then
  the wall/pair force is computed with the atoms' current v (normal_model_hertz.h:
  Fn = k_n delta - gamma_n v_n), then final_integrate kicks.
- "predicted": v_{n+1/2} + dt/2 a_n = v_n + dt a_n, demlab's `verlet`
  (docs/schemes.md).
Without damping the two are the same scheme. The force is written as
LIGGGHTS writes it (k_n = 4/3 Y* sqrt(R delta), F = k_n delta + dashpot).
"""

import math


def run(sc, dt, nsteps, a, variant):
    """(z, vz) per step of a sphere above the wall z = 0: tsuji law, k and a."""
    m = sc["density"] * 4.0 / 3.0 * math.pi * sc["R"] ** 3
    k, R, g = sc["k"], sc["R"], sc["g"]
    c = a * math.sqrt(m * k)  # dashpot: c delta^0.25 (approach speed)

    def acc(z, v):
        d = R - z
        f = -m * g
        if d > 0:
            f += k * d * math.sqrt(d) + c * math.sqrt(math.sqrt(d)) * (-v)
        return f / m

    z, v = sc["z0"], sc["vz0"]
    out = [(z, v)]
    an = acc(z, v)
    for _ in range(nsteps):
        vh = v + 0.5 * dt * an
        z = z + dt * vh
        vf = vh if variant == "half" else vh + 0.5 * dt * an
        an = acc(z, vf)
        v = vh + 0.5 * dt * an
        out.append((z, v))
    return out


def max_diff(p, q):
    return max(abs(x[0] - y[0]) for x, y in zip(p, q))
