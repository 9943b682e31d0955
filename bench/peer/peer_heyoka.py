#!/usr/bin/env python3
"""heyoka peer: our own generated model as heyoka expressions, integrated by heyoka's
Taylor method (LLVM JIT), one chirp at a time and in batch mode.

    python peer_heyoka.py [--duration 30000] [--c-pto 0,4000] [--repeats 3]
                          [--batch-amplitudes 4:16:1] [--check-until 200] [--dt-out 0.1]
                          [--samples FILE] [--json FILE] [--no-batch]

The model: the specialised ε̈ of the default spec exactly as `cargo xtask gen` wrote it
(gyro-engine/src/generated/horizontal_flywheel/full.rs, function `eps_ddot`), read back
statement by statement into heyoka expressions (`let t = …;` and `x.sin_cos()`), with the
pitch-only platform motion of the workload (roll = yaw = 0, θ = θ_a cos φ(t) and its exact
derivatives, φ the linear up-chirp's phase of peer_scipy.py). c_PTO is heyoka's
parameter 0, and in batch mode θ_a is parameter 1, so one compiled integrator serves
every case. So heyoka and gyro-sim integrate the same arithmetic; only the method differs.

Timed (wall clock, median of --repeats): `propagate_until(duration)` from ε = ε̇ = 0 at
tol = 1e-9 (heyoka's one tolerance, relative and absolute), for each --c-pto; the
integrator's construction (decomposition and JIT) separately. Batch mode: the amplitudes
of --batch-amplitudes (Figs. 10–11: 13 up-chirps 4°–16°) in lanes of
`heyoka.recommended_simd_size()` (4 with AVX2), the last batch padded with copies of its
last amplitude, each batch one `propagate_until`; the time is the sum over the batches.
Accuracy: ε̇ on t = 0, 0.1, …, --check-until from `propagate_grid` at c_PTO = the first
--c-pto, written to --samples for run.py to compare with ours.
"""

from __future__ import annotations

import argparse
import math
import re
import statistics
import sys
import time
from pathlib import Path

import heyoka as hy
import numpy as np

import model_sympy as ms
from peer_scipy import F0, F1, PITCH_AMP, TWO_PI, write_samples

FULL_RS = (ms.REPO / "gyro-engine" / "src" / "generated" / "horizontal_flywheel"
           / "full.rs")

# The platform motion's components gyro-sim's `eps_ddot` reads (`motion.angle[1]` is
# pitch), pitch only: everything but pitch and its derivatives is zero.
ZERO_MOTION = {"angle": [0.0, None, 0.0], "rate": [0.0, None, 0.0],
               "accel": [0.0, None, 0.0]}


def eps_ddot_source(path: Path = FULL_RS) -> list[str]:
    """The statements of the generated `eps_ddot`, one per item, without `let`/`;`."""
    text = path.read_text()
    m = re.search(r"pub fn eps_ddot\([^)]*\)\s*->\s*f64\s*\{(.*?)\n\}", text, re.S)
    if not m:
        raise SystemExit(f"{path}: no `pub fn eps_ddot(...) -> f64 {{ ... }}` found")
    body = m.group(1)
    statements = [s.strip() for s in body.split(";")]
    return [" ".join(s.split()) for s in statements if s]


def _sin(x):
    return math.sin(x) if isinstance(x, float) else hy.sin(x)


def _cos(x):
    return math.cos(x) if isinstance(x, float) else hy.cos(x)


def translate(statements: list[str], env: dict):
    """Evaluates the Rust statements with heyoka expressions (or floats where the workload
    makes a quantity zero) in `env`; returns the last expression, ε̈."""
    let_pair = re.compile(r"let \((\w+), (\w+)\) = (\w+)\.sin_cos\(\)$")
    let_one = re.compile(r"let (\w+) = (.+)$")
    motion = re.compile(r"motion\.(angle|rate|accel)\[(\d)\]")
    for s in statements[:-1]:
        if m := let_pair.match(s):
            x = env[m.group(3)]
            env[m.group(1)], env[m.group(2)] = _sin(x), _cos(x)
        elif m := let_one.match(s):
            expr = motion.sub(lambda k: f"_motion['{k.group(1)}'][{k.group(2)}]", m.group(2))
            env[m.group(1)] = eval(expr, {"__builtins__": {}}, env)  # noqa: S307 (our file)
        else:
            raise SystemExit(f"{FULL_RS}: a statement the reader does not know: {s!r}")
    return eval(statements[-1], {"__builtins__": {}}, env)  # noqa: S307


def chirp(duration: float, amplitude):
    """θ, θ̇, θ̈ of the up-chirp as expressions of heyoka's time."""
    t = hy.time
    k = (F1 - F0) / duration
    ph = TWO_PI * (F0 * t + 0.5 * k * t * t)
    ph_dot = TWO_PI * (F0 + k * t)
    ph_ddot = TWO_PI * k
    s, c = hy.sin(ph), hy.cos(ph)
    return amplitude * c, -amplitude * ph_dot * s, -amplitude * (ph_ddot * s + ph_dot * ph_dot * c)


