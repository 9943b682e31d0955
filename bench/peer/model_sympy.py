#!/usr/bin/env python3
"""The gyro model derived with SymPy, the way a SymPy user would: the peer of `codegen`.

Derives the full equation of motion ε̈ = F/M of a gyro spec (docs/equations.md §1–§3: all three
platform rotations, the spec's numbers folded in, i.e. the "specialised" flavour) by one
of two routes:

* ``mechanics`` (default): sympy.physics.mechanics — ReferenceFrame (ZYX body orientation
  of the platform, axis rotation by ε), Point.v2pt_theory, RigidBody, Lagrangian,
  LagrangesMethod with the friction/PTO torque in the force list;
* ``lagrange``: the plain Lagrange equation written out with SymPy matrices: inertial CoG
  positions C (r0 + R ρ_i) differentiated in time, the body rates from (C R)ᵀ d/dt(C R),
  T − U, then d/dt ∂L/∂ε̇ − ∂L/∂ε = Q.

Reports the derivation time (unsimplified), sympy.count_ops of the ε̈ expression, the
count after sympy.cse, and optionally the same after sympy.simplify under a time cap.
It checks the result against the pitch-only anchor of docs/equations.md §3.3, caches the expression
(srepr) for peer_scipy.py and writes the C code of the RHS (sympy's C99 printer).

    python model_sympy.py [--spec PATH] [--route mechanics|lagrange|both]
                          [--simplify-cap SECONDS] [--cache FILE] [--c-file FILE]
                          [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import signal
import sys
import time
import tomllib
from pathlib import Path

import sympy as sp
import sympy.physics.mechanics as me

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
DEFAULT_SPEC = REPO / "model-spec" / "specs" / "horizontal-flywheel.toml"
BUILD = HERE / "build"

# The plain symbols the RHS is a function of, in this order (as gyro-sim's
# `eps_ddot(eps, eps_dot, &PlatformMotion, c_pto)`).
ARG_NAMES = [
    "eps", "eps_dot",
    "roll", "pitch", "yaw",
    "roll_dot", "pitch_dot", "yaw_dot",
    "roll_ddot", "pitch_ddot", "yaw_ddot",
    "c_pto",
]
ARGS = sp.symbols(ARG_NAMES, real=True)
A = dict(zip(ARG_NAMES, ARGS))


def load_spec(path: Path) -> dict:
    with open(path, "rb") as fh:
        return tomllib.load(fh)


def num(x) -> sp.Expr:
    """A spec number as SymPy sees it when a user types it in: integral values exact (so
    zero offsets vanish), the rest as Floats."""
    x = float(x)
    return sp.Integer(int(x)) if x.is_integer() else sp.Float(x)


def vec3(v):
    return [num(c) for c in v]


# ---------------------------------------------------------------------------------------
# Route "mechanics": sympy.physics.mechanics
# ---------------------------------------------------------------------------------------

def derive_mechanics(spec: dict):
    t = me.dynamicsymbols._t
    eps, roll, pitch, yaw = me.dynamicsymbols("eps roll pitch yaw")
    g = num(spec["model"]["gravity"])
    c_f = num(spec["pto"]["friction"])

    N = me.ReferenceFrame("N")
    P = N.orientnew("P", "Body", [yaw, pitch, roll], "ZYX")  # C = Rz(ψ) Ry(θ) Rx(δ)
    ax = vec3(spec["gimbal"]["axis"])
    a = ax[0] * P.x + ax[1] * P.y + ax[2] * P.z
    G = P.orientnew("G", "Axis", [eps, a])

    O = me.Point("O")
    O.set_vel(N, 0)
    r0 = vec3(spec["gimbal"]["r0"])
    pG = O.locatenew("G", r0[0] * P.x + r0[1] * P.y + r0[2] * P.z)
    pG.set_vel(P, 0)
    pG.v2pt_theory(O, N, P)

    bodies = []
    for b in spec["body"]:
        rho = vec3(b.get("offset", [0.0, 0.0, 0.0]))
        cm = pG.locatenew(b["name"] + "_cm", rho[0] * G.x + rho[1] * G.y + rho[2] * G.z)
        cm.set_vel(G, 0)
        cm.v2pt_theory(pG, N, G)
        spin = b.get("spin")
        if spin:
            # A spinning, axisymmetric body: its inertia in gimbal axes is constant, so
            # its frame only needs its angular velocity relative to the gimbal.
            s = vec3(spin["axis"])
            rate = num(spin["rate"])
            frame = me.ReferenceFrame(b["name"] + "_F")
            frame.set_ang_vel(G, rate * (s[0] * G.x + s[1] * G.y + s[2] * G.z))
        else:
            frame = G
        ix, iy, iz = vec3(b["inertia"])
        mass = num(b["mass"])
        body = me.RigidBody(b["name"], cm, frame, mass, (me.inertia(G, ix, iy, iz), cm))
        body.potential_energy = mass * g * cm.pos_from(O).dot(N.z)
        bodies.append(body)

    L = me.Lagrangian(N, *bodies)
    c_pto = A["c_pto"]
    forces = [(G, -(c_f + c_pto) * eps.diff(t) * a)]
    lm = me.LagrangesMethod(L, [eps], forcelist=forces, frame=N)
    lm.form_lagranges_equations()
    M = lm.mass_matrix[0, 0]
    F = lm.forcing[0, 0]
    return to_plain(F / M, t, eps, roll, pitch, yaw)


# ---------------------------------------------------------------------------------------
# Route "lagrange": the plain Lagrange equation with matrices
# ---------------------------------------------------------------------------------------

def rot_x(q):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(q), -sp.sin(q)], [0, sp.sin(q), sp.cos(q)]])


def rot_y(q):
    return sp.Matrix([[sp.cos(q), 0, sp.sin(q)], [0, 1, 0], [-sp.sin(q), 0, sp.cos(q)]])


def rot_z(q):
    return sp.Matrix([[sp.cos(q), -sp.sin(q), 0], [sp.sin(q), sp.cos(q), 0], [0, 0, 1]])


def rodrigues(a, q):
    """R(q, a) = cos q 1 + sin q [a]× + (1 − cos q) a aᵀ."""
    a = sp.Matrix(a)
    ax = sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return sp.cos(q) * sp.eye(3) + sp.sin(q) * ax + (1 - sp.cos(q)) * (a * a.T)


def derive_lagrange(spec: dict):
    t = sp.Symbol("t")
    eps, roll, pitch, yaw = [sp.Function(n)(t) for n in ("eps", "roll", "pitch", "yaw")]
    g = num(spec["model"]["gravity"])
    c_f = num(spec["pto"]["friction"])
    a = vec3(spec["gimbal"]["axis"])
    r0 = sp.Matrix(vec3(spec["gimbal"]["r0"]))

    C = rot_z(yaw) * rot_y(pitch) * rot_x(roll)
    R = rodrigues(a, eps)
    Agim = C * R
    W = Agim.T * Agim.diff(t)  # [Ω]× in gimbal axes
    Omega = sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])

    T = 0
    U = 0
    for b in spec["body"]:
        rho = sp.Matrix(vec3(b.get("offset", [0.0, 0.0, 0.0])))
        mass = num(b["mass"])
        r = C * (r0 + R * rho)
        v = r.diff(t)
        w = Omega
        spin = b.get("spin")
        if spin:
            w = Omega + num(spin["rate"]) * sp.Matrix(vec3(spin["axis"]))
        Ib = sp.diag(*vec3(b["inertia"]))
        T += sp.Rational(1, 2) * mass * v.dot(v) + sp.Rational(1, 2) * (w.T * Ib * w)[0, 0]
        U += mass * g * r[2]
    L = T - U
    ed = eps.diff(t)
    edd = eps.diff(t, 2)
    Q = -(c_f + A["c_pto"]) * ed
    eq = L.diff(ed).diff(t) - L.diff(eps) - Q
    M = eq.diff(edd)
    F = -eq.subs(edd, 0)
    return to_plain(F / M, t, eps, roll, pitch, yaw)


def to_plain(expr, t, eps, roll, pitch, yaw):
    """Replace the functions of time and their derivatives by plain symbols."""
    rep = {eps.diff(t): A["eps_dot"], eps: A["eps"]}
    for name, f in (("roll", roll), ("pitch", pitch), ("yaw", yaw)):
        rep[f.diff(t, 2)] = A[name + "_ddot"]
        rep[f.diff(t)] = A[name + "_dot"]
        rep[f] = A[name]
    return expr.xreplace(rep)


ROUTES = {"mechanics": derive_mechanics, "lagrange": derive_lagrange}


# ---------------------------------------------------------------------------------------
# Op counts, cache, C code
# ---------------------------------------------------------------------------------------

def ops_after_cse(expr) -> tuple[int, float]:
    t0 = time.perf_counter()
    repl, red = sp.cse(expr)
    dt = time.perf_counter() - t0
    return sum(sp.count_ops(e) for _, e in repl) + sp.count_ops(red[0]), dt


def save_expr(expr, path: Path):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(sp.srepr(expr))


def load_expr(path: Path):
    ns = {name: getattr(sp, name) for name in dir(sp) if not name.startswith("_")}
    return eval(path.read_text(), ns)  # noqa: S307 — our own srepr cache


def c_source(expr) -> str:
    """C99 source of `double gyro_eps_ddot(<ARGS>)` (cse'd, sympy's C printer) and of the
    whole ε̈(t, ε, ε̇) for the benchmark's pitch-only linear chirp."""
    repl, red = sp.cse(expr)
    lines = [
        "/* Generated by bench/peer/model_sympy.py (sympy " + sp.__version__ + "). */",
        "#include <math.h>",
        "",
        "double gyro_eps_ddot(" + ", ".join("double " + n for n in ARG_NAMES) + ")",
        "{",
    ]
    for s, e in repl:
        lines.append(f"    const double {s} = {sp.ccode(e, standard='C99')};")
    lines.append(f"    return {sp.ccode(red[0], standard='C99')};")
    lines.append("}")
    lines += [
        "",
        "/* The workload: pitch θ = θ_a cos φ, φ = 2π (f0 t + (f1 − f0) t²/(2D)). */",
        "static double chirp_amp, chirp_f0, chirp_f1, chirp_d, chirp_c_pto;",
        "",
        "void gyro_set_chirp(double amp, double f0, double f1, double d, double c_pto)",
        "{",
        "    chirp_amp = amp; chirp_f0 = f0; chirp_f1 = f1; chirp_d = d; chirp_c_pto = c_pto;",
        "}",
        "",
        "double gyro_rhs(double t, double eps, double eps_dot)",
        "{",
        "    const double two_pi = 6.283185307179586;",
        "    const double k = (chirp_f1 - chirp_f0) / chirp_d;",
        "    const double ph = two_pi * (chirp_f0 * t + 0.5 * k * t * t);",
        "    const double ph_dot = two_pi * (chirp_f0 + k * t);",
        "    const double ph_ddot = two_pi * k;",
        "    const double s = sin(ph), c = cos(ph);",
        "    const double pitch = chirp_amp * c;",
        "    const double pitch_dot = -chirp_amp * ph_dot * s;",
        "    const double pitch_ddot = -chirp_amp * (ph_ddot * s + ph_dot * ph_dot * c);",
        "    return gyro_eps_ddot(eps, eps_dot, 0.0, pitch, 0.0, 0.0, pitch_dot, 0.0,",
        "                         0.0, pitch_ddot, 0.0, chirp_c_pto);",
        "}",
        "",
    ]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------
