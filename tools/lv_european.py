#!/usr/bin/python3
"""The IEEE European LV feeder islanded for one hour on its own load shapes.

    tools/lv_european.py [--kron build/bin/kron] [--out docs/images]

Runs networks/lv-european/primary.toml (primary droop) and droop_dapi.toml (with DAPI)
and draws into OUT/lv-european.png: the feeder's total load, the six units' frequency
under each control (with the closed form ω(t) = Σ P*(t) / Σ D of eq. 6 under primary
droop), and under DAPI the units' outputs per rating, (P*_i − D_i (ω_i + z_i)) / P̄_i.
Prints the figures docs/case-study-lv-european.md quotes.
"""
import argparse
import csv
import json
import os
import subprocess
import tempfile
import time
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
LV = os.path.join(HERE, "..", "networks", "lv-european")


def run(kron, scenario, out):
    t0 = time.perf_counter()
    subprocess.run([kron, "simulate", scenario, "--out", out, "--quiet"], check=True,
                   stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    cols = {name: [r[k] for r in data] for k, name in enumerate(head)}
    return cols, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(HERE, "..", "build", "bin", "kron"))
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs", "images"))
    args = ap.parse_args()
    with open(os.path.join(LV, "droop_dapi.toml"), "rb") as f:
        sc = tomllib.load(f)
    unit = sc["node"][0]
    buses = unit["select"]
    rating, d, p_star = unit["rating"], unit["D"], unit["P_star"]
    offset = sc["profile"][0]["offset"]
    with tempfile.TemporaryDirectory() as tmp:
        net_json = os.path.join(tmp, "lv.json")
        subprocess.run([args.kron, "network", "import", os.path.join(LV, sc["network"]), "--out",
                        net_json], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        with open(net_json) as f:
            net = json.load(f)
        primary, wall_p = run(args.kron, os.path.join(LV, "primary.toml"), os.path.join(tmp, "p"))
        dapi, wall_d = run(args.kron, os.path.join(LV, "droop_dapi.toml"), os.path.join(tmp, "d"))
    t = primary["t"]
    shapes = {s["name"]: s for s in net["load_shapes"]}

    def mult(s, tau):  # linear between samples, repeating: folded into [t_0, t_0 + period)
        ts, ms = s["t"], s["mult"]
        tau = ts[0] + (tau - ts[0]) % s["period"]
        for k in range(len(ts) - 1):
            if ts[k] <= tau <= ts[k + 1]:
                return ms[k] + (ms[k + 1] - ms[k]) * (tau - ts[k]) / (ts[k + 1] - ts[k])
        w = (tau - ts[-1]) / (ts[0] + s["period"] - ts[-1])
        return ms[-1] + (ms[0] - ms[-1]) * w

    load = [sum(b["p_load"] * mult(shapes[b["load_shape"]], x + offset)
                for b in net["buses"] if "load_shape" in b) for x in t]
    sum_d = sum(d.values())
    closed = [(sum(p_star.values()) - p) / sum_d for p in load]
    worst = max(abs(primary[f"omega:{b}"][k] - closed[k]) for b in buses for k in range(len(t)))
    print(f"load {1000 * min(load):.1f} to {1000 * max(load):.1f} kW")
    print(f"primary: ω from {min(closed):.4f} to {max(closed):.4f} rad/s, "
          f"largest |ω_i − Σ P*/Σ D| = {worst:.2e} rad/s, wall {wall_p:.2f} s")
    om_d = max(abs(dapi[f"omega:{b}"][k]) for b in buses for k in range(len(t)))
    share = {b: [(p_star[b] - d[b] * (dapi[f"omega:{b}"][k] + dapi[f"z:{b}"][k])) / rating[b]
                 for k in range(len(t))] for b in buses}
    spread = max(max(share[b][k] for b in buses) - min(share[b][k] for b in buses)
                 for k in range(len(t)))
    print(f"DAPI: largest |ω| = {om_d:.2e} rad/s, largest spread of P_i/P̄_i = {spread:.1e}, "
          f"wall {wall_d:.2f} s")

    minutes = [x / 60 for x in t]
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    ax[0].plot(minutes, [1000 * p for p in load], color="k")
    ax[0].set_ylabel("total load [kW]")
    ax[0].set_title("IEEE European LV feeder, islanded, 08:00–09:00 on its load shapes")
    for b in buses:
        ax[1].plot(minutes, primary[f"omega:{b}"], lw=0.8, label=f"bus {b}")
    ax[1].plot(minutes, closed, "k--", lw=0.8, label="Σ P*(t) / Σ D")
    ax[1].set_ylabel("ω, primary [rad/s]")
    ax[1].legend(fontsize=7, ncol=4)
    for b in buses:
        ax[2].plot(minutes, [1000 * w for w in dapi[f"omega:{b}"]], lw=0.8)
    ax[2].set_ylabel("ω, DAPI [mrad/s]")
    for b in buses:
        ax[3].plot(minutes, share[b], lw=0.8, label=f"bus {b}")
    ax[3].set_ylabel("P_i / P̄_i, DAPI")
    ax[3].set_xlabel("minutes after 08:00")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "lv-european.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
