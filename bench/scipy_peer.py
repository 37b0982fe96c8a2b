#!/usr/bin/env python3
"""scipy peer of the ODE benchmark (docs/performance.md).

One Eq. 12 trajectory to v = 0 for the paper's fit (F = 4.07, H = 1.66, Z1 = 0.4, scaled units)
at Fr 1, 3, 10, by scipy.integrate.solve_ivp(method="DOP853", rtol=1e-10, atol=1e-13) with a
terminal event v = 0 (the kink at Z1 is left to the min() in the right-hand side, as in the plain
Odeint peer). Prints us/trajectory (median of 7 repetitions) and the depth error against the
closed form (Lambert W0 in regime I, paper Eq. 4 in regime II). Times are CPU time of
this thread (time.thread_time), like the CPU column of the C++ benchmarks.

    python3 bench/scipy_peer.py [--json OURS.json]

With --json (Google Benchmark output of `regolith_bench --benchmark_out=OURS.json
--benchmark_out_format=json`, which must include BM_trajectory_ours), it also prints the ratio
scipy time / our time for each case (CPU time of the median repetition when the file holds
repetitions).
"""

import argparse
import json
import math
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.special import lambertw

F, H, Z1 = 4.07, 1.66, 0.4
RTOL, ATOL = 1e-10, 1e-13
FROUDES = (1, 3, 10)


def rhs(_t, x):
    z, v = x
    return (v, 1.0 - F * min(z / Z1, 1.0) - H * v * v)


def stop(_t, x):
    return x[1]


stop.terminal = True
stop.direction = -1


def trajectory(fr):
    sol = solve_ivp(rhs, (0.0, 1e3), (0.0, float(fr)), method="DOP853", rtol=RTOL, atol=ATOL,
                    events=stop)
    if sol.status != 1:
        raise RuntimeError(f"Fr {fr}: no v = 0 event ({sol.message})")
    return sol.y_events[0][0][0], sol.nfev


def depth_closed(fr):
    """z_stop / D (MODEL-NOTES "Closed forms"); benign here (H = 1.66, no cancellation)."""
    k = F / Z1
    x1 = 2.0 * H * Z1
    u1 = fr * fr * math.exp(-x1) + (1 - math.exp(-x1)) / H - k * (math.exp(-x1) - 1 + x1) / (2 * H * H)
    if u1 > 0.0:
        return Z1 + math.log1p(H * u1 / (F - 1.0)) / (2.0 * H)
    beta = 2.0 * H
    q = 1.0 / k + 1.0 / (2.0 * H)          # Q / k with Q = m g + c, scaled
    p = (H * fr * fr - 1.0 - k / (2.0 * H)) / k
    return q + lambertw(beta * p * math.exp(-beta * q), 0).real / beta


def time_us(fr, reps=7):
    n = 1
    while True:
        t0 = time.thread_time()
        for _ in range(n):
            trajectory(fr)
        if time.thread_time() - t0 > 0.2:
            break
        n *= 2
    samples = []
    for _ in range(reps):
        t0 = time.thread_time()
        for _ in range(n):
            trajectory(fr)
        samples.append((time.thread_time() - t0) / n * 1e6)
    return statistics.median(samples)


def ours_from_json(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        if not name.startswith("BM_trajectory_ours/"):
            continue
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        fr = int(name.split("/")[1])
        unit = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        if b.get("run_type") == "aggregate" or fr not in out:
            out[fr] = b["cpu_time"] * unit
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", help="Google Benchmark JSON with BM_trajectory_ours")
    args = ap.parse_args()
    ours = ours_from_json(args.json) if args.json else {}
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, scipy {scipy.__version__}")
    print(f"solve_ivp DOP853 rtol={RTOL:g} atol={ATOL:g}, terminal event v = 0")
    head = f"{'Fr':>4} {'us/trajectory':>14} {'nfev':>6} {'depth_rel_err':>14}"
    if ours:
        head += f" {'ours_us':>9} {'ratio':>8}"
    print(head)
    for fr in FROUDES:
        z, nfev = trajectory(fr)
        ref = depth_closed(fr)
        t = time_us(fr)
        line = f"{fr:>4} {t:>14.1f} {nfev:>6} {abs(z - ref) / ref:>14.2e}"
        if fr in ours:
            line += f" {ours[fr]:>9.2f} {t / ours[fr]:>8.0f}"
        print(line)


if __name__ == "__main__":
    main()
