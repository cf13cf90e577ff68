#!/usr/bin/python3
"""Benchmark: economic dispatch and small-signal analysis on generated feeders.

    tools/bench/tertiary.py [--kron build/bin/kron] [--sizes 1000,10000,100000]

Per size: `kron generate feeder` (30 % of buses are droop inverters), costs
alpha_i = 1 / rating_i, then the wall time and peak memory (RSS) of
`kron dispatch --problem dc` (the QP (31)), `kron dispatch --problem ac` (the NLP (9)),
both with Ipopt, and of `kron analyze` (steady state, loading margin, and the
eigenvalues: all of them up to 3000 differential variables, the 8 rightmost by
shift-invert Arnoldi beyond). Prints Ipopt's iterations and the spread of the marginal
costs (equal at the optimum). Figures go to docs/performance.md by hand, with the
command line that produced them.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

from feeders import DROOP

SCENARIO = DROOP + """
[dispatch]
alpha = "1 / rating"
"""


def run(cmd):
    """Wall seconds, peak RSS of this child in MB (from wait4), stdout."""
    t0 = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out:
        p = subprocess.Popen(cmd, stdout=out)
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed")
        out.seek(0)
        return wall, usage.ru_maxrss / 1024, out.read()


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(here, "..", "..", "build", "bin", "kron"))
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    print(f"{'buses':>8} {'problem':>8} {'wall s':>7} {'iters':>6} {'mc spread':>10} {'peak MB':>8}")
    for n in [int(s) for s in args.sizes.split(",")]:
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([args.kron, "generate", "feeder", "--buses", str(n), "--seed", str(args.seed),
                            "--out", os.path.join(d, "feeder.json")], check=True, stdout=subprocess.DEVNULL)
            scenario = os.path.join(d, "s.toml")
            with open(scenario, "w") as f:
                f.write(SCENARIO)
            for problem in ("dc", "ac"):
                wall, peak, out = run([args.kron, "dispatch", scenario, "--problem", problem, "--json"])
                r = json.loads(out)[problem]
                spread = r["marginal_cost_max"] - r["marginal_cost_min"]
                print(f"{n:>8} {problem:>8} {wall:>7.2f} {r['iterations']:>6} {spread:>10.1e} {peak:>8.1f}",
                      flush=True)
            wall, peak, out = run([args.kron, "analyze", scenario, "--json"])
            a = json.loads(out)
            kind = "all" if a.get("eigenvalues_complete", True) else "rightmost"
            print(f"{n:>8} {'analyze':>8} {wall:>7.2f} {kind:>6} {a['eigenvalues_rightmost'][0][0]:>10.3g} "
                  f"{peak:>8.1f}", flush=True)


if __name__ == "__main__":
    main()