# Ours, counted the SymPy way
# ---------------------------------------------------------------------------------------

OURS_FULL = REPO / "gyro-sim" / "src" / "generated" / "full.rs"


def ours_count_ops(path: Path = OURS_FULL):
    """Read gyro-sim's generated `eps_ddot` (the specialised full model) into SymPy, one
    unevaluated expression per `let`, and count it with sympy.count_ops as a cse'd SymPy
    result would be counted (a `sin_cos()` pair is one SIN and one COS). Returns the count
    and the expression with the temporaries substituted back (for a numerical check)."""
    import re
    text = path.read_text()
    start = text.index("pub fn eps_ddot(")
    body = text[text.index("{", start) + 1:]
    body = body[:body.index("\n}\n")]
    names = {f"motion.{kind}[{i}]": ARG_NAMES[2 + 3 * k + i]
             for k, kind in enumerate(("angle", "rate", "accel")) for i in range(3)}
    local = dict(A)
    local.update({"sin": sp.sin, "cos": sp.cos})
    stmts = [" ".join(x.split()) for x in body.split(";")]
    defs = {}
    total = 0
    final = None
    for st in stmts:
        if not st:
            continue
        m = re.fullmatch(r"let \((\w+), (\w+)\) = (\w+)\.sin_cos\(\)", st)
        if m:
            sn, cn, x = m.groups()
            local[sn] = sp.Symbol(sn)
            local[cn] = sp.Symbol(cn)
            defs[local[sn]] = sp.sin(local[x])
            defs[local[cn]] = sp.cos(local[x])
            total += 2
            continue
        m = re.fullmatch(r"let (\w+) = ([\s\S]+)", st)
        if m:
            name, rhs = m.groups()
            if rhs in names:
                local[name] = A[names[rhs]]
                continue
            e = sp.parse_expr(rhs, local_dict=local, evaluate=False)
            local[name] = sp.Symbol(name)
            defs[local[name]] = e
            total += sp.count_ops(e)
            continue
        if final is not None:
            raise ValueError(f"{path}: cannot read `{st}`")
        final = sp.parse_expr(st, local_dict=local, evaluate=False)
        total += sp.count_ops(final)
    expr = final
    for sym in reversed(list(defs)):
        expr = expr.xreplace({sym: defs[sym]})
    return int(total), expr


