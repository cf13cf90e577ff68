#!/usr/bin/python3
"""Benchmark: primary droop on generated feeders of 10^3 ... 10^6 buses.

    tools/bench/feeders.py [--kron build/bin/kron] [--sizes 1000,10000,100000,1000000]
                           [--dapi [--k 1] [--w 5] [--period T] [--delay TAU]]
                           [--ordering auto|tree|amd] [--linear-solver auto|klu]
                           [--t-end 10] [--steps] [--threads 1] [--phases] [--idle S]

Per size: `kron generate feeder` (30 % of buses are droop inverters, loads elsewhere),
then `kron simulate` of 10 s from the synchronized state with a 10 % step of every load
at t = 1 s, rtol 1e-6, atol 1e-8, 1000 buses recorded every 0.5 s. Prints the wall time
of the whole command (run s: reading the network and binding the study included) and of
the simulation (solve s),
split into the steady-state solve and feasibility checks, the setup (pattern, KLU
analysis, IDA) and the integration proper; steps, Newton iterations, Jacobian
evaluations, integration time per step per 1000 buses, the entries of KLU's factors per
unknown (the Jacobian's own, with the diagonal once more, are the fill-free minimum) and
peak memory (RSS). With --phases, a second line per size splits the integration into
the time in the residual, the Jacobian, the LU's factorizations and solves (per call in
ms) and the rest, IDA's own vector operations and norms.

On a virtual machine the first touch of a page can cost far more than its reuse (on the
project's machine 1.45 ms per MB against 0.05, docs/performance.md), and memory another
process freed a few seconds before is reused cheaply: --idle S waits S seconds before
each run, so that every run starts alike, as after a pause (20 s is enough there).
Figures go to docs/performance.md by hand, with the command line that produced them.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

# The generated feeder under proportional droop (Theorem 3.3); tertiary.py uses it too.
DROOP = """format = "kron-scenario/1"
name = "bench"
network = "feeder.json"

[[node]]
model = "kron.inverter.droop"
select = "sources"
rating = "rating"
D = "rating / 3.7699111843"
P_star = "0.6 * rating"

