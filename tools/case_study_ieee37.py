#!/usr/bin/python3
"""The IEEE 37 plug-and-play case study: the events of dapi_pnp.toml under four controls.

    tools/case_study_ieee37.py [--kron build/bin/kron] [--out docs/images]

Runs networks/ieee37/dapi_pnp.toml (DAPI), networks/ieee37/capi_pnp.toml (CAPI), and two
variants of dapi_pnp.toml written to a scratch folder: primary droop only, and
decentralized integral control (eq. 20, same gain k, from a flat start since its
equilibria are not unique). Draws the frequency and the
injection per rating P_e,i / P̄_i of the 16 inverters for each into
OUT/ieee37-pnp.png, and prints the figures docs/case-study-ieee37.md quotes.
"""
import argparse
import csv
import json
import os
import subprocess
import tempfile
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
IEEE37 = os.path.join(HERE, "..", "networks", "ieee37")


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def dump_toml(doc):
    out = []
    for k, v in doc.items():
        if not isinstance(v, (dict, list)) or (isinstance(v, list) and v and not isinstance(v[0], dict)):
            out.append(f"{k} = {toml_value(v)}")
    for k, v in doc.items():
        if isinstance(v, dict):
            out.append(f"\n[{k}]")
            out += [f"{kk} = {toml_value(vv)}" for kk, vv in v.items()]
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for table in v:
                out.append(f"\n[[{k}]]")
                out += [f"{kk} = {toml_value(vv)}" for kk, vv in table.items()]
    return "\n".join(out) + "\n"


def variants(scratch):
    """Scenario path per control: the two files, and two variants of dapi_pnp.toml."""
    with open(os.path.join(IEEE37, "dapi_pnp.toml"), "rb") as f:
        dapi = tomllib.load(f)
    dapi["network"] = os.path.abspath(os.path.join(IEEE37, dapi["network"]))
    # No communication: drop the layer, its controllers and the link event.
    base = dict(dapi)
    base.pop("layer")
    base["node"] = [n for n in dapi["node"] if n.get("layer", "electrical") == "electrical"]
    base["event"] = [e for e in dapi["event"] if e.get("action") != "link_down"]
    dapi_node = next(n for n in dapi["node"] if n.get("layer") == "comm")
    integral = dict(base)
    integral["node"] = base["node"] + [{"layer": "control", "model": "kron.secondary.integral",
                                        "select": "sources", "k": dapi_node["k"]}]
    # Its equilibria form a family (Lemma 4.1): start from θ = 0, p = 0.
    integral["solver"] = dict(dapi["solver"], init="flat")
    paths = {}
    for name, doc in (("primary droop", base), ("integral (eq. 20)", integral)):
        p = os.path.join(scratch, name.split()[0] + ".toml")
        with open(p, "w") as f:
            f.write(dump_toml(doc))
        paths[name] = p
    paths["CAPI (eq. 22-23)"] = os.path.join(IEEE37, "capi_pnp.toml")
    paths["DAPI (eq. 27)"] = os.path.join(IEEE37, "dapi_pnp.toml")
    return paths


def read(results):
    with open(os.path.join(results, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    cols = {h: [r[i] for r in data] for i, h in enumerate(head)}
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(HERE, "..", "build", "bin", "kron"))
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs", "images"))
    args = ap.parse_args()
    with open(os.path.join(IEEE37, "ieee37.json")) as f:
        rating = {b["id"]: b["rating"] for b in json.load(f)["buses"] if b["rating"] > 0}
    fig, axes = plt.subplots(4, 2, figsize=(12, 12), sharex=True)
    with tempfile.TemporaryDirectory() as scratch:
        for row, (name, scenario) in enumerate(variants(scratch).items()):
            results = os.path.join(scratch, f"out{row}")
            subprocess.run([args.kron, "simulate", scenario, "--out", results, "--quiet"], check=True)
            cols = read(results)
            t = cols["t"]
            print(f"{name}:")
            for probe in (1.9, 3.9, 5.9, 7.9, 12.0):
                k = min(range(len(t)), key=lambda i: abs(t[i] - probe))
                w = max((cols[f"omega:{b}"][k] for b in rating), key=abs)
                share = [cols[f"P_e:{b}"][k] / rating[b] for b in rating if abs(cols[f"P_e:{b}"][k]) > 1e-9]
                print(f"  t = {t[k]:5.2f} s  max |omega| = {abs(w):.3e} rad/s  "
                      f"P_e/rating in [{min(share):.6f}, {max(share):.6f}]")
            for b in rating:
                axes[row, 0].plot(t, [w / (2 * 3.141592653589793) for w in cols[f"omega:{b}"]], lw=0.8)
                axes[row, 1].plot(t, [p / rating[b] for p in cols[f"P_e:{b}"]], lw=0.8, label=b)
            axes[row, 0].set_ylabel(f"{name}\nfrequency deviation [Hz]")
            axes[row, 1].set_ylabel("P_e,i / rating")
            axes[row, 1].set_ylim(-0.05, 1.0)
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        for te in (2, 4, 6, 8):
            ax.axvline(te, color="grey", lw=0.5, ls=":")
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle("IEEE 37, islanded: load +20 % at 2 s, DG712 unplugged at 4 s and replugged at 6 s, "
                 "link to DG712 failed at 8 s")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "ieee37-pnp.png")
    fig.savefig(png, dpi=90)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
