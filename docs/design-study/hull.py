"""The hull section of docs/design-study.md: the constant c_PTO (both units at one
damping) that maximises the probability-weighted mean power of ``iswec-like`` over a
small scatter diagram of JONSWAP sea states, its robustness, the power per sea state, and
what tuning c_PTO to each sea state would add.

- ``scatter``: ``gyro.optimize(spec, sea=iswec-scatter.csv, …)``, Nelder–Mead after a
  scan, for JONSWAP seeds 1 and 2 (the same sea states, other records: the search's
  answer against the records' randomness);
- ``per state``: the same search on each sea state alone (seed 1);
- ``grid``: the window's mean power of every sea state at c_PTO on a grid, seeds 1 and 2
  (``gyro.heading_sweep`` at heading 0, the same run from rest and window as an
  evaluation of ``optimize``), for the figure.

Writes ``hull.json`` (every result), ``hull-table.md`` and, with matplotlib,
``hull-power.png``.

    pip install ./gyro-py matplotlib     # once
    python docs/design-study/hull.py [--out docs/design-study] [--quick]

Runs on 2 threads (gyro releases the GIL); about 2 minutes on a 2-core machine.
"""

import argparse
import concurrent.futures as cf
import json
import os
import sys
import time

import gyro

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = os.path.join(HERE, "..", "..", "model-spec", "specs", "iswec-like.toml")
SCATTER = os.path.join(HERE, "iswec-scatter.csv")
C_BOUNDS = (500.0, 20000.0)
# Each evaluation: a run from rest per sea state, 20 peak periods discarded, the mean over
# the next 100 (700 s at T_p = 7 s), 200 components, following seas (heading 0).
SEA = dict(transient_periods=20, window_periods=100)
GRID = [500.0 * k for k in range(1, 25)]  # 500 … 12,000


def scatter():
    """The sea states (hs, tp, probability) of the CSV."""
    with open(SCATTER) as f:
        rows = [l for l in f if l.strip() and not l.startswith("#")]
    names = [n.strip() for n in rows[0].split(",")]
    return [dict(zip(names, map(float, r.split(",")))) for r in rows[1:]]


def essentials(r, seconds):
    worst = min(min(x["change"]) for x in r["robustness"])
    return dict(
        optimum=r["optimum"][0],
        mean_power_w=r["mean_power_w"],
        robustness=r["robustness"][0],
        worst_change_5pct=worst,
        cases_mean_power_w=r.get("cases_mean_power_w"),
        evaluations=r["evaluations"],
        seconds=seconds,
    )


def optimise_scatter(seed):
    t0 = time.perf_counter()
    r = gyro.optimize(SPEC, sea=SCATTER, seed=seed, vary={"c_pto": C_BOUNDS}, scan=8, **SEA)
    return dict(seed=seed, **essentials(r, time.perf_counter() - t0))


def optimise_state(s):
    t0 = time.perf_counter()
    r = gyro.optimize(SPEC, waves="jonswap", hs=s["hs"], tp=s["tp"], seed=1, vary={"c_pto": C_BOUNDS}, scan=8, **SEA)
    return dict(hs=s["hs"], tp=s["tp"], **essentials(r, time.perf_counter() - t0))


def grid_point(s, c, seed):
    tp = s["tp"]
    r = gyro.heading_sweep(SPEC, waves="jonswap", hs=s["hs"], tp=tp, seed=seed, headings=[0.0], c_pto=c,
                           duration=(SEA["transient_periods"] + SEA["window_periods"]) * tp,
                           transient=SEA["transient_periods"] * tp)
    return dict(hs=s["hs"], tp=tp, seed=seed, c_pto=c, mean_power_w=r["points"][0]["mean_power_w"])


