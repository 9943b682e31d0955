#!/usr/bin/env python3
"""Driver of the peer comparison (run it through run.sh, which makes the venv).

Builds ours in release, runs every workload once in this one invocation (ours three
times, median), each under a timeout, and prints one table: workload, ours, the peer's,
the ratio peer/ours, plus the derivation times, the op counts and the accuracy check
(max |Δε̇| on t = 0, 0.1, …, 200 s). Everything it measured also goes to
build/results.json; each step's own output to build/logs/.

    .venv/bin/python run.py [--duration 30000] [--simplify-cap 300] [--ours-runs 3]
                            [--skip-python-rhs] [--skip-ours]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
BUILD = HERE / "build"
LOGS = BUILD / "logs"
PY = sys.executable

CHECK_UNTIL = 200.0
DT_OUT = 0.1


def load() -> str:
    return "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def step(name: str, cmd: list[str], timeout: float, cwd: Path = HERE) -> dict:
    """Run one step under a timeout; its stdout/stderr go to build/logs/NAME.*."""
    LOGS.mkdir(parents=True, exist_ok=True)
    la = load()
    print(f"== {name} (load average {la}; timeout {timeout:.0f} s)", flush=True)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc = None
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
    wall = time.perf_counter() - t0
    (LOGS / f"{name}.out").write_text(out)
    (LOGS / f"{name}.err").write_text(err)
    status = "timeout" if rc is None else ("ok" if rc == 0 else f"exit {rc}")
    print(f"   {status} in {wall:.1f} s", flush=True)
    if rc not in (0,):
        tail = "\n".join(err.strip().splitlines()[-8:])
        if tail:
            print("   " + tail.replace("\n", "\n   "), flush=True)
    return {"name": name, "rc": rc, "status": status, "wall_s": wall, "stdout": out,
            "stderr": err, "load_before": la}


def last_json(text: str):
    for line in reversed(text.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return None


def read_samples(path: Path, col: str = "eps_dot"):
    if not path.exists():
        return None
    ts, vs = [], []
    with open(path) as fh:
        for row in csv.DictReader(fh):
            t = float(row["t"])
            if t > CHECK_UNTIL + 1e-9:
                break
            ts.append(t)
            vs.append(float(row[col]))
    return ts, vs


def max_abs_diff(a, b):
    if a is None or b is None:
        return None
    (ta, va), (tb, vb) = a, b
    n = min(len(ta), len(tb))
    if n == 0 or any(abs(ta[i] - tb[i]) > 1e-6 for i in range(n)):
        return None
    return max(abs(va[i] - vb[i]) for i in range(n)), n


# ---------------------------------------------------------------------------------------
# Ours
# ---------------------------------------------------------------------------------------

def build_ours() -> tuple[Path | None, dict]:
    r = step("build-ours", ["cargo", "build", "--release", "-p", "gyro-sim",
                            "--message-format=json-render-diagnostics"], 3600, cwd=REPO)
    exe = None
    for line in r["stdout"].splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if (msg.get("reason") == "compiler-artifact" and msg.get("executable")
                and msg.get("target", {}).get("name") == "gyro-sim"):
            exe = Path(msg["executable"])
    if r["rc"] != 0:
        exe = None
    return exe, r


def derive_ours(runs: int = 3) -> dict:
    """`cargo xtask gen --check` in release, `runs` times: the median of the time it prints
    for the default spec (derived, emitted and compared: all 4 models, both flavours) and
    the full model's op count."""
    times = []
    out: dict = {}
    for i in range(runs):
        r = step(f"derive-ours-{i}", ["cargo", "run", "--release", "--quiet", "-p", "xtask",
                                      "--", "gen", "--check"], 3600, cwd=REPO)
        out["status"] = r["status"]
        m = re.search(r"horizontal-flywheel\.toml →.*?\n\s+in ([0-9.]+) ms", r["stdout"], re.S)
        if m:
            times.append(float(m.group(1)) / 1e3)
        m = re.search(r"full\s+specialised\s+(\d+) ops \(([^)]*)\)", r["stdout"])
        if m:
            out["ops"] = int(m.group(1))
            out["ops_detail"] = m.group(2)
    if times:
        out["derive_s"] = statistics.median(times)
        out["derive_s_all"] = times
    return out


