#!/usr/bin/python3
"""Tolerance stress test: every run completes at every tolerance, and tight runs agree.

    PYTHONPATH=build/python tools/tolerance_stress.py [--sizes 100,200,300] [--seeds 1,2,3]
                                                      [--kron build/bin/kron]

On generated feeders (`kron generate feeder`: 30 % of the buses sources, every third of
them a synchronous machine, every third an inverter with a measurement lag, the rest droop
inverters), under primary, integral (with leak), CAPI and DAPI control, with each kind of
event at t = 1 s (a load step on one bus and on all, an unplug, an unplug and replug, a
line trip into two islands, a failed communication link), at rtol 1e-6, 1e-9 and 1e-12
(atol = rtol × 1e-2): every run must complete, and the final states at rtol 1e-9 and
1e-12 agree to 1e-7 (relative above 1): every variable but the angles, and the angle
difference across every line, at t = 6 s (angles themselves are defined up to a rotation
of each island). Prints one line per case and exits non-zero on any failure.
tests/python/test_tolerance_stress.py runs a slice of this grid in CI.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

CONTROLS = ("primary", "integral", "capi", "dapi")
EVENTS = ("load_one", "load_all", "unplug", "replug", "trip", "link_down")
TOLERANCES = (1e-6, 1e-9, 1e-12)
KD = 3.7699111843


def ids(xs):
    return "[" + ", ".join(f'"{x}"' for x in xs) + "]"


def feeder(kron_bin, buses, seed, folder):
    path = os.path.join(folder, f"feeder-{buses}-{seed}.json")
    if not os.path.exists(path):
        subprocess.run([kron_bin, "generate", "feeder", "--buses", str(buses), "--seed", str(seed),
                        "--out", path], check=True, stdout=subprocess.DEVNULL)
    return path


def split_line(net):
    """A line whose opening leaves sources on both sides (near the middle of the feeder)."""
    n = net.num_buses
    index = {b: i for i, b in enumerate(net.bus_ids)}
    ends = [(index[f], index[t]) for f, t in zip(net.lines["from"], net.lines["to"])]
    rating = net.buses["rating"]
    best, best_score = None, -1
    for skip, _ in enumerate(ends):
        parent = list(range(n))

        def find(a):
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a
        for k, (a, b) in enumerate(ends):
            if k != skip:
                parent[find(a)] = find(b)
        side = np.array([find(i) == find(0) for i in range(n)])
        score = min(rating[side].sum(), rating[~side].sum())
        if score > best_score:
            best, best_score = skip, score
        if skip > 400:
            break
    return net.lines["from"][best], net.lines["to"][best]


def scenario(net, path, control, event, rtol):
    sources = [b for b, r in zip(net.bus_ids, net.buses["rating"]) if r > 0]
    loaded = [b for b, p in zip(net.bus_ids, net.buses["p_load"]) if p > 0 and b not in sources]
    machines, lags, droops = sources[0::3], sources[1::3], sources[2::3]
    unit = f'D = "rating / {KD}"\nP_star = "0.6 * rating"\nrating = "rating"\n'
    s = f'format = "kron-scenario/1"\nname = "stress"\nnetwork = "{path}"\n'
    s += f'[[node]]\nmodel = "kron.machine.sync2"\nselect = {ids(machines)}\n{unit}M = "0.2 * rating / {KD}"\n'
    s += f'[[node]]\nmodel = "kron.inverter.droop_lag"\nselect = {ids(lags)}\n{unit}T = 0.05\n'
    s += f'[[node]]\nmodel = "kron.inverter.droop"\nselect = {ids(droops)}\n{unit}'
    s += '[[node]]\nmodel = "kron.load.constant_power"\nselect = "rest"\nP_star = "-p_load"\n'
    hub = loaded[0]
    if control == "integral":
        s += ('[[node]]\nlayer = "control"\nmodel = "kron.secondary.integral"\nselect = "sources"\n'
              "k = 1.0\nepsilon = 0.1\n")
    elif control == "capi":
        s += (f'[[layer]]\nname = "comm"\nselect = "sources"\ngraph = "star"\nhub = "{hub}"\n'
              'model = "kron.link.capi"\n'
              f'[[node]]\nlayer = "comm"\nmodel = "kron.secondary.capi"\nselect = "sources"\nD = "rating / {KD}"\n'
              f'[[node]]\nlayer = "comm"\nmodel = "kron.secondary.capi_hub"\nselect = ["{hub}"]\nk = 0.5\n')
    elif control == "dapi":
        s += ('[[layer]]\nname = "comm"\nselect = "sources"\ngraph = "complete"\n'
              'model = "kron.link.consensus"\nw = 0.2\n'
              f'[[node]]\nlayer = "comm"\nmodel = "kron.secondary.dapi"\nselect = "sources"\nk = 0.5\nD = "rating / {KD}"\n')
    unplugged = droops[len(droops) // 2]
    if event == "load_one":
        s += f'[[event]]\nt = 1.0\nselect = ["{loaded[len(loaded) // 2]}"]\nparam = "P_star"\nscale = 1.5\n'
    elif event == "load_all":
        s += '[[event]]\nt = 1.0\nselect = "loaded"\nparam = "P_star"\nscale = 1.1\n'
    elif event in ("unplug", "replug"):
        s += f'[[event]]\nt = 1.0\naction = "unplug"\nselect = ["{unplugged}"]\n'
        if event == "replug":
            s += f'[[event]]\nt = 2.0\naction = "replug"\nselect = ["{unplugged}"]\n'
    elif event == "trip":
        a, b = split_line(net)
        s += f'[[event]]\nt = 1.0\naction = "trip"\nline = ["{a}", "{b}"]\n'
    elif event == "link_down":
        ends = [hub, sources[0]] if control == "capi" else [sources[0], sources[1]]
        s += f'[[event]]\nt = 1.0\naction = "link_down"\nlayer = "comm"\nlink = {ids(ends)}\n'
    s += f"[solver]\nt_end = 6.0\nrtol = {rtol:g}\natol = {rtol * 1e-2:g}\n"
    s += "[record]\ninterval = 6.0\nbuses = \"all\"\n"
    return s


def cases(controls=CONTROLS, events=EVENTS):
    for control in controls:
        for event in events:
            if event == "link_down" and control in ("primary", "integral"):
                continue  # no communication layer
            yield control, event


def final_state(net, study, run):
    """The final state, frame-free: every variable but the angles, and the angle
    difference across every line (angles are defined up to a rotation of their island).
    Not the bus frequencies: at a load bus ω is the derivative of an algebraic angle,
    which IDA's error test leaves out (IDASetSuppressAlg), so it is less accurate than
    the states (up to 1e-6 where the states agree to 5e-10 at rtol 1e-9)."""
    angle = np.array(study.angle_variables)
    theta = run.summary["final"]["theta"]
    across = [theta[f] - theta[t] for f, t in zip(net.lines["from"], net.lines["to"])]
    return np.concatenate([run.y[~angle], across])


def compare(kron, net, path, control, event):
    """(ok, message): every tolerance completes, and rtol 1e-9 and 1e-12 agree to 1e-7."""
    states = {}
    for rtol in TOLERANCES:
        study = kron.Study(kron.Scenario.parse(scenario(net, path, control, event, rtol)))
        try:
            states[rtol] = final_state(net, study, study.simulate())
        except kron.Error as e:
            return False, f"rtol {rtol:g}: {e}"
    diff = np.max(np.abs(states[1e-9] - states[1e-12]) / np.maximum(1.0, np.abs(states[1e-12])))
    return diff <= 1e-7, f"final states at rtol 1e-9 and 1e-12 differ by {diff:.1e}"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kron", default=os.path.join(here, "..", "build", "bin", "kron"))
    ap.add_argument("--sizes", default="100,200,300")
    ap.add_argument("--seeds", default="1,2,3")
    args = ap.parse_args()
    import kron
    failures = 0
    with tempfile.TemporaryDirectory() as d:
        for n in [int(x) for x in args.sizes.split(",")]:
            for seed in [int(x) for x in args.seeds.split(",")]:
                path = feeder(args.kron, n, seed, d)
                net = kron.Network.read(path)
                for control, event in cases():
                    ok, msg = compare(kron, net, path, control, event)
                    failures += not ok
                    print(f"{n:>4} buses seed {seed}  {control:<8} {event:<9}  {'ok' if ok else 'FAILED'}  {msg}",
                          flush=True)
    print(f"{failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
