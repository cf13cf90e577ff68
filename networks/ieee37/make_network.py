#!/usr/bin/env python3
"""Write networks/ieee37/ieee37.json (kron-network/1) from the derived IEEE 37 data.

Inputs (derived/, copied unchanged from the project's shared network data; see README.md):
  ieee37_positive_sequence_pu.csv  from,to,config,r_pu,x_pu,b_pu  (36 branches, 1 MVA / 4.8 kV)
  ieee37_loads.csv                 bus,p_kw,q_kvar                  (per-phase averages)

What this script adds: 16 inverter buses "DG<host>", each joined to its host feeder bus by
the inverter's coupling reactance x_c = 0.10 pu on its own rating (0.10 / rating on the
1 MVA system base; r = 0). Python 3 standard library only. Run from this folder:
    python3 make_network.py
"""
import csv
import json
import os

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
    lines, buses = [], {}
    with open(os.path.join(HERE, "derived", "ieee37_positive_sequence_pu.csv")) as f:
        for row in csv.DictReader(f):
            for b in (row["from"], row["to"]):
                buses.setdefault(b, {"id": b, "p_load": 0.0, "q_load": 0.0, "rating": 0.0})
            lines.append({"from": row["from"], "to": row["to"],
                          "r": float(row["r_pu"]), "x": float(row["x_pu"])})
    with open(os.path.join(HERE, "derived", "ieee37_loads.csv")) as f:
        for row in csv.DictReader(f):
            # per-phase kW -> three-phase pu on 1 MVA: 3 * p_kw / 1000
            buses[row["bus"]]["p_load"] = round(3 * float(row["p_kw"]) / 1000, 9)
            buses[row["bus"]]["q_load"] = round(3 * float(row["q_kvar"]) / 1000, 9)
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
