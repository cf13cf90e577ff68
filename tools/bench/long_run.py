#!/usr/bin/python3
"""Benchmark: memory over a long run, 600 s simulated against 60 s.

    tools/bench/long_run.py [--kron build/bin/kron] [--buses 100000] [--long 600] [--short 60]

`kron generate feeder` (30 % droop inverters, loads elsewhere, as tools/bench/feeders.py),
then primary droop with a load step every 15 s (every load ×1.05, then back), so that the
integrator never rests, for the short and the long horizon; each run records one bus
every 0.1 s. Prints steps, events, wall time and peak memory (RSS) of both, and the ratio
of the peaks: a run's memory must not grow with its length (nothing kept per step beyond
the rows written to disk). Figures go to docs/performance.md by hand, with this command.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

from feeders import DROOP


def scenario(t_end, period=15.0):
    s = DROOP
    k, t = 0, period
    while t < t_end:
        s += f'\n[[event]]\nt = {t}\nselect = "loaded"\nparam = "P_star"\nscale = {1.05 if k % 2 == 0 else 1 / 1.05}\n'
        k, t = k + 1, t + period
    s += f'\n[solver]\nt_end = {t_end}\ninit = "steady"\n\n[record]\ninterval = 0.1\nbuses = ["1"]\n'
    return s, k


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(here, "..", "..", "build", "bin", "kron"))
    ap.add_argument("--buses", type=int, default=100000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--short", type=float, default=60.0)
    ap.add_argument("--long", type=float, default=600.0)
    ap.add_argument("--period", type=float, default=15.0, help="seconds between load steps")
    args = ap.parse_args()
    peaks = []
    print(f"{'t_end s':>8} {'events':>7} {'steps':>7} {'wall s':>8} {'peak MB':>8}")
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([args.kron, "generate", "feeder", "--buses", str(args.buses), "--seed",
                        str(args.seed), "--out", os.path.join(d, "feeder.json")], check=True,
                       stdout=subprocess.DEVNULL)
        for t_end in (args.short, args.long):
            text, events = scenario(t_end, args.period)
            path = os.path.join(d, f"s{int(t_end)}.toml")
            with open(path, "w") as f:
                f.write(text)
            t0 = time.perf_counter()
            r = subprocess.run([args.kron, "simulate", path, "--out", os.path.join(d, "out"), "--quiet"])
            wall = time.perf_counter() - t0
            if r.returncode != 0:
                sys.exit(f"kron simulate failed for t_end = {t_end}")
            with open(os.path.join(d, "out", "summary.json")) as f:
                s = json.load(f)["solver"]
            peaks.append(s["peak_rss_mb"])
            print(f"{t_end:>8.0f} {events:>7} {s['steps']:>7} {wall:>8.2f} {s['peak_rss_mb']:>8.1f}",
                  flush=True)
    print(f"peak RSS, long / short: {peaks[1] / peaks[0]:.3f}")


if __name__ == "__main__":
    main()
