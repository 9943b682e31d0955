#!/usr/bin/env python3
"""CasADi peer: its own derivation of the gyro model with SX symbols, and CVODES on the
benchmark workload.

    python peer_casadi.py [--spec PATH] [--duration 30000] [--dt-out 0.1]
                          [--check-until 200] [--stop T] [--repeats 5] [--no-integrate]
                          [--json FILE] [--samples FILE]

Derivation: the plain Lagrange equation, as a CasADi user writes it: SX scalars for ε, the
platform angles, their rates and accelerations; C = Rz(ψ) Ry(θ) Rx(δ), R(ε, a)
(Rodrigues); CoG positions C (r0 + R ρ_i) and the body rates from (C R)ᵀ d/dt(C R), time
derivatives by forward-mode `jtimes` along (q̇, q̈); L = T − U with the spec's numbers as
constants (the "specialised" model); d/dt ∂L/∂ε̇ − ∂L/∂ε = −(c_f + c_PTO) ε̇ solved for
ε̈ (`jacobian` for the coefficient of ε̈). Timed from the first symbol to the built
`casadi.Function` (median of --repeats), unsimplified; the size is `f.n_instructions()`
(which includes the input, output and constant instructions), the arithmetic part alone,
and the same after `casadi.cse`.

Integration: `casadi.integrator('F', 'cvodes', {'x', 't', 'ode'}, 0, grid, opts)` with
reltol = abstol = 1e-9 on the pitch-only up-chirp (see peer_scipy.py), the chirp written
in SX of t, the RHS the cse'd ε̈ graph, evaluated by CasADi's SX virtual machine. Only
the integrator call is timed; its construction is timed separately.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

import model_sympy as ms
from peer_scipy import C_PTO, F0, F1, PITCH_AMP, TWO_PI, write_samples


def rot_x(q):
    c, s = ca.cos(q), ca.sin(q)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def rot_y(q):
    c, s = ca.cos(q), ca.sin(q)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def rot_z(q):
    c, s = ca.cos(q), ca.sin(q)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def rodrigues(a, q):
    a = ca.DM(a)
    ax = ca.skew(a)
    return ca.cos(q) * ca.DM.eye(3) + ca.sin(q) * ax + (1 - ca.cos(q)) * ca.mtimes(a, a.T)


def derive(spec: dict) -> ca.Function:
    s = {n: ca.SX.sym(n) for n in ms.ARG_NAMES}
    eps_ddot = ca.SX.sym("eps_ddot")
    q = ca.vertcat(s["eps"], s["roll"], s["pitch"], s["yaw"])
    qd = ca.vertcat(s["eps_dot"], s["roll_dot"], s["pitch_dot"], s["yaw_dot"])
    qdd = ca.vertcat(eps_ddot, s["roll_ddot"], s["pitch_ddot"], s["yaw_ddot"])

    def ddt(e):
        return ca.jtimes(e, q, qd) + ca.jtimes(e, qd, qdd)

    g = float(spec["model"]["gravity"])
    c_f = float(spec["pto"]["friction"])
    a = [float(x) for x in spec["gimbal"]["axis"]]
    r0 = ca.DM([float(x) for x in spec["gimbal"]["r0"]])

    C = ca.mtimes([rot_z(s["yaw"]), rot_y(s["pitch"]), rot_x(s["roll"])])
    R = rodrigues(a, s["eps"])
    Ag = ca.mtimes(C, R)
    Ag_dot = ca.reshape(ca.jtimes(ca.vec(Ag), q, qd), 3, 3)
    W = ca.mtimes(Ag.T, Ag_dot)  # [Ω]× in gimbal axes
    omega = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])

    T = 0
    U = 0
    for b in spec["body"]:
        rho = ca.DM([float(x) for x in b.get("offset", [0.0, 0.0, 0.0])])
        m = float(b["mass"])
        r = ca.mtimes(C, r0 + ca.mtimes(R, rho))
        v = ca.jtimes(r, q, qd)
        w = omega
        spin = b.get("spin")
        if spin:
            w = omega + float(spin["rate"]) * ca.DM([float(x) for x in spin["axis"]])
        inertia = ca.diag(ca.DM([float(x) for x in b["inertia"]]))
        T = T + 0.5 * m * ca.dot(v, v) + 0.5 * ca.dot(w, ca.mtimes(inertia, w))
        U = U + m * g * r[2]
    L = T - U
    eq = (ddt(ca.gradient(L, s["eps_dot"])) - ca.gradient(L, s["eps"])
          + (c_f + s["c_pto"]) * s["eps_dot"])
    M = ca.jacobian(eq, eps_ddot)
    F = -ca.substitute(eq, eps_ddot, 0)
    return ca.Function("eps_ddot", [s[n] for n in ms.ARG_NAMES], [F / M], ms.ARG_NAMES,
                       ["eps_ddot"])


NON_ARITHMETIC = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}


def sizes(f: ca.Function) -> dict:
    ops = [f.instruction_id(k) for k in range(f.n_instructions())]
    return {"n_instructions": f.n_instructions(),
            "n_arithmetic": sum(1 for o in ops if o not in NON_ARITHMETIC)}


def cse_function(f: ca.Function) -> ca.Function:
    sx_in = [ca.SX.sym(n) for n in ms.ARG_NAMES]
    out = ca.cse(f(*sx_in))
    return ca.Function("eps_ddot_cse", sx_in, [out], ms.ARG_NAMES, ["eps_ddot"])


def checks(spec: dict, f: ca.Function) -> dict:
    """Against the anchor of docs/equations.md §3.3 (pitch only) and, where model_sympy.py left its cache,
    against the SymPy expression at random states with all three rotations."""
    import random
    rng = random.Random(1)
    worst = 0.0
    for _ in range(20):
        e, ed, p, pd, pdd, c = (rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-0.3, 0.3),
                                rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0, 1e4))
        got = float(f(e, ed, 0, p, 0, 0, pd, 0, 0, pdd, 0, c))
        ref = ms.anchor(spec, e, ed, p, pd, c)
        worst = max(worst, abs(got - ref) / max(1.0, abs(ref)))
    out = {"anchor_max_rel_diff": worst}
    cache = ms.BUILD / "eps_ddot.srepr"
    if cache.exists():
        import sympy as sp
        g = sp.lambdify(ms.ARGS, ms.load_expr(cache), modules="math")
        out["sympy_max_rel_diff"] = ms.max_diff(lambda *a: float(f(*a)), g, ms.random_states())
    return out


def integrate(f: ca.Function, duration: float, dt_out: float, stop=None):
    t = ca.SX.sym("t")
    x = ca.SX.sym("x", 2)
    k = (F1 - F0) / duration
    ph = TWO_PI * (F0 * t + 0.5 * k * t * t)
    ph_dot = TWO_PI * (F0 + k * t)
    ph_ddot = TWO_PI * k
    p = PITCH_AMP * ca.cos(ph)
    pd = -PITCH_AMP * ph_dot * ca.sin(ph)
    pdd = -PITCH_AMP * (ph_ddot * ca.sin(ph) + ph_dot * ph_dot * ca.cos(ph))
    acc = f(x[0], x[1], 0, p, 0, 0, pd, 0, 0, pdd, 0, C_PTO)
    dae = {"x": x, "t": t, "ode": ca.vertcat(x[1], acc)}
    t_end = duration if stop is None else stop
    n_out = int(round(t_end / dt_out))
    grid = np.linspace(0.0, t_end, n_out + 1)
    opts = {"reltol": 1e-9, "abstol": 1e-9, "max_num_steps": 100000}
    t0 = time.perf_counter()
    F = ca.integrator("F", "cvodes", dae, 0.0, grid[1:], opts)
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = F(x0=[0.0, 0.0])
    wall = time.perf_counter() - t0
    xf = np.array(res["xf"])  # 2 × n_out
    xs = np.hstack([np.zeros((2, 1)), xf])
    stats = F.stats()
    keep = {k: stats[k] for k in ("nsteps", "nfevals", "nlinsetups", "netfails", "nniters",
                                  "nncfails") if k in stats}
    return {"integrator_build_s": build, "wall_time_s": wall, "cvodes_stats": keep,
            "final": [float(xs[0, -1]), float(xs[1, -1])], "t_end_s": t_end}, grid, xs[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spec", type=Path, default=ms.DEFAULT_SPEC)
    ap.add_argument("--duration", type=float, default=30000.0)
    ap.add_argument("--dt-out", type=float, default=0.1)
    ap.add_argument("--check-until", type=float, default=200.0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--stop", type=float, help="integrate only to this time (testing; the "
                    "chirp still sweeps over --duration)")
    ap.add_argument("--no-integrate", action="store_true")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--samples", type=Path, help="CSV t,eps_dot up to --check-until")
    args = ap.parse_args(argv)

    spec = ms.load_spec(args.spec)
    times = []
    for _ in range(max(1, args.repeats)):
        t0 = time.perf_counter()
        f = derive(spec)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    fc = cse_function(f)
    t_cse = time.perf_counter() - t0
    summary = {
        "peer": "casadi-cvodes", "casadi": ca.__version__, "python": sys.version.split()[0],
        "derive_s_median": statistics.median(times), "derive_s_all": times,
        "derive_repeats": len(times),
        "function": sizes(f), "function_cse": sizes(fc), "cse_s": t_cse,
        **checks(spec, f),
    }
    print(f"[casadi] derived in {summary['derive_s_median'] * 1e3:.1f} ms (median of "
          f"{len(times)}); n_instructions {summary['function']['n_instructions']} "
          f"({summary['function']['n_arithmetic']} arithmetic), after cse "
          f"{summary['function_cse']['n_instructions']} "
          f"({summary['function_cse']['n_arithmetic']}); anchor "
          f"{summary['anchor_max_rel_diff']:.1e}, vs sympy "
          f"{summary.get('sympy_max_rel_diff', float('nan')):.1e}", file=sys.stderr, flush=True)
    if not args.no_integrate:
        res, grid, eps_dot = integrate(fc, args.duration, args.dt_out, args.stop)
        summary.update(res)
        summary["duration_s"] = args.duration
        summary["dt_out"] = args.dt_out
        if args.samples:
            n = int(round(args.check_until / args.dt_out)) + 1
            write_samples(args.samples, grid[:n], eps_dot[:n])
    return ms.print_summary(summary, args.json)


if __name__ == "__main__":
    sys.exit(main())
