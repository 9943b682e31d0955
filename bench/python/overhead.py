"""What gyro.simulate adds to the Rust run it wraps, for a 300 s run.

    python bench/python/overhead.py [--reps 30] [--duration 300]

Each call's wall time in Python (perf_counter around ``gyro.simulate``) against the
run's own ``wall_time_s`` (measured in Rust, from the first step to the last sample
kept): the difference, taken call by call, is everything the binding does — building
the argument vector, the command line's parser and checks, the spec, the SIGINT handler
put in place and back, the numpy arrays and the summary's JSON. Medians over ``--reps``
calls after two warm-up calls (the first imports numpy's C API); the same run, 8° pitch
at T = 5 s, c_PTO = 4000, a sample every 0.01 s (30,001 rows of 8 columns).

For scale, the same run as a process, ``gyro-sim simulate … --out /dev/null --json``
(whose ``wall_time_s`` includes formatting the CSV), is timed with ``--cli PATH``.
"""

import argparse
import json
import statistics
import subprocess
import time

import gyro


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=30)
    ap.add_argument("--duration", type=float, default=300.0)
    ap.add_argument("--cli", help="a gyro-sim binary to time the same run as a process")
    a = ap.parse_args()
    kw = dict(pitch_deg=8, period=5, c_pto=4000, duration=a.duration, dt_out=0.01)
    for _ in range(2):
        gyro.simulate(**kw)
    total, inner, extra = [], [], []
    run = None
    for _ in range(a.reps):
        run = None  # the previous run's arrays freed outside the timing
        t0 = time.perf_counter()
        run = gyro.simulate(**kw)
        t = time.perf_counter() - t0
        total.append(t)
        inner.append(run.summary["wall_time_s"])
        # Per call, so that a busy machine slowing some calls does not blur the difference.
        extra.append(t - run.summary["wall_time_s"])
    t, r, x = statistics.median(total), statistics.median(inner), statistics.median(extra)
    q = statistics.quantiles(extra, n=10)
    print(f"gyro.simulate, {a.duration:g} s run, {len(run)} samples × {len(run.columns)} columns, median of {a.reps}:")
    print(f"  Python call     {t * 1e3:8.3f} ms")
    print(f"  Rust run        {r * 1e3:8.3f} ms  (summary wall_time_s)")
    print(f"  overhead        {x * 1e3:8.3f} ms = {100 * x / r:.1f} % of the run  (per call; deciles 1–9: {q[0] * 1e3:.3f}–{q[-1] * 1e3:.3f} ms)")
    if a.cli:
        args = [a.cli, "simulate", "--pitch-deg", "8", "--period", "5", "--c-pto", "4000",
                "--duration", str(a.duration), "--out", "/dev/null", "--json"]
        procs, inner = [], []
        for _ in range(max(5, a.reps // 3)):
            t0 = time.perf_counter()
            p = subprocess.run(args, capture_output=True, text=True, check=True)
            procs.append(time.perf_counter() - t0)
            inner.append(json.loads(p.stdout)["wall_time_s"])
        print(f"  gyro-sim process {statistics.median(procs) * 1e3:7.2f} ms  (its run and CSV: {statistics.median(inner) * 1e3:.2f} ms)")


if __name__ == "__main__":
    main()