def run_ours(exe: Path, duration: float, runs: int, c_pto: float = 0.0) -> dict:
    res = {"runs": []}
    tag = "" if c_pto == 0.0 else f"-c{c_pto:g}"
    for i in range(runs):
        csv_path = BUILD / f"ours{tag}_{i}.csv"
        cmd = [str(exe), "simulate", "--chirp", "up", "--period-range", "3:15",
               "--pitch-deg", "8", "--duration", repr(duration), "--rtol", "1e-9",
               "--atol", "1e-9", "--dt-out", repr(DT_OUT), "--out", str(csv_path), "--json",
               "--c-pto", repr(c_pto)]
        r = step(f"ours{tag}-{i}", cmd, 900, cwd=REPO)
        js = last_json(r["stdout"]) if r["rc"] == 0 else None
        if js is None:
            res["error"] = r["status"] + ": " + (r["stderr"].strip().splitlines() or [""])[-1]
            break
        res["runs"].append({"wall_time_s": js.get("wall_time_s"), "process_s": r["wall_s"],
                            "load_before": r["load_before"], "json": js})
        if i == 0:
            res["samples"] = read_samples(csv_path)
        if i > 0:
            csv_path.unlink(missing_ok=True)
    if res["runs"]:
        w = [x["wall_time_s"] for x in res["runs"] if x["wall_time_s"] is not None]
        res["wall_time_s"] = statistics.median(w) if w else None
        res["process_s"] = statistics.median(x["process_s"] for x in res["runs"])
    return res


def run_ours_chirp_map(exe: Path, duration: float, runs: int) -> dict:
    """Figs. 10–11's workload on one thread: 13 up-chirps 4°–16° with their analysis,
    timed as the process (chirp-map's JSON has no wall time of its own)."""
    cmd = [str(exe), "chirp-map", "--amplitudes-deg", "4:16:1", "--direction", "up",
           "--duration", repr(duration), "--rtol", "1e-9", "--atol", "1e-9", "--json", "-q"]
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    walls = []
    for i in range(runs):
        LOGS.mkdir(parents=True, exist_ok=True)
        la = load()
        print(f"== ours-chirp-map-{i} (load average {la}; one thread)", flush=True)
        t0 = time.perf_counter()
        p = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=1800, env=env)
        wall = time.perf_counter() - t0
        (LOGS / f"ours-chirp-map-{i}.err").write_text(p.stderr)
        print(f"   exit {p.returncode} in {wall:.1f} s", flush=True)
        if p.returncode != 0:
            return {"error": f"exit {p.returncode}"}
        walls.append(wall)
    return {"process_s": statistics.median(walls), "process_s_all": walls}


# ---------------------------------------------------------------------------------------
# Table
# ---------------------------------------------------------------------------------------

def fmt_s(x):
    if x is None:
        return "n/a"
    if x < 1:
        return f"{x * 1e3:.1f} ms"
    return f"{x:.2f} s"


def fmt_ratio(peer, ours):
    if peer is None or ours is None or ours == 0:
        return "n/a"
    r = peer / ours
    return f"{r:.2f}×" if r < 1 else f"{r:.1f}×"


