#!/usr/bin/env python3
"""Write networks/ieee37/ieee37.json (kron-network/1) from the upstream OpenDSS feeder.

Input: ../opendss/IEEETestCases/37Bus/ieee37.dss (the upstream file, unchanged), reduced
to its balanced positive-sequence equivalent by kron's importer (build kron first):
    build/bin/kron network import networks/opendss/IEEETestCases/37Bus/ieee37.dss --out …
which reproduces derived/ieee37_positive_sequence_pu.csv and derived/ieee37_loads.csv
(tests/opendss_test.cc; 37 buses, 36 branches, 1 MVA / 4.8 kV).

What this script adds: 16 inverter buses "DG<host>", each joined to its host feeder bus by
the inverter's coupling reactance x_c = 0.10 pu on its own rating (0.10 / rating on the
1 MVA system base; r = 0). Python 3 standard library only. Run from this folder:
    python3 make_network.py [--kron ../../build/bin/kron]
"""
import argparse
import json
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# Host bus -> inverter rating (pu on 1 MVA). Spread over the feeder: the former PCC (799)
# and the trunk head (701), the ends of every lateral, and the LV side of XFM1 (775).
INVERTERS = {
    "799": 0.50, "701": 0.35, "712": 0.20, "742": 0.20, "718": 0.20, "725": 0.15,
    "724": 0.20, "722": 0.25, "728": 0.25, "730": 0.30, "731": 0.20, "732": 0.20,
    "735": 0.20, "736": 0.15, "740": 0.30, "775": 0.15,
}
COUPLING_X_ON_RATING = 0.10


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(HERE, "..", "..", "build", "bin", "kron"))
    args = ap.parse_args()
    dss = os.path.join(HERE, "..", "opendss", "IEEETestCases", "37Bus", "ieee37.dss")
    with tempfile.TemporaryDirectory() as tmp:
        feeder = os.path.join(tmp, "feeder.json")
        subprocess.run([args.kron, "network", "import", dss, "--out", feeder], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(feeder) as f:
            imported = json.load(f)
    # Buses in the order the lines first name them (the feeder's file order).
    by_id = {b["id"]: b for b in imported["buses"]}
    buses = {}
    for l in imported["lines"]:
        for i in (l["from"], l["to"]):
            b = by_id[i]
            buses.setdefault(i, {"id": i, "p_load": b["p_load"], "q_load": b["q_load"], "rating": 0.0})
    lines = [{"from": l["from"], "to": l["to"], "r": l["r"], "x": l["x"]} for l in imported["lines"]]
    for host, rating in INVERTERS.items():
        dg = "DG" + host
        buses[dg] = {"id": dg, "p_load": 0.0, "q_load": 0.0, "rating": rating}
        lines.append({"from": host, "to": dg, "r": 0.0, "x": round(COUPLING_X_ON_RATING / rating, 9)})

    out = os.path.join(HERE, "ieee37.json")
    with open(out, "w") as f:
        f.write('{"format": "kron-network/1", "name": "ieee37",\n')
        f.write(' "base_mva": 1.0, "base_kv": 4.8, "frequency_hz": 60,\n')
        f.write(' "source": "IEEE PES 37-node test feeder, balanced positive-sequence equivalent; '
                'see networks/ieee37/README.md",\n')
        f.write(' "buses": [\n')
        f.write(",\n".join("  " + json.dumps(b) for b in buses.values()))
        f.write('\n ],\n "lines": [\n')
        f.write(",\n".join("  " + json.dumps(l) for l in lines))
        f.write("\n ]}\n")
    total = sum(b["p_load"] for b in buses.values())
    rating = sum(INVERTERS.values())
    print(f"wrote {out}: {len(buses)} buses, {len(lines)} lines, load {total:.6f} pu, "
          f"rating {rating:.2f} pu ({rating / total:.3f} x load)")


if __name__ == "__main__":
    main()
