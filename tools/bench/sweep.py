#!/usr/bin/python3
"""Benchmark: kron sweep on networks/ieee37/sweep.toml (432 DAPI cases).

    tools/bench/sweep.py [--kron build/bin/kron] [--repeat 3] [--sweep FILE]

The median over --repeat runs of:
  - 1 job: the sweep's wall time (sweep.json wall_s: from the first case to the table
    written), per case, and the per-case overhead against the integration itself: the
    cases' mean wall minus their mean Simulate time (the table's simulate_s, the same call
    a lone run makes), over that Simulate time;
  - 2 jobs, and 2 MPI ranks (mpirun --oversubscribe -n 2, when kron has MPI): the wall
    time and the throughput against 1 job;
and the whole `kron sweep --case K` process of 10 cases alone (start, plugins, binding,
the run, its files): what one process per case costs. Figures go to docs/performance.md
by hand, with this command.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def run(cmd, env=None):
    subprocess.run(cmd, check=True, capture_output=True, env=env)


def sweep(kron, path, out, extra=(), mpi=False):
    cmd = [kron, "sweep", path, "--out", out, "--quiet", *extra]
    env = None
    if mpi:
        cmd = ["mpirun", "--oversubscribe", "-n", "2"] + cmd
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    run(cmd, env)
    with open(os.path.join(out, "sweep.json")) as f:
        meta = json.load(f)
    with open(os.path.join(out, "cases.csv")) as f:
        rows = list(csv.DictReader(f))
    return meta, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kron", default=os.path.join(ROOT, "build", "bin", "kron"))
    ap.add_argument("--sweep", default=os.path.join(ROOT, "networks", "ieee37", "sweep.toml"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        meta, _ = sweep(a.kron, a.sweep, os.path.join(tmp, "probe"))
        n = meta["cases"]
        modes = [("1 job", [], False), ("2 jobs", ["--jobs", "2"], False)]
        if meta["mpi_built_in"]:
            modes.append(("2 MPI ranks", [], True))
        walls = {m: [] for m, _, _ in modes}
        overhead = []
        for r in range(a.repeat):
            for name, extra, mpi in modes:
                meta, rows = sweep(a.kron, a.sweep, os.path.join(tmp, f"{r}-{len(walls[name])}"),
                                   extra, mpi)
                walls[name].append(meta["wall_s"])
                if name == "1 job":
                    sim = statistics.mean(float(x["simulate_s"]) for x in rows)
                    overhead.append((meta["wall_s"] / n - sim) / sim)
        lone = []
        for k in range(0, n, max(1, n // 10))[:10]:
            t0 = time.perf_counter()
            run([a.kron, "sweep", a.sweep, "--case", str(k), "--out", os.path.join(tmp, f"c{k}")])
            lone.append(time.perf_counter() - t0)
    one = statistics.median(walls["1 job"])
    print(f"{os.path.relpath(a.sweep, ROOT)}: {n} cases, median of {a.repeat}")
    print(f"{'mode':<12} {'wall s':>8} {'ms/case':>8} {'vs 1 job':>9}")
    for name, _, _ in modes:
        w = statistics.median(walls[name])
        print(f"{name:<12} {w:8.3f} {1e3 * w / n:8.2f} {one / w:8.2f}x")
    print(f"per-case overhead over the integration (1 job): {100 * statistics.median(overhead):.1f} %")
    print(f"one process per case (kron sweep --case, 10 cases): {1e3 * statistics.mean(lone):.1f} ms each")


if __name__ == "__main__":
    main()