def compute(states, grid, seeds):
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        f_scatter = [pool.submit(optimise_scatter, seed) for seed in seeds]
        f_states = [pool.submit(optimise_state, s) for s in states]
        f_grid = [pool.submit(grid_point, s, c, seed) for seed in seeds for s in states for c in grid]
        done = 0
        total = len(f_scatter) + len(f_states) + len(f_grid)
        for _ in cf.as_completed(f_scatter + f_states + f_grid):
            done += 1
            print(f"\r{done}/{total}", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
        return [f.result() for f in f_scatter], [f.result() for f in f_states], [f.result() for f in f_grid]


def weighted(states, powers):
    total = sum(s["probability"] for s in states)
    return sum(s["probability"] * p for s, p in zip(states, powers)) / total


def table(states, scat, per_state):
    best = scat[0]
    lines = [
        "| H_s (m) | T_p (s) | p | P at the scatter's c* (kW) | own optimum c | own P (kW) | own worst ±5 % |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s, p, own in zip(states, best["cases_mean_power_w"], per_state):
        lines.append(
            f"| {s['hs']:g} | {s['tp']:g} | {s['probability']:g} | {p / 1000:.2f} | {own['optimum']:.0f} | "
            f"{own['mean_power_w'] / 1000:.2f} | {own['worst_change_5pct'] * 100:+.1f} % |"
        )
    tuned = weighted(states, [o["mean_power_w"] for o in per_state])
    lines.append(
        f"| **Σ p_i P_i** | | 1 | **{best['mean_power_w'] / 1000:.2f}** (c* = {best['optimum']:.0f}) | | "
        f"**{tuned / 1000:.2f}** (tuned per state) | |"
    )
    return "\n".join(lines) + "\n"


def draw(states, scat, grid, out):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no figure", file=sys.stderr)
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for seed, style in ((1, "o-"), (2, "s--")):
        cs = sorted({g["c_pto"] for g in grid if g["seed"] == seed})
        if not cs:
            continue
        p = []
        for c in cs:
            at = {(g["hs"], g["tp"]): g["mean_power_w"] for g in grid if g["seed"] == seed and g["c_pto"] == c}
            p.append(weighted(states, [at[(s["hs"], s["tp"])] for s in states]) / 1000)
        a.plot(cs, p, style, ms=3, label=f"grid, seed {seed}")
    for r, m in zip(scat, ("*", "P")):
        a.plot([r["optimum"]], [r["mean_power_w"] / 1000], m, ms=12, label=f"optimize, seed {r['seed']}")
    a.set_xlabel("c_PTO of both units (N m s/rad)")
    a.set_ylabel("Σ p_i P_i (kW)")
    a.set_title("iswec-like over the scatter diagram")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    for s in states:
        pts = sorted((g["c_pto"], g["mean_power_w"] / 1000) for g in grid
                     if g["seed"] == 1 and g["hs"] == s["hs"] and g["tp"] == s["tp"])
        b.plot(*zip(*pts), "-", label=f"H_s {s['hs']:g} m, T_p {s['tp']:g} s")
    b.set_xlabel("c_PTO of both units (N m s/rad)")
    b.set_ylabel("mean power (kW), seed 1")
    b.set_title("each sea state")
    b.grid(alpha=0.3)
    b.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hull-power.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=HERE)
    ap.add_argument("--quick", action="store_true", help="seed 1 only, a coarse grid")
    a = ap.parse_args()
    t0 = time.perf_counter()
    states = scatter()
    seeds, grid = ([1], GRID[::4]) if a.quick else ([1, 2], GRID)
    scat, per_state, points = compute(states, grid, seeds)
    seconds = time.perf_counter() - t0
    result = dict(gyro_version=gyro.__version__, settings=dict(SEA, c_bounds=C_BOUNDS, components=200, heading=0),
                  states=states, scatter=scat, per_state=per_state, grid=points, seconds=seconds)
    with open(os.path.join(a.out, "hull.json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(a.out, "hull-table.md"), "w") as f:
        f.write(table(states, scat, per_state))
    draw(states, scat, points, a.out)
    for r in scat:
        print(f"seed {r['seed']}: c* = {r['optimum']:.0f}, {r['mean_power_w'] / 1000:.3f} kW, "
              f"±5 % {r['robustness']['change']}, {r['evaluations']} evaluations, {r['seconds']:.0f} s")
    print(f"{seconds:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