def fmt_diff(d):
    if d is None:
        return "n/a"
    return f"{d[0]:.2e}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=30000.0)
    ap.add_argument("--simplify-cap", type=float, default=300.0)
    ap.add_argument("--ours-runs", type=int, default=3)
    ap.add_argument("--skip-python-rhs", action="store_true")
    ap.add_argument("--skip-ours", action="store_true")
    args = ap.parse_args(argv)

    BUILD.mkdir(exist_ok=True)
    for old in BUILD.glob("*_samples.csv"):
        old.unlink()
    start_load = load()
    t_start = time.time()
    dur = repr(args.duration)
    res: dict = {"load_start": start_load, "duration_s": args.duration,
                 "machine": {"cpus": os.cpu_count(), "platform": platform.platform(),
                             "python": platform.python_version()}}
    print(f"peer comparison, workload: pitch-only up-chirp 8°, periods 15 s → 3 s over "
          f"{args.duration:g} s; load average at start {start_load}", flush=True)

    # Ours.
    ours = {"derive": {}, "sim": {}}
    if not args.skip_ours:
        exe, b = build_ours()
        ours["build"] = b["status"]
        ours["derive"] = derive_ours()
        if exe is None:
            why = ("has no `gyro-sim` executable yet" if b["rc"] == 0
                   else f"failed ({b['status']})")
            ours["sim"] = {"error": f"no gyro-sim binary: the release build of -p gyro-sim {why}"}
            print("   " + ours["sim"]["error"], flush=True)
        else:
            ours["sim"] = run_ours(exe, args.duration, args.ours_runs)
            if "error" in ours["sim"]:
                print("   ours: " + ours["sim"]["error"], flush=True)
            ours["sim_c4000"] = run_ours(exe, args.duration, args.ours_runs, 4000.0)
            ours["sim_c4000"].pop("samples", None)
            ours["chirp_map"] = run_ours_chirp_map(exe, args.duration, args.ours_runs)
    res["ours"] = {k: v for k, v in ours.items() if k != "sim"}
    res["ours"]["sim"] = {k: v for k, v in ours["sim"].items() if k != "samples"}

    # SymPy derivation (both routes; simplify under a cap) — also writes the cache and C.
    r = step("sympy-derive", [PY, "model_sympy.py", "--route", "both", "--simplify-cap",
                              repr(args.simplify_cap)], 2 * args.simplify_cap + 900)
    res["sympy"] = last_json(r["stdout"]) or {"error": r["status"]}
    res["sympy"]["load_before"] = r["load_before"]

    # CasADi: derivation and CVODES.
    r = step("casadi", [PY, "peer_casadi.py", "--duration", dur,
                        "--samples", str(BUILD / "casadi_samples.csv")], 1800)
    res["casadi"] = last_json(r["stdout"]) or {"error": r["status"]}
    res["casadi"]["load_before"] = r["load_before"]

    # heyoka: our generated model as its expressions; one chirp, then batch mode.
    r = step("heyoka", [PY, "peer_heyoka.py", "--duration", dur,
                        "--samples", str(BUILD / "heyoka_samples.csv")], 1800)
    res["heyoka"] = last_json(r["stdout"]) or {"error": r["status"]}
    res["heyoka"]["load_before"] = r["load_before"]

    # SciPy DOP853, C RHS then Python RHS.
    for kind, limit in (("c", 1800), ("python", 2400)):
        if kind == "python" and args.skip_python_rhs:
            continue
        r = step(f"scipy-{kind}", [PY, "peer_scipy.py", "--rhs", kind, "--duration", dur,
                                   "--samples", str(BUILD / f"scipy_{kind}_samples.csv")], limit)
        res[f"scipy_{kind}"] = last_json(r["stdout"]) or {"error": r["status"]}
        res[f"scipy_{kind}"]["load_before"] = r["load_before"]

    res["load_end"] = load()
    res["total_s"] = time.time() - t_start

    # Accuracy.
    samples = {
        "ours": ours["sim"].get("samples"),
        "scipy_c": read_samples(BUILD / "scipy_c_samples.csv"),
        "scipy_python": read_samples(BUILD / "scipy_python_samples.csv"),
        "casadi": read_samples(BUILD / "casadi_samples.csv"),
        "heyoka": read_samples(BUILD / "heyoka_samples.csv"),
    }
    acc = {}
    for peer in ("scipy_c", "scipy_python", "casadi", "heyoka"):
        acc[peer] = {"vs_ours": max_abs_diff(samples[peer], samples["ours"]),
                     "vs_scipy_c": (max_abs_diff(samples[peer], samples["scipy_c"])
                                    if peer != "scipy_c" else None)}
    res["accuracy"] = acc

    (BUILD / "results.json").write_text(json.dumps(res, indent=1) + "\n")
    print_table(res, args)
    return 0


