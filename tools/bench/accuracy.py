#!/usr/bin/python3
"""Accuracy of the feeder benchmark against a tight reference run.

    tools/bench/accuracy.py [--kron build/bin/kron ...] [--sizes 10000,100000] [--dapi]
                            [--rtol 1e-6] [--ref-rtol 1e-10]

Per size: the scenario of feeders.py (a 10 % load step at 1 s, 10 s, the issue's 1000
recorded buses every 0.5 s) run once at rtol --ref-rtol (atol 100 times smaller) by the
first binary, the reference, then at rtol --rtol (atol 1e-8) by every binary given
(--kron, repeated: for example the build of an older commit). Prints, per binary, the
largest deviation from the reference over every recorded row of the frequencies (omega)
and the injections (P_e), the steps taken and which LU factored. A faster solver path
must not be less accurate: its deviations stay those of the integration's error control.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from feeders import DAPI, scenario_text  # noqa: E402  (the same study as the feeder benchmark)


def run(kron, d, name, text):
    path = os.path.join(d, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(d, name)
    subprocess.run([kron, "simulate", path, "--out", out, "--quiet"], check=True)
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    with open(os.path.join(out, "summary.json")) as f:
        solver = json.load(f)["solver"]
    return rows[0], [[float(x) for x in r] for r in rows[1:]], solver


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", action="append",
                    help="a kron binary (repeat to compare; the first runs the reference)")
    ap.add_argument("--sizes", default="10000,100000")
    ap.add_argument("--dapi", action="store_true")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--ref-rtol", type=float, default=1e-10)
    args = ap.parse_args()
    binaries = args.kron or [os.path.join(HERE, "..", "..", "build", "bin", "kron")]
    dapi = DAPI.format(k=1.0, w=5.0, channel="") if args.dapi else ""
    print(f"{'buses':>9} {'binary':<40} {'max |d omega|':>14} {'max |d P_e|':>12} {'steps':>6} {'LU':>5}")
    for n in [int(s) for s in args.sizes.split(",")]:
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([binaries[0], "generate", "feeder", "--buses", str(n), "--seed", "1",
                            "--out", os.path.join(d, "feeder.json")], check=True,
                           stdout=subprocess.DEVNULL)
            head, ref, _ = run(binaries[0], d, "reference",
                               scenario_text(n, dapi, rtol=args.ref_rtol, atol=args.ref_rtol / 100))
            for k, kron in enumerate(binaries):
                h, rows, s = run(kron, d, f"run{k}", scenario_text(n, dapi, rtol=args.rtol, atol=1e-8))
                if h != head or len(rows) != len(ref):
                    sys.exit(f"{kron}: not the reference's rows")
                dev = {"omega": 0.0, "P_e": 0.0}
                for a, b in zip(rows, ref):
                    for c in range(1, len(head)):
                        q = head[c].split(":")[0]
                        if q in dev:
                            dev[q] = max(dev[q], abs(a[c] - b[c]))
                print(f"{n:>9} {kron[-40:]:<40} {dev['omega']:>14.3e} {dev['P_e']:>12.3e} "
                      f"{s['steps']:>6} {s.get('linear_solver', 'klu'):>5}", flush=True)


if __name__ == "__main__":
    main()
