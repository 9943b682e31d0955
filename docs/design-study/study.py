"""The design study of docs/design-study.md: for the paper's machine on prescribed pitch,
three ways to choose the PTO at each case of a grid of periods and amplitudes (the
Fig. 14 grid, thinned):

- ``constant``: the best constant damping c_PTO (objective ``mean-power``), started from
  the optimum of the paper's slow ramp (``power-map``);
- ``margin``: the best constant damping at least ``--margin-delta`` from the nearest
  fold or period doubling of the gyro's periodic orbit (objective ``margin``);
- ``reactive``: the best spring-damper pair (c_PTO, k_PTO), k_PTO of either sign.

Each optimum comes with its robustness: the mean power at 0.95 and 1.05 times each
variable (``gyro.optimize``'s ``robustness``). Writes ``study.json`` (every result),
``table.md`` (the table in docs/design-study.md) and, with matplotlib installed,
``power.png`` and ``robustness.png``.

    pip install ./gyro-py matplotlib     # once
    python docs/design-study/study.py [--out docs/design-study] [--quick]

Runs on 2 threads (gyro releases the GIL); about 6 minutes on a 2-core machine.
"""

import argparse
import concurrent.futures as cf
import json
import os
import sys
import time

import gyro

PERIODS = [3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0]
AMPLITUDES = [4.0, 8.0, 12.0, 16.0]
QUICK = ([4.0, 5.0, 8.0], [8.0])
C_BOUNDS = (0.0, 20000.0)
K_BOUNDS = (-20000.0, 20000.0)


def methods(margin_delta, c_star):
    """The margin and reactive searches, as keyword arguments of gyro.optimize. The
    reactive one starts from the constant optimum c_star with no spring; the margin one
    from 2δ below c_star: Nelder–Mead started at c_star itself, or from the middle of the
    bounds, can step past a fold onto the low-power branch, where the margin is large and
    the power small (seen at T = 4 and 5 s, 8°)."""
    clamp = lambda c: min(max(c, C_BOUNDS[0]), C_BOUNDS[1])
    return {
        "margin": dict(
            vary={"c_pto": C_BOUNDS + (clamp(c_star - 2 * margin_delta),)},
            objective="margin",
            margin_delta=margin_delta,
        ),
        "reactive": dict(
            vary={"c_pto": C_BOUNDS + (clamp(c_star),), "k_pto": K_BOUNDS + (0.0,)},
            pto_law="spring-damper",
        ),
    }


def one(period, amplitude, method, kw):
    """One optimisation: the result's essentials, or the error of a failed one."""
    t0 = time.perf_counter()
    try:
        r = gyro.optimize(pitch_deg=amplitude, period=period, **kw)
    except Exception as e:  # a failed case is reported in the table, not fatal
        return dict(period_s=period, amplitude_deg=amplitude, method=method, error=str(e))
    worst = min(min(x["change"]) for x in r["robustness"])
    return dict(
        period_s=period,
        amplitude_deg=amplitude,
        method=method,
        optimum=r["optimum"],
        variables=r["variables"],
        mean_power_w=r["mean_power_w"],
        worst_change_5pct=worst,
        margin=r.get("margin"),
        evaluations=r["evaluations"],
        seconds=time.perf_counter() - t0,
    )


def ramp_optimum(period, amplitude):
    """The c_PTO of the largest moving mean power along the paper's slow ramp (what
    ``power-map`` reports): the constant search's start. From the middle of the bounds
    Nelder–Mead can stall where the gyro hardly moves from rest (at 4°, c_PTO = 10,000
    absorbs about 1 W and so does everything near it), while the ramp finds the region of
    the optimum in one run."""
    p = gyro.power_map(periods=[period], amplitudes_deg=[amplitude])["points"][0]
    return min(max(p["optimal_c_pto"], C_BOUNDS[0]), C_BOUNDS[1])


def case(period, amplitude, margin_delta):
    """The three optima of one case: the constant damping first (from the ramp's
    optimum), the others from it."""
    start = ramp_optimum(period, amplitude)
    constant = one(period, amplitude, "constant", dict(vary={"c_pto": C_BOUNDS + (start,)}))
    c_star = constant["optimum"][0] if "optimum" in constant else sum(C_BOUNDS) / 2
    return [constant] + [one(period, amplitude, m, kw) for m, kw in methods(margin_delta, c_star).items()]