def heyoka_rows(res: dict, dur: str) -> list[tuple]:
    """heyoka against ours: one chirp at c_PTO 0 and 4,000 (integration only: our JSON's
    wall_time_s, which includes writing the CSV, against propagate_until), and Figs. 10–11
    (ours: the chirp-map process on one thread, with its analysis; heyoka: batch mode)."""
    hy = res.get("heyoka", {})
    cases = {c["c_pto"]: c for c in hy.get("single", {}).get("cases", [])}
    rows = []
    ours = res["ours"].get("sim", {})
    for c, sim in ((0.0, ours), (4000.0, res["ours"].get("sim_c4000", {}))):
        ow, pw = sim.get("wall_time_s"), cases.get(c, {}).get("wall_time_s")
        rows.append((f"simulate {dur}, c_PTO {c:g}: heyoka Taylor (order "
                     f"{hy.get('single', {}).get('order', '?')})", fmt_s(ow),
                     fmt_s(pw) if pw is not None else hy.get("error", "n/a"),
                     fmt_ratio(pw, ow), hy.get("load_before", "")))
    cm = res["ours"].get("chirp_map", {}).get("process_s")
    b = hy.get("batch", {})
    rows.append((f"Figs. 10–11, 13 up-chirps, one thread: heyoka batch ({b.get('lanes', '?')} "
                 "lanes)", f"{fmt_s(cm)} (chirp-map, with analysis)",
                 fmt_s(b.get("wall_time_s")), fmt_ratio(b.get("wall_time_s"), cm), ""))
    return rows


