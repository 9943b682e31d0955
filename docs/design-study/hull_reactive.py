"""The reactive part of the hull section of docs/design-study.md: the spring–damper pair
(c_PTO, k_PTO), one for both units of ``iswec-like``, that maximises the
probability-weighted mean power over the scatter diagram of ``hull.py``, against the
constant damping ``hull.py`` found (read from ``hull.json``).

- ``scatter``: ``gyro.optimize(spec, sea=iswec-scatter.csv, vary={"c_pto": …,
  "k_pto": …}, …)``, Nelder–Mead after a scan, JONSWAP seeds 1 and 2, the same sea
  states, runs and windows as ``hull.py``.

Writes ``hull-reactive.json`` and ``hull-reactive-table.md``.

    pip install ./gyro-py                 # once
    python docs/design-study/hull_reactive.py [--out docs/design-study] [--quick]
"""

import argparse
import concurrent.futures as cf
import json
import os
import sys
import time

import gyro

from hull import C_BOUNDS, SCATTER, SEA, SPEC, scatter

K_BOUNDS = (-40000.0, 40000.0)


def optimise(seed, vary, scan=8):
    t0 = time.perf_counter()
    r = gyro.optimize(SPEC, sea=SCATTER, seed=seed, vary=vary, scan=scan, **SEA)
    worst = min(min(x["change"]) for x in r["robustness"])
    return dict(
        seed=seed,
        law=r["law"],
        optimum=r["optimum"],
        mean_power_w=r["mean_power_w"],
        robustness=r["robustness"],
        worst_change_5pct=worst,
        cases_mean_power_w=r.get("cases_mean_power_w"),
        evaluations=r["evaluations"],
        seconds=time.perf_counter() - t0,
    )


def table(states, constant, reactive):
    lines = [
        "| H_s (m) | T_p (s) | p | damper at c* (kW) | spring–damper at (c*, k*) (kW) | gain |",
        "|---:|---:|---:|---:|---:|---:|",
    ]
    for s, pc, pr in zip(states, constant["cases_mean_power_w"], reactive["cases_mean_power_w"]):
        lines.append(
            f"| {s['hs']:g} | {s['tp']:g} | {s['probability']:g} | {pc / 1000:.2f} | {pr / 1000:.2f} | "
            f"{(pr / pc - 1) * 100:+.0f} % |"
        )
    c, k = reactive["optimum"]
    pc, pr = constant["mean_power_w"], reactive["mean_power_w"]
    lines.append(
        f"| **Σ p_i P_i** | | 1 | **{pc / 1000:.2f}** (c* = {constant['optimum']:.0f}) | "
        f"**{pr / 1000:.2f}** (c* = {c:.0f}, k* = {k:.0f}) | **{(pr / pc - 1) * 100:+.0f} %** |"
    )
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--quick", action="store_true", help="seed 1 only")
    a = ap.parse_args()
    t0 = time.perf_counter()
    states = scatter()
    with open(os.path.join(a.out, "hull.json")) as f:
        constant = {r["seed"]: r for r in json.load(f)["scatter"]}
    seeds = [1] if a.quick else [1, 2]
    vary = {"c_pto": C_BOUNDS, "k_pto": K_BOUNDS}
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        reactive = list(pool.map(lambda s: optimise(s, vary), seeds))
    seconds = time.perf_counter() - t0
    result = dict(gyro_version=gyro.__version__, settings=dict(SEA, c_bounds=C_BOUNDS, k_bounds=K_BOUNDS),
                  states=states, reactive=reactive, seconds=seconds)
    with open(os.path.join(a.out, "hull-reactive.json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(a.out, "hull-reactive-table.md"), "w") as f:
        f.write(table(states, constant[1], reactive[0]))
    for r in reactive:
        c = constant[r["seed"]]
        print(f"seed {r['seed']}: (c, k) = ({r['optimum'][0]:.0f}, {r['optimum'][1]:.0f}), "
              f"{r['mean_power_w'] / 1000:.3f} kW against the damper's {c['mean_power_w'] / 1000:.3f} kW "
              f"(c* = {c['optimum']:.0f}); worst ±5 % {r['worst_change_5pct'] * 100:+.1f} %, "
              f"{r['evaluations']} evaluations, {r['seconds']:.0f} s")
    print(f"{seconds:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
