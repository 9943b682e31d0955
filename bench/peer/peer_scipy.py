#!/usr/bin/env python3
"""SciPy peer: solve_ivp(method="DOP853", rtol=1e-9, atol=1e-9) with the SymPy-derived RHS.

    python peer_scipy.py --rhs python|c [--duration 30000] [--dt-out 0.1]
                         [--check-until 200] [--stop T] [--json FILE] [--samples FILE]

--rhs python: the ε̈ expression lambdified to `math` (with cse=True) and the chirp in
              plain Python;
--rhs c:      the same expression through SymPy's C99 printer (model_sympy.c_source),
              compiled with `gcc -O2 -shared -fPIC` and called through ctypes; the chirp
              is in the C file too, so one ctypes call per RHS evaluation.

Both wrap the call in the same Python `fun(t, y) -> [ε̇, ε̈]`, so the difference between
the two is the cost of evaluating ε̈. The ε̈ expression is read from the cache that
model_sympy.py writes (build/eps_ddot.srepr), or derived here (mechanics route) if the
cache is missing. Only solve_ivp is timed (wall clock); the derivation, lambdify and the
C compile are timed separately. The workload is the pitch-only linear up-chirp of the
README (8°, periods 15 s → 3 s over the duration), c_PTO = 0, ε = ε̇ = 0 at t = 0.
"""

from __future__ import annotations

import argparse
import ctypes
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp

import model_sympy as ms

# The workload (README, "Workload").
PITCH_AMP = math.radians(8.0)
PERIOD_START, PERIOD_END = 15.0, 3.0  # up-chirp: frequency rises from 1/15 Hz to 1/3 Hz
F0, F1 = 1.0 / PERIOD_START, 1.0 / PERIOD_END
C_PTO = 0.0
TWO_PI = 2.0 * math.pi


def chirp_py(duration: float):
    k = (F1 - F0) / duration
    amp = PITCH_AMP
    sin, cos = math.sin, math.cos

    def pitch_motion(t):
        ph = TWO_PI * (F0 * t + 0.5 * k * t * t)
        ph_dot = TWO_PI * (F0 + k * t)
        ph_ddot = TWO_PI * k
        s, c = sin(ph), cos(ph)
        return amp * c, -amp * ph_dot * s, -amp * (ph_ddot * s + ph_dot * ph_dot * c)

    return pitch_motion


def eps_ddot_expr():
    cache = ms.BUILD / "eps_ddot.srepr"
    if cache.exists():
        return ms.load_expr(cache), "cache"
    t0 = time.perf_counter()
    expr = ms.derive_mechanics(ms.load_spec(ms.DEFAULT_SPEC))
    ms.save_expr(expr, cache)
    return expr, f"derived in {time.perf_counter() - t0:.2f} s"


def python_rhs(expr, duration):
    t0 = time.perf_counter()
    f = sp.lambdify(ms.ARGS, expr, modules="math", cse=True)
    setup = time.perf_counter() - t0
    motion = chirp_py(duration)

    def eps_ddot(t, eps, eps_dot):
        p, pd, pdd = motion(t)
        return f(eps, eps_dot, 0.0, p, 0.0, 0.0, pd, 0.0, 0.0, pdd, 0.0, C_PTO)

    return eps_ddot, {"lambdify_s": setup}


def c_rhs(expr, duration):
    src = ms.BUILD / "gyro_rhs.c"
    so = ms.BUILD / "gyro_rhs.so"
    t0 = time.perf_counter()
    src.parent.mkdir(parents=True, exist_ok=True)
    src.write_text(ms.c_source(expr))
    t1 = time.perf_counter()
    cmd = ["gcc", "-O2", "-shared", "-fPIC", "-o", str(so), str(src), "-lm"]
    subprocess.run(cmd, check=True)
    t2 = time.perf_counter()
    lib = ctypes.CDLL(str(so))
    lib.gyro_set_chirp.argtypes = [ctypes.c_double] * 5
    lib.gyro_set_chirp.restype = None
    lib.gyro_rhs.argtypes = [ctypes.c_double] * 3
    lib.gyro_rhs.restype = ctypes.c_double
    lib.gyro_set_chirp(PITCH_AMP, F0, F1, duration, C_PTO)
    gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.split("\n")[0]
    return lib.gyro_rhs, {"c_print_s": t1 - t0, "gcc_s": t2 - t1, "gcc": gcc,
                          "c_lines": src.read_text().count("\n")}


def run(rhs_kind: str, duration: float, dt_out: float, check_until: float, stop=None):
    expr, source = eps_ddot_expr()
    eps_ddot, info = (python_rhs if rhs_kind == "python" else c_rhs)(expr, duration)

    def fun(t, y):
        eps, eps_dot = y.tolist()
        return [eps_dot, eps_ddot(t, eps, eps_dot)]

    t_end = duration if stop is None else stop
    n_out = int(round(t_end / dt_out))
    grid = np.linspace(0.0, t_end, n_out + 1)
    t0 = time.perf_counter()
    sol = solve_ivp(fun, (0.0, t_end), [0.0, 0.0], method="DOP853", rtol=1e-9, atol=1e-9,
                    t_eval=grid)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise SystemExit(f"solve_ivp failed: {sol.message}")
    n_check = int(round(check_until / dt_out)) + 1
    summary = {
        "peer": f"scipy-dop853-{rhs_kind}",
        "scipy": scipy.__version__, "numpy": np.__version__, "sympy": sp.__version__,
        "python": sys.version.split()[0],
        "expr": source, "duration_s": duration, "t_end_s": t_end, "dt_out": dt_out,
        "wall_time_s": wall, "nfev": int(sol.nfev),
        "final": [float(sol.y[0, -1]), float(sol.y[1, -1])],
        **info,
    }
    return summary, sol.t[:n_check], sol.y[1, :n_check]


def write_samples(path: Path, t, eps_dot):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        fh.write("t,eps_dot\n")
        for a, b in zip(t, eps_dot):
            fh.write(f"{float(a)!r},{float(b)!r}\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rhs", choices=["python", "c"], required=True)
    ap.add_argument("--duration", type=float, default=30000.0)
    ap.add_argument("--dt-out", type=float, default=0.1)
    ap.add_argument("--check-until", type=float, default=200.0)
    ap.add_argument("--stop", type=float, help="integrate only to this time (testing; the "
                    "chirp still sweeps over --duration)")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--samples", type=Path, help="CSV t,eps_dot up to --check-until")
    args = ap.parse_args(argv)
    summary, t, eps_dot = run(args.rhs, args.duration, args.dt_out, args.check_until,
                                args.stop)
    if args.samples:
        write_samples(args.samples, t, eps_dot)
    return ms.print_summary(summary, args.json)


if __name__ == "__main__":
    sys.exit(main())