def print_table(res: dict, args) -> None:
    ours = res["ours"]
    sim = ours.get("sim", {})
    ow = sim.get("wall_time_s")
    op = sim.get("process_s")
    nr = len(sim.get("runs", []))
    od = ours.get("derive", {})
    sy = res.get("sympy", {})
    rm = sy.get("routes", {}).get("mechanics", {})
    rl = sy.get("routes", {}).get("lagrange", {})
    ca = res.get("casadi", {})
    sc = res.get("scipy_c", {})
    sp_ = res.get("scipy_python", {})

    def simp(route):
        s = route.get("simplify")
        if not s:
            return None, "n/a"
        if not s.get("finished"):
            return None, f"> {s['cap_s']:.0f} s (cap)"
        return s["simplify_s"], fmt_s(s["simplify_s"])

    ours_sim = (f"{fmt_s(ow)} (median of {nr}; process {fmt_s(op)})" if ow is not None
                else "n/a")
    rows = []
    dur = f"{res['duration_s']:g} s"
    for label, key in (("SciPy DOP853, C RHS (ctypes)", "scipy_c"),
                       ("SciPy DOP853, Python RHS (lambdify)", "scipy_python"),
                       ("CasADi CVODES (SX VM)", "casadi")):
        p = res.get(key, {})
        w = p.get("wall_time_s")
        peer = fmt_s(w) if w is not None else p.get("error", "skipped")
        rows.append((f"simulate {dur}: {label}", ours_sim, peer, fmt_ratio(w, ow),
                     p.get("load_before", "")))
    rows.extend(heyoka_rows(res, dur))
    od_s = od.get("derive_s")
    nd = len(od.get("derive_s_all", []))
    ours_der = (f"{fmt_s(od_s)} (default spec: 4 models × 2 flavours, emitted, median of {nd})"
                if od_s is not None else "n/a")
    rows.append(("derive, SymPy mechanics (unsimplified)", ours_der,
                 fmt_s(rm.get("derive_s")), fmt_ratio(rm.get("derive_s"), od_s),
                 sy.get("load_before", "")))
    rows.append(("derive, SymPy plain Lagrange (unsimplified)", ours_der,
                 fmt_s(rl.get("derive_s")), fmt_ratio(rl.get("derive_s"), od_s), ""))
    for label, route in (("mechanics", rm), ("plain Lagrange", rl)):
        v, text = simp(route)
        rows.append((f"  + sympy.simplify, {label}", ours_der, text,
                     fmt_ratio(None if v is None else v + route.get("derive_s", 0), od_s), ""))
    cd = ca.get("derive_s_median")
    rows.append(("derive, CasADi SX (unsimplified, median of "
                 f"{ca.get('derive_repeats', '?')})", ours_der, fmt_s(cd), fmt_ratio(cd, od_s),
                 ca.get("load_before", "")))
    oo = od.get("ops")
    oc = sy.get("ours", {}).get("count_ops")
    ours_ops = (f"{oo} ({od.get('ops_detail', '')})" if oo is not None else "n/a")
    if oc is not None:
        ours_ops += f"; count_ops {oc}"
    oref = oc if oc is not None else oo  # ratios against SymPy's counter where we have it
    for label, n in (("ops, SymPy mechanics count_ops", rm.get("count_ops")),
                     ("ops, SymPy mechanics after cse", rm.get("count_ops_cse")),
                     ("ops, SymPy mechanics simplified", rm.get("simplify", {}).get("count_ops")),
                     ("ops, SymPy mechanics simplified + cse",
                      rm.get("simplify", {}).get("count_ops_cse")),
                     ("ops, SymPy plain Lagrange count_ops", rl.get("count_ops")),
                     ("ops, SymPy plain Lagrange after cse", rl.get("count_ops_cse")),
                     ("ops, SymPy plain Lagrange simplified + cse",
                      rl.get("simplify", {}).get("count_ops_cse")),
                     ("ops, CasADi n_instructions", ca.get("function", {}).get("n_instructions")),
                     ("ops, CasADi arithmetic instructions",
                      ca.get("function", {}).get("n_arithmetic")),
                     ("ops, CasADi n_instructions after casadi.cse",
                      ca.get("function_cse", {}).get("n_instructions"))):
        rows.append((label, ours_ops, "n/a" if n is None else str(n),
                     fmt_ratio(n, oref), ""))
    acc = res["accuracy"]
    for label, key in (("SciPy C RHS", "scipy_c"), ("SciPy Python RHS", "scipy_python"),
                       ("CasADi CVODES", "casadi"), ("heyoka Taylor", "heyoka")):
        a = acc.get(key, {})
        ref = "" if key == "scipy_c" else f" (vs SciPy C: {fmt_diff(a.get('vs_scipy_c'))})"
        rows.append((f"max |Δε̇| on 0..{CHECK_UNTIL:g} s, {label} vs ours", "—",
                     fmt_diff(a.get("vs_ours")) + ref, "", ""))

    head = ("workload", "ours", "peer", "peer/ours", "load avg before")
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(5)]
    print()
    print(f"Peer comparison — {res['machine']['cpus']} cores, {res['machine']['platform']}; "
          f"load average (1, 5, 15 min) at start {res['load_start']}, at end {res['load_end']}; "
          f"total {res['total_s']:.0f} s")
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |")
    vers = []
    for k, name in (("sympy", "sympy"), ("scipy_c", "scipy"), ("scipy_c", "numpy"),
                    ("casadi", "casadi")):
        v = res.get(k, {}).get(name)
        if v:
            vers.append(f"{name} {v}")
    gcc = res.get("scipy_c", {}).get("gcc")
    if gcc:
        vers.append(gcc)
    vers.append("python " + res["machine"]["python"])
    print("versions: " + ", ".join(vers))
    runs = sim.get("runs") or []
    if runs:
        js = runs[0]["json"]
        print(f"ours: rhs_evaluations {js.get('rhs_evaluations')}, steps accepted "
              f"{js.get('steps_accepted')}, rejected {js.get('steps_rejected')}, rows written "
              f"{js.get('rows_written')} (wall_time_s includes writing the CSV); "
              f"runs: {', '.join(fmt_s(r['wall_time_s']) for r in runs)}")
    for k in ("scipy_c", "scipy_python"):
        p = res.get(k, {})
        if "nfev" in p:
            print(f"{k}: nfev {p['nfev']}")
    if "cvodes_stats" in ca:
        print(f"casadi cvodes: {ca['cvodes_stats']}")
    if ours.get("sim", {}).get("error"):
        print("ours: " + ours["sim"]["error"])
    if ours.get("derive", {}).get("status") not in (None, "ok"):
        print(f"ours derive (cargo xtask gen --check): {ours['derive']['status']} "
              "(e.g. the generated files are stale; the timing is still read)")
    print(f"details: {BUILD / 'results.json'}; logs: {LOGS}")


if __name__ == "__main__":
    sys.exit(main())