# ---------------------------------------------------------------------------------------
# Checks
# ---------------------------------------------------------------------------------------

def anchor(spec: dict, eps, eps_dot, pitch, pitch_dot, c_pto):
    """docs/equations.md §3.3, pitch only, r0 = 0 (default spec geometry: flywheel spin about ξ,
    pendulum at [l_p, 0, 0])."""
    bodies = {b["name"]: b for b in spec["body"]}
    fw, gb, pd = bodies["flywheel"], bodies["gimbal"], bodies["pendulum"]
    m_p, l_p = pd["mass"], pd["offset"][0]
    g = spec["model"]["gravity"]
    i_zeta = fw["inertia"][2] + gb["inertia"][2] + pd["inertia"][2] + m_p * l_p**2
    i_xi = fw["inertia"][0] + gb["inertia"][0] + pd["inertia"][0]
    i_eta = fw["inertia"][1] + gb["inertia"][1] + pd["inertia"][1] + m_p * l_p**2
    i_fx_phidot = fw["inertia"][0] * fw["spin"]["rate"]
    c = spec["pto"]["friction"] + c_pto
    rhs = (i_fx_phidot * pitch_dot * math.cos(eps)
           + (i_xi - i_eta) * pitch_dot**2 * math.sin(eps) * math.cos(eps)
           - m_p * l_p * g * math.sin(pitch) * math.sin(eps) - c * eps_dot)
    return rhs / i_zeta


