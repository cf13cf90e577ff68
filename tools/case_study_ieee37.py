#!/usr/bin/python3
"""The IEEE 37 case studies: plug-and-play under four controls, and economic dispatch.

    tools/case_study_ieee37.py [--kron build/bin/kron] [--out docs/images]

Runs networks/ieee37/dapi_pnp.toml (DAPI), networks/ieee37/capi_pnp.toml (CAPI), and two
variants of dapi_pnp.toml written to a scratch folder: primary droop only, and
decentralized integral control (eq. 20, same gain k, from a flat start since its
equilibria are not unique). Draws the frequency and the
injection per rating P_e,i / P̄_i of the 16 inverters for each into
OUT/ieee37-pnp.png, and prints the figures docs/case-study-ieee37.md quotes.

Then runs networks/ieee37/economic.toml (DAPI with the tertiary supervisor) and draws
the frequency, the injections and the marginal costs α_i (P_e,i − P*_i) into
OUT/ieee37-economic.png.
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


def economic(args, rating):
    """The economic.toml run: marginal costs α_i (P_e,i − P*_i) with α_i as the events set it."""
    scenario = os.path.join(IEEE37, "economic.toml")
    with open(scenario, "rb") as f:
        doc = tomllib.load(f)
    tertiary = next(n for n in doc["node"] if n.get("layer") == "tertiary")
    cost_events = [e for e in doc["event"] if e.get("layer") == "tertiary"]
    p_star = {b: 0.6 * r for b, r in rating.items()}  # the scenario's P_star rule
    with tempfile.TemporaryDirectory() as scratch:
        subprocess.run([args.kron, "simulate", scenario, "--out", scratch, "--quiet"], check=True)
        cols = read(scratch)
    t = cols["t"]

    def alpha(b, time):
        a = tertiary["alpha"][b]
        for e in cost_events:
            if b in e["select"] and time >= e["t"]:
                a *= e["scale"]
        return a

    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    for b in rating:
        mc = [alpha(b, ti) * (p - p_star[b]) for ti, p in zip(t, cols[f"P_e:{b}"])]
        axes[0].plot(t, [w / (2 * 3.141592653589793) for w in cols[f"omega:{b}"]], lw=0.8)
        axes[1].plot(t, cols[f"P_e:{b}"], lw=0.8, label=b)
        axes[2].plot(t, mc, lw=0.8 if b != "DG799" else 2.0, label=b)
    for probe in (1.9, 6.4, 6.9, 12.0):
        k = min(range(len(t)), key=lambda i: abs(t[i] - probe))
        mc = [alpha(b, t[k]) * (cols[f"P_e:{b}"][k] - p_star[b]) for b in rating]
        print(f"economic: t = {t[k]:5.2f} s  marginal costs in [{min(mc):.9f}, {max(mc):.9f}]  "
              f"P_e(DG799) = {cols['P_e:DG799'][k]:.9f}")
    axes[0].set_ylabel("frequency deviation [Hz]")
    axes[1].set_ylabel("P_e,i [pu]")
    axes[2].set_ylabel("marginal cost α_i (P_e,i − P*_i)")
    axes[1].legend(ncol=4, fontsize=7)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        for te in (2, 6.5, 7):
            ax.axvline(te, color="grey", lw=0.5, ls=":")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("IEEE 37 under DAPI with tertiary D_i = β/α_i: load +20 % at 2 s, "
                 "α(DG799) × 4 at 6.5 s, re-dispatch at 7 s")
    fig.tight_layout()
    png = os.path.join(args.out, "ieee37-economic.png")
    fig.savefig(png, dpi=90)
    print(f"wrote {png}")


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
    economic(args, rating)


if __name__ == "__main__":
    main()
