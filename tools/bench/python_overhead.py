#!/usr/bin/python3
"""Benchmark: the Python module against the kron command, on IEEE 37 and a generated feeder.

    tools/bench/python_overhead.py [--kron build/bin/kron] [--buses 100000] [--repeat 5]

For the IEEE 37 primary study and the primary benchmark of feeders.py (a 10 % load step
at 1 s, 10 s) on a generated feeder, the median over --repeat alternating runs of:
  - cli s: the whole `kron simulate --quiet` command (reading, binding, simulating,
    writing timeseries.csv and summary.json);
  - python s: kron.Study(path).simulate() in a running interpreter (reading, binding,
    simulating, the rows as numpy arrays and the summary as a dict);
  - again s: a second study.simulate() of the same bound study;
and, once: the interpreter's `import kron` (with numpy), and kron.Network(buses=...,
lines=...) of the generated feeder from numpy arrays. Figures go to docs/performance.md
by hand, with the command line that produced them.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from feeders import scenario_text  # noqa: E402  (the same study as the feeder benchmark)


def timed(f):
    t0 = time.perf_counter()
    value = f()
    return time.perf_counter() - t0, value


def compare(kron, kron_bin, scenario, repeat, out):
    cli, py, again = [], [], []
    for _ in range(repeat):
        t, r = timed(lambda: subprocess.run([kron_bin, "simulate", scenario, "--out", out, "--quiet"]))
        if r.returncode != 0:
            sys.exit(f"kron simulate {scenario} failed")
        cli.append(t)
        t, study = timed(lambda: kron.Study(scenario))
        t_run, _ = timed(study.simulate)
        py.append(t + t_run)
        again.append(timed(study.simulate)[0])
    return statistics.median(cli), statistics.median(py), statistics.median(again)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(HERE, "..", "..", "build", "bin", "kron"))
    ap.add_argument("--buses", type=int, default=100000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    t0 = time.perf_counter()
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(args.kron)), "..", "python"))
    import numpy as np
    import kron
    t_import = time.perf_counter() - t0
    print(f"import kron (with numpy): {t_import:.3f} s")
    print(f"{'study':>22} {'cli s':>8} {'python s':>9} {'ratio':>6} {'again s':>8}")
    with tempfile.TemporaryDirectory() as d:
        ieee37 = os.path.join(HERE, "..", "..", "networks", "ieee37", "primary.toml")
        cli, py, again = compare(kron, args.kron, ieee37, args.repeat, os.path.join(d, "out"))
        print(f"{'IEEE 37 primary':>22} {cli:>8.3f} {py:>9.3f} {py / cli:>6.2f} {again:>8.3f}")
        feeder = os.path.join(d, "feeder.json")
        subprocess.run([args.kron, "generate", "feeder", "--buses", str(args.buses), "--out", feeder],
                       check=True, stdout=subprocess.DEVNULL)
        scenario = os.path.join(d, "s.toml")
        with open(scenario, "w") as f:
            f.write(scenario_text(args.buses))
        cli, py, again = compare(kron, args.kron, scenario, args.repeat, os.path.join(d, "out"))
        print(f"{f'{args.buses}-bus feeder':>22} {cli:>8.3f} {py:>9.3f} {py / cli:>6.2f} {again:>8.3f}")
        # The same feeder's network from numpy arrays.
        net = kron.Network.read(feeder)
        buses, lines = net.buses, net.lines
        columns = {"id": np.array(buses["id"]), "p_load": buses["p_load"], "q_load": buses["q_load"],
                   "rating": buses["rating"]}
        line_columns = {"from": np.array(lines["from"]), "to": np.array(lines["to"]), "r": lines["r"],
                        "x": lines["x"]}
        t, _ = timed(lambda: kron.Network(buses=columns, lines=line_columns))
        print(f"kron.Network from numpy arrays, {args.buses} buses: {t:.3f} s")


if __name__ == "__main__":
    main()