def system(duration: float, amplitude):
    eps, eps_dot = hy.make_vars("eps", "eps_dot")
    pitch, pitch_dot, pitch_ddot = chirp(duration, amplitude)
    motion = {k: list(v) for k, v in ZERO_MOTION.items()}
    motion["angle"][1], motion["rate"][1], motion["accel"][1] = pitch, pitch_dot, pitch_ddot
    env = {"eps": eps, "eps_dot": eps_dot, "c_pto": hy.par[0], "_motion": motion}
    acc = translate(eps_ddot_source(), env)
    return [(eps, eps_dot), (eps_dot, acc)]


def single(duration: float, c_ptos: list[float], repeats: int) -> dict:
    t0 = time.perf_counter()
    ta = hy.taylor_adaptive(system(duration, PITCH_AMP), [0.0, 0.0], tol=1e-9, pars=[0.0])
    build = time.perf_counter() - t0
    out = {"build_s": build, "order": ta.order, "cases": []}
    for c in c_ptos:
        walls, steps, final = [], None, None
        for _ in range(max(1, repeats)):
            ta.time = 0.0
            ta.state[:] = 0.0
            ta.pars[0] = c
            t0 = time.perf_counter()
            res = ta.propagate_until(duration)
            walls.append(time.perf_counter() - t0)
            steps = int(res[3])
            final = [float(ta.state[0]), float(ta.state[1])]
            if res[0] != hy.taylor_outcome.time_limit:
                raise SystemExit(f"heyoka stopped early at c_PTO {c}: {res[0]}")
        out["cases"].append({"c_pto": c, "wall_time_s": statistics.median(walls),
                             "wall_time_s_all": walls, "steps": steps, "final": final})
    return out, ta


def samples(ta, c: float, until: float, dt: float):
    ta.time = 0.0
    ta.state[:] = 0.0
    ta.pars[0] = c
    grid = np.arange(0.0, until + 0.5 * dt, dt)
    res = ta.propagate_grid(grid)
    return grid, res[5][:, 1]


def batch(duration: float, amplitudes: list[float], repeats: int) -> dict:
    lanes = hy.recommended_simd_size()
    t0 = time.perf_counter()
    ta = hy.taylor_adaptive_batch(system(duration, hy.par[1]), np.zeros((2, lanes)),
                                  tol=1e-9, pars=np.zeros((2, lanes)))
    build = time.perf_counter() - t0
    groups = [amplitudes[i:i + lanes] for i in range(0, len(amplitudes), lanes)]
    walls = []
    for _ in range(max(1, repeats)):
        total = 0.0
        for g in groups:
            g = g + [g[-1]] * (lanes - len(g))
            ta.set_time(0.0)
            ta.state[:] = 0.0
            ta.pars[0, :] = 0.0
            ta.pars[1, :] = [math.radians(a) for a in g]
            t0 = time.perf_counter()
            ta.propagate_until(duration)
            total += time.perf_counter() - t0
        walls.append(total)
    return {"lanes": lanes, "batches": len(groups), "cases": len(amplitudes),
            "build_s": build, "wall_time_s": statistics.median(walls),
            "wall_time_s_all": walls}


def amplitude_list(text: str) -> list[float]:
    a, b, step = (float(x) for x in text.split(":"))
    n = int(round((b - a) / step))
    return [a + i * step for i in range(n + 1)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=30000.0)
    ap.add_argument("--c-pto", default="0,4000", help="comma list, N m s/rad")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--batch-amplitudes", default="4:16:1", help="A:B:STEP degrees")
    ap.add_argument("--no-batch", action="store_true")
    ap.add_argument("--check-until", type=float, default=200.0)
    ap.add_argument("--dt-out", type=float, default=0.1)
    ap.add_argument("--samples", type=Path, help="CSV t,eps_dot up to --check-until")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    c_ptos = [float(c) for c in args.c_pto.split(",")]
    res, ta = single(args.duration, c_ptos, args.repeats)
    summary = {"peer": "heyoka", "heyoka": hy.__version__, "python": sys.version.split()[0],
               "duration_s": args.duration, "tol": 1e-9, "model": str(FULL_RS.name),
               "single": res}
    for case in res["cases"]:
        print(f"[heyoka] c_PTO {case['c_pto']:g}: {case['wall_time_s'] * 1e3:.1f} ms "
              f"(median of {len(case['wall_time_s_all'])}), {case['steps']} steps of order "
              f"{res['order']}", file=sys.stderr, flush=True)
    if args.samples:
        grid, eps_dot = samples(ta, c_ptos[0], args.check_until, args.dt_out)
        write_samples(args.samples, grid, eps_dot)
    if not args.no_batch:
        summary["batch"] = batch(args.duration, amplitude_list(args.batch_amplitudes),
                                 args.repeats)
        b = summary["batch"]
        print(f"[heyoka] batch: {b['cases']} chirps in {b['batches']} batches of "
              f"{b['lanes']} lanes: {b['wall_time_s']:.2f} s", file=sys.stderr, flush=True)
    return ms.print_summary(summary, args.json)


if __name__ == "__main__":
    sys.exit(main())