def anchor_check(spec: dict, expr, n=20, seed=1) -> float:
    """Max relative difference against the anchor at random pitch-only states."""
    f = sp.lambdify(ARGS, expr, modules="math")
    rng = random.Random(seed)
    worst = 0.0
    for _ in range(n):
        e, ed, p, pd, pdd, c = (rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-0.3, 0.3),
                                rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0, 1e4))
        ours = f(e, ed, 0.0, p, 0.0, 0.0, pd, 0.0, 0.0, pdd, 0.0, c)
        ref = anchor(spec, e, ed, p, pd, c)
        worst = max(worst, abs(ours - ref) / max(1.0, abs(ref)))
    return worst


def random_states(n=20, seed=2):
    rng = random.Random(seed)
    return [[rng.uniform(-1, 1) for _ in range(11)] + [rng.uniform(0, 1e4)] for _ in range(n)]


def max_diff(f1, f2, states) -> float:
    return max(abs(f1(*s) - f2(*s)) / max(1.0, abs(f2(*s))) for s in states)


class Timeout(Exception):
    pass


def with_cap(seconds, fn, *args):
    """Run fn under SIGALRM; None if it ran out of time."""
    def handler(signum, frame):
        raise Timeout()
    old = signal.signal(signal.SIGALRM, handler)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        return fn(*args)
    except Timeout:
        return None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def simplify_capped(expr, cap, label):
    """sympy.simplify under a time cap, with the op counts of the result."""
    t0 = time.perf_counter()
    simp = with_cap(cap, sp.simplify, expr)
    dt = time.perf_counter() - t0
    s = {"cap_s": cap, "simplify_s": dt, "finished": simp is not None}
    if simp is None:
        print(f"[sympy:{label}] simplify: not finished within the {cap:.0f} s cap", flush=True)
        return s
    s["count_ops"] = int(sp.count_ops(simp))
    s["count_ops_cse"] = int(ops_after_cse(simp)[0])
    f1 = sp.lambdify(ARGS, simp, modules="math")
    f2 = sp.lambdify(ARGS, expr, modules="math")
    s["max_rel_diff_vs_unsimplified"] = max_diff(f1, f2, random_states())
    print(f"[sympy:{label}] simplify: {dt:.1f} s; count_ops {s['count_ops']}, after cse "
          f"{s['count_ops_cse']}; agrees with unsimplified to "
          f"{s['max_rel_diff_vs_unsimplified']:.1e}", flush=True)
    return s


