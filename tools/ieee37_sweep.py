#!/usr/bin/python3
"""The IEEE 37 sweep: the DAPI plug-and-play design over loading levels, every
single-inverter outage and three communication weights (networks/ieee37/sweep.toml).

    tools/ieee37_sweep.py [--kron build/bin/kron] [--out docs/images] [--jobs 2]

Runs the 432 cases into results/ieee37-sweep, and the three cases of the largest unit's
outage at nominal load alone (kron sweep --case) for their trajectories. Draws
OUT/ieee37-sweep.png: the frequency nadir against the loading level per w, with the
closed form of the first instant after the outage; the spread of u_i/D_i after that
outage per w; and the settling time after the replug. Prints the figures
docs/case-study-ieee37.md quotes.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
SWEEP = os.path.join(ROOT, "networks", "ieee37", "sweep.toml")
KD = 3.7699111843  # D_i = rating / KD
WEIGHTS = [1.0, 5.0, 25.0]


def read_table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kron", default=os.path.join(ROOT, "build", "bin", "kron"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "images"))
    ap.add_argument("--jobs", default="2")
    a = ap.parse_args()
    results = os.path.join(ROOT, "results", "ieee37-sweep")
    subprocess.run([a.kron, "sweep", SWEEP, "--out", results, "--jobs", a.jobs, "--quiet"],
                   check=True)
    rows = read_table(os.path.join(results, "cases.csv"))
    assert all(r["status"] == "ok" for r in rows), "a case did not complete"
    with open(os.path.join(ROOT, "networks", "ieee37", "ieee37.json")) as f:
        net = json.load(f)
    rating = {b["id"]: b["rating"] for b in net["buses"] if b["rating"] > 0}
    total_r = sum(rating.values())
    total_load = sum(b["p_load"] for b in net["buses"])
    loads = sorted({float(r["load"]) for r in rows})

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.3))
    # (a) The nadir: the worst outage per loading level, per w, and the closed form of the
    # D-weighted frequency just after the largest unit's outage, −P_e,k / Σ_{i≠k} D_i
    # with P_e,k = r_k s L / Σr (proportional sharing before it).
    k = max(rating, key=rating.get)
    for w, style in zip(WEIGHTS, ["o-", "s--", "^:"]):
        worst = [min(float(r["f_nadir_hz"]) for r in rows
                     if float(r["w"]) == w and float(r["load"]) == s) for s in loads]
        ax[0].plot(loads, [1e3 * x for x in worst], style, label=f"w = {w:g}, worst of 16 outages")
    closed = [-rating[k] * s * total_load / total_r / ((total_r - rating[k]) / KD) / (2 * math.pi)
              for s in loads]
    ax[0].plot(loads, [1e3 * x for x in closed], "k-", lw=0.8,
               label=f"−P_e,k/Σ_(i≠k) D_i, k = {k} (weighted mean at t = 1+)")
    ax[0].set_xlabel("loading level (× nominal)")
    ax[0].set_ylabel("frequency nadir [mHz]")
    ax[0].legend(fontsize=8, loc="upper right")
    ax[0].set_title("nadir after one inverter's outage at t = 1 s")

    # (b) The spread of u_i/D_i = ω_i + (P_e,i − P*_i)/D_i over the 15 units left, after the
    # largest unit's outage at nominal load, from each w's case alone.
    unit_axis = [r["unit"] for r in rows if float(r["load"]) == loads[0] and float(r["w"]) == 1.0]
    spread_at = {}
    with tempfile.TemporaryDirectory() as tmp:
        for j, w in enumerate(WEIGHTS):
            case = (loads.index(1.0) * len(unit_axis) + unit_axis.index(k)) * len(WEIGHTS) + j
            out = os.path.join(tmp, f"case{case}")
            subprocess.run([a.kron, "sweep", SWEEP, "--case", str(case), "--out", out],
                           check=True, capture_output=True)
            series = read_table(os.path.join(out, "timeseries.csv"))
            t, spread = [], []
            for r in series:
                time = float(r["t"])
                if not 1.0 < time < 5.0:
                    continue
                s = [float(r[f"omega:{b}"]) + (float(r[f"P_e:{b}"]) - 0.6 * rating[b]) /
                     (rating[b] / KD) for b in rating if b != k]
                t.append(time)
                spread.append(max(s) - min(s))
            spread_at[w] = {x: spread[min(range(len(t)), key=lambda i: abs(t[i] - x))]
                            for x in (1.5, 2.0, 3.0)}
            ax[1].semilogy(t, spread, label=f"w = {w:g}")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("max u_i/D_i − min u_i/D_i [rad/s]")
    ax[1].set_title(f"sharing after {k}'s outage, nominal load")
    ax[1].legend(fontsize=8)

    # (c) Settling into ±10 mHz after the replug (the case's last event, t = 5 s).
    for w, style in zip(WEIGHTS, ["o-", "s--", "^:"]):
        worst = [max(float(r["settling_time_s"]) for r in rows
                     if float(r["w"]) == w and float(r["load"]) == s) for s in loads]
        ax[2].plot(loads, worst, style, label=f"w = {w:g}")
    ax[2].set_xlabel("loading level (× nominal)")
    ax[2].set_ylabel("settling time after the replug [s]")
    ax[2].set_title("±10 mHz band, 1 s soft start")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "ieee37-sweep.png")
    fig.savefig(path, dpi=110)

    with open(os.path.join(results, "sweep.json")) as f:
        meta = json.load(f)
    print(f"{len(rows)} cases, {meta['status']}, {meta['wall_s']:.2f} s with {a.jobs} jobs")
    for s in (0.6, 1.0, 1.4):
        for w in WEIGHTS:
            case = [r for r in rows if float(r["load"]) == s and float(r["w"]) == w]
            worst = min(case, key=lambda r: float(r["f_nadir_hz"]))
            print(f"load {s:.1f}, w = {w:>4g}: worst nadir {1e3 * float(worst['f_nadir_hz']):.2f} mHz "
                  f"({worst['unit']}), max RoCoF {max(float(r['rocof_max_hz_s']) for r in case):.3f} "
                  f"Hz/s, settling ≤ {max(float(r['settling_time_s']) for r in case):.3f} s, "
                  f"line loading ≤ {max(float(r['line_loading_max']) for r in case):.4f}, "
                  f"final |f| ≤ {max(abs(float(r['f_final_hz'])) for r in case):.1e} Hz, "
                  f"sharing error ≤ {max(float(r['sharing_error_max']) for r in case):.1e}")
        print(f"load {s:.1f}: closed form {1e3 * closed[loads.index(s)]:.2f} mHz ({k})")
    for w in WEIGHTS:
        print(f"w = {w:>4g}: spread of u_i/D_i after {k}'s outage: " +
              ", ".join(f"{v:.2e} at t = {x:g} s" for x, v in spread_at[w].items()))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