[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
"""

SCENARIO = DROOP + """
[[event]]
t = 1.0
select = "loaded"
param = "P_star"
scale = 1.1

{dapi}
[solver]
t_end = {t_end}
ordering = "{ordering}"
{linear_solver}{threads}rtol = {rtol}
atol = {atol}
init = "steady"

[record]
interval = {interval}
buses = [{buses}]
steps = {steps}
"""


DAPI = """
[[layer]]
name = "comm"
select = "sources"
graph = "ring"
model = "kron.link.consensus"
w = {w}
{channel}
[[node]]
layer = "comm"
model = "kron.secondary.dapi"
select = "sources"
k = {k}
D = "rating / 3.7699111843"
"""


def scenario_text(n, dapi="", t_end=10.0, ordering="auto", linear_solver="auto", steps=False,
                  rtol=1e-6, atol=1e-8, record=1000, interval=0.5, threads=1):
    """The benchmark's scenario on the generated n-bus feeder (bus ids 1 ... n): `record`
    buses spread evenly over the ids recorded every `interval` s (the issue's shape:
    about 1000 buses every 0.5 s)."""
    ids = sorted({1 + k * n // record for k in range(min(record, n))})
    # The default goes unsaid, so that the builds of older commits read the scenario too.
    lu = "" if linear_solver == "auto" else f'linear_solver = "{linear_solver}"\n'
    th = "" if threads == 1 else f"threads = {threads}\n"
    return SCENARIO.format(dapi=dapi, t_end=t_end, ordering=ordering, linear_solver=lu,
                           threads=th,
                           steps="true" if steps else "false", rtol=rtol, atol=atol,
                           interval=interval, buses=", ".join(f'"{i}"' for i in ids))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(here, "..", "..", "build", "bin", "kron"))
    ap.add_argument("--sizes", default="1000,10000,100000,1000000")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--dapi", action="store_true",
                    help="add DAPI secondary control over a ring of the inverters in feeder order")
    ap.add_argument("--k", type=float, default=1.0,
                    help="DAPI's integral gain k_i: the frequency is restored as exp(-t/k)")
    ap.add_argument("--w", type=float, default=5.0, help="DAPI's link weight w_ij")
    ap.add_argument("--period", type=float, default=0.0,
                    help="DAPI's links sampled every PERIOD s (zero-order hold); 0: continuous")
    ap.add_argument("--delay", type=float, default=0.0, help="DAPI's links delayed by DELAY s")
    ap.add_argument("--ordering", default="auto", choices=["auto", "tree", "amd"],
                    help="KLU's elimination order ([solver] ordering)")
    ap.add_argument("--linear-solver", default="auto", choices=["auto", "klu"],
                    help="the Newton matrix's LU ([solver] linear_solver)")
    ap.add_argument("--steps", action="store_true",
                    help="keep each run's steps.csv (every step's t, h, order and worst variable) "
                         "as steps-N.csv or steps-N-dapi.csv in this folder")
    ap.add_argument("--threads", type=int, default=1,
                    help="[solver] threads: threads for IDA's vector operations")
    ap.add_argument("--t-end", type=float, default=10.0,
                    help="stop earlier to see where the steps go (the load step is at 1 s)")
    ap.add_argument("--phases", action="store_true",
                    help="a second line per size: the integration's residual, Jacobian, "
                         "factorizations, solves and the rest")
    ap.add_argument("--idle", type=float, default=0.0,
                    help="wait this many seconds before each run (the same memory state for all)")
    args = ap.parse_args()
    print(f"{'buses':>9} {'gen s':>7} {'run s':>7} {'solve s':>8} {'steady s':>9} {'setup s':>8} "
          f"{'ida s':>7} {'steps':>6} {'newton':>7} {'jac':>5} {'ida us/step/kbus':>17} "
          f"{'LU/unknown':>11} {'min':>5} {'peak MB':>8}")
    for n in [int(s) for s in args.sizes.split(",")]:
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            subprocess.run([args.kron, "generate", "feeder", "--buses", str(n), "--seed", str(args.seed),
                            "--out", os.path.join(d, "feeder.json")], check=True, stdout=subprocess.DEVNULL)
            t_gen = time.perf_counter() - t0
            with open(os.path.join(d, "s.toml"), "w") as f:
                channel = (f"period = {args.period}\n" if args.period > 0 else "") + (
                    f"delay = {args.delay}\n" if args.delay > 0 else "")
                dapi = DAPI.format(k=args.k, w=args.w, channel=channel) if args.dapi else ""
                f.write(scenario_text(n, dapi, t_end=args.t_end, ordering=args.ordering,
                                      linear_solver=args.linear_solver, steps=args.steps,
                                      threads=args.threads))
            time.sleep(args.idle)
            t0 = time.perf_counter()
            r = subprocess.run([args.kron, "simulate", os.path.join(d, "s.toml"), "--out", os.path.join(d, "out"),
                                "--quiet"])
            t_run = time.perf_counter() - t0
            if r.returncode != 0:
                sys.exit(f"kron simulate failed for {n} buses")
            if args.steps:
                shutil.copy(os.path.join(d, "out", "steps.csv"),
                            f"steps-{n}{'-dapi' if args.dapi else ''}.csv")
            with open(os.path.join(d, "out", "summary.json")) as f:
                s = json.load(f)["solver"]
            ida = s["wall_s"] - s["steady_s"] - s["setup_s"]
            per = 1e6 * ida / max(1, s["steps"]) / (n / 1000)
            lu = s["factor_nonzeros"] / s["unknowns"]
            lu_min = (s["jacobian_nonzeros"] + s["unknowns"]) / s["unknowns"]
            print(f"{n:>9} {t_gen:>7.2f} {t_run:>7.2f} {s['wall_s']:>8.3f} {s['steady_s']:>9.3f} "
                  f"{s['setup_s']:>8.3f} {ida:>7.3f} {s['steps']:>6} {s['newton_iters']:>7} "
                  f"{s['jacobian_evals']:>5} {per:>17.1f} {lu:>11.2f} {lu_min:>5.2f} {s['peak_rss_mb']:>8.1f}",
                  flush=True)
            if args.phases:
                parts = [("residual", s["residual_s"], s["residual_evals"]),
                         ("jacobian", s["jacobian_s"], s["jacobian_evals"]),
                         ("factor", s["factor_s"], s["jacobian_evals"]),
                         ("solve", s["solve_s"], s["newton_iters"])]
                rest = ida - sum(p[1] for p in parts)
                print(" " * 10 + "  ".join(f"{name} {t:.3f} s ({1e3 * t / max(1, calls):.2f} ms)"
                                           for name, t, calls in parts) + f"  rest {rest:.3f} s",
                      flush=True)


if __name__ == "__main__":
    main()