def print_summary(summary: dict, json_path: Path | None) -> int:
    """Prints `summary` as one line of JSON (what run.py reads), and writes it to
    `json_path` too if given; returns the exit code, 0."""
    text = json.dumps(summary)
    if json_path:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(text + "\n")
    print(text)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spec", type=Path, default=DEFAULT_SPEC)
    ap.add_argument("--route", choices=["mechanics", "lagrange", "both"], default="both",
                    help="derivation route(s) to time; the first is the one cached")
    ap.add_argument("--simplify-cap", type=float, default=0.0,
                    help="seconds for sympy.simplify of each route's ε̈ (0: skip)")
    ap.add_argument("--cache", type=Path, default=BUILD / "eps_ddot.srepr")
    ap.add_argument("--c-file", type=Path, default=BUILD / "gyro_rhs.c")
    ap.add_argument("--json", type=Path, help="write the summary here too")
    args = ap.parse_args(argv)

    spec = load_spec(args.spec)
    routes = ["mechanics", "lagrange"] if args.route == "both" else [args.route]
    out = {"sympy": sp.__version__, "spec": str(args.spec), "routes": {}}
    exprs = {}
    for r in routes:
        t0 = time.perf_counter()
        expr = ROUTES[r](spec)
        dt = time.perf_counter() - t0
        exprs[r] = expr
        n_ops = int(sp.count_ops(expr))
        n_cse, t_cse = ops_after_cse(expr)
        res = {"derive_s": dt, "count_ops": n_ops, "count_ops_cse": int(n_cse), "cse_s": t_cse,
               "anchor_max_rel_diff": anchor_check(spec, expr)}
        out["routes"][r] = res
        print(f"[sympy:{r}] derived in {dt:.2f} s; count_ops {n_ops}, after cse {n_cse} "
              f"(cse {t_cse:.2f} s); anchor max rel diff {res['anchor_max_rel_diff']:.2e}",
              flush=True)
    main_expr = exprs[routes[0]]
    if len(exprs) == 2:
        f1, f2 = (sp.lambdify(ARGS, exprs[r], modules="math") for r in routes)
        out["routes_max_rel_diff"] = max_diff(f1, f2, random_states())
        print(f"[sympy] the two routes agree to {out['routes_max_rel_diff']:.2e} (rel) "
              f"at random states, all rotations", flush=True)

    try:
        n, ours = ours_count_ops()
        fo = sp.lambdify(ARGS, ours, modules="math")
        fm = sp.lambdify(ARGS, main_expr, modules="math")
        out["ours"] = {"file": str(OURS_FULL), "count_ops": n,
                       "max_rel_diff_vs_sympy": max_diff(fo, fm, random_states())}
        print(f"[ours] {OURS_FULL.relative_to(REPO)}: count_ops {n}; agrees with SymPy's ε̈ "
              f"to {out['ours']['max_rel_diff_vs_sympy']:.1e} (rel)", flush=True)
    except Exception as e:  # noqa: BLE001 — a report, not a failure of the peer
        out["ours"] = {"error": f"{type(e).__name__}: {e}"}
        print(f"[ours] could not read {OURS_FULL}: {e}", flush=True)

    save_expr(main_expr, args.cache)
    args.c_file.parent.mkdir(parents=True, exist_ok=True)
    args.c_file.write_text(c_source(main_expr))
    out["cache"] = str(args.cache)
    out["c_file"] = str(args.c_file)

    if args.simplify_cap > 0:
        for r in routes:
            out["routes"][r]["simplify"] = simplify_capped(exprs[r], args.simplify_cap, r)

    return print_summary(out, args.json)


if __name__ == "__main__":
    sys.exit(main())