def compute(periods, amplitudes, margin_delta):
    jobs = [(p, a) for p in periods for a in amplitudes]
    results = []
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(case, p, a, margin_delta) for p, a in jobs]
        for k, f in enumerate(cf.as_completed(futures), 1):
            results.extend(f.result())
            print(f"\r{k}/{len(jobs)} cases", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    results.sort(key=lambda r: (r["period_s"], r["amplitude_deg"], r["method"]))
    return results


def by_case(results):
    cases = {}
    for r in results:
        cases.setdefault((r["period_s"], r["amplitude_deg"]), {})[r["method"]] = r
    return cases


def kw(x):
    return f"{x / 1000:.2f}"


# Below this constant-damping power (W) the gyro stays in its small oscillation from rest
# whatever the damping, and a ratio to it says nothing.
NEGLIGIBLE_W = 100.0


def table(results, margin_delta):
    """The markdown table: per case the three optima, their power and worst ±5 % change."""
    lines = [
        f"| T (s) | A (°) | constant: c* | P (kW) | worst ±5 % | margin (δ = {margin_delta:g}): c | P (kW) | worst ±5 % | reactive: c, k | P (kW) | gain over constant |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for (p, a), m in sorted(by_case(results).items()):
        row = [f"{p:g}", f"{a:g}"]
        for name in ("constant", "margin", "reactive"):
            r = m.get(name, {})
            if "error" in r or not r:
                row += ["failed", "", ""] if name != "reactive" else ["failed", "", ""]
                continue
            x = ", ".join(f"{v:.0f}" for v in r["optimum"])
            row += [x, kw(r["mean_power_w"])]
            if name == "reactive":
                c = m.get("constant", {}).get("mean_power_w")
                if c is None:
                    row.append("")
                elif c < NEGLIGIBLE_W:
                    row.append(f"(constant {c:.0f} W)")
                else:
                    row.append(f"{(r['mean_power_w'] / c - 1) * 100:+.1f} %")
            else:
                row.append(f"{r['worst_change_5pct'] * 100:+.1f} %")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def summary(results):
    """Means over the cases where all three succeeded and the constant damping absorbs
    more than NEGLIGIBLE_W: what each choice gains or keeps; and how many cases the margin
    search kept within 10 % of the constant optimum's power (its robust successes)."""
    rows = [m for m in by_case(results).values()
            if all("mean_power_w" in m.get(k, {}) for k in ("constant", "margin", "reactive"))
            and m["constant"]["mean_power_w"] >= NEGLIGIBLE_W]
    if not rows:
        return {}
    n = len(rows)
    mean = lambda f: sum(f(m) for m in rows) / n
    return dict(
        cases=n,
        constant_worst_change=mean(lambda m: m["constant"]["worst_change_5pct"]),
        margin_worst_change=mean(lambda m: m["margin"]["worst_change_5pct"]),
        margin_power_ratio=mean(lambda m: m["margin"]["mean_power_w"] / m["constant"]["mean_power_w"]),
        reactive_power_ratio=mean(lambda m: m["reactive"]["mean_power_w"] / m["constant"]["mean_power_w"]),
        margin_kept_power=sum(m["margin"]["mean_power_w"] >= 0.9 * m["constant"]["mean_power_w"] for m in rows),
        negligible_constant=sum(
            1 for m in by_case(results).values() if m.get("constant", {}).get("mean_power_w", 1e9) < NEGLIGIBLE_W
        ),
    )


def draw(results, out):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no figures", file=sys.stderr)
        return
    cases = by_case(results)
    amps = sorted({a for _, a in cases})
    fig, axes = plt.subplots(1, len(amps), figsize=(4 * len(amps), 3.6), sharey=False, squeeze=False)
    for ax, a in zip(axes[0], amps):
        for name, style in (("constant", "o-"), ("margin", "s--"), ("reactive", "^-")):
            pts = sorted((p, m[name]["mean_power_w"] / 1000) for (p, aa), m in cases.items() if aa == a and "mean_power_w" in m.get(name, {}))
            if pts:
                ax.plot(*zip(*pts), style, label=name)
        ax.set_title(f"pitch {a:g}°")
        ax.set_xlabel("period T (s)")
        ax.set_ylabel("best mean power (kW)")
        ax.grid(alpha=0.3)
    axes[0][0].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "power.png"), dpi=110)
    fig, axes = plt.subplots(1, len(amps), figsize=(4 * len(amps), 3.6), squeeze=False)
    for ax, a in zip(axes[0], amps):
        for name, style in (("constant", "o-"), ("margin", "s--"), ("reactive", "^-")):
            pts = sorted((p, 100 * m[name]["worst_change_5pct"]) for (p, aa), m in cases.items() if aa == a and "worst_change_5pct" in m.get(name, {}))
            if pts:
                ax.plot(*zip(*pts), style, label=name)
        ax.set_title(f"pitch {a:g}°")
        ax.set_xlabel("period T (s)")
        ax.set_ylabel("worst power change at ±5 % (%)")
        ax.grid(alpha=0.3)
    axes[0][0].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "robustness.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--quick", action="store_true", help="3 periods at 8° only")
    ap.add_argument("--margin-delta", type=float, default=500.0, help="N m s/rad (default 500)")
    ap.add_argument("--from-json", metavar="STUDY.json", help="redraw the table and figures of an earlier run")
    a = ap.parse_args()
    periods, amplitudes = QUICK if a.quick else (PERIODS, AMPLITUDES)
    t0 = time.perf_counter()
    if a.from_json:
        with open(a.from_json) as f:
            earlier = json.load(f)
        results, a.margin_delta, version = earlier["results"], earlier["margin_delta"], earlier["gyro_version"]
    else:
        results, version = compute(periods, amplitudes, a.margin_delta), gyro.__version__
    s = summary(results)
    with open(os.path.join(a.out, "study.json"), "w") as f:
        json.dump(dict(margin_delta=a.margin_delta, gyro_version=version, summary=s, results=results), f, indent=1)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table(results, a.margin_delta))
    draw(results, a.out)
    print(json.dumps(s, indent=1))
    print(f"{len(results)} optimisations in {time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
