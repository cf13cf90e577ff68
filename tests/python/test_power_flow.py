"""MATPOWER case33bw as a power flow: one Q–V droop unit with n_Q = 0 at bus 1 (|V| = 1,
the slack), PQ loads elsewhere, kron.line.ac. Its synchronized steady state is the power
flow: the voltage profile and the losses must equal an independent Newton power flow."""
import os

import numpy as np
import pytest

import kron

SOURCE = os.environ["KRON_TEST_SOURCE_DIR"]
CASE = os.path.join(SOURCE, "networks", "matpower", "case33bw.m")

SCENARIO = f"""format = "kron-scenario/1"
name = "case33bw power flow"
network = "{CASE}"
[lines]
model = "kron.line.ac"
[[node]]
model = "kron.inverter.droop_qv"
select = ["1"]
D = 1.0
P_star = 0.0
n_Q = 0.0
[[node]]
model = "kron.load.pq"
select = "rest"
P_star = "-p_load"
Q_star = "-q_load"
[record]
buses = "all"
variables = ["E", "Q_e"]
[solver]
t_end = 0.2
"""


def newton_power_flow(net, slack=0, tol=1e-13):
    """Polar Newton–Raphson on the bus admittance matrix of the series impedances."""
    n = net.num_buses
    index = {b: i for i, b in enumerate(net.bus_ids)}
    lines = net.lines
    Y = np.zeros((n, n), dtype=complex)
    for f, t, r, x in zip(lines["from"], lines["to"], lines["r"], lines["x"]):
        i, j, y = index[f], index[t], 1.0 / complex(r, x)
        Y[i, i] += y
        Y[j, j] += y
        Y[i, j] -= y
        Y[j, i] -= y
    s_spec = -(net.buses["p_load"] + 1j * net.buses["q_load"])
    pq = np.array([i for i in range(n) if i != slack])
    va, vm = np.zeros(n), np.ones(n)
    for _ in range(30):
        v = vm * np.exp(1j * va)
        current = Y @ v
        mismatch = v * np.conj(current) - s_spec
        f = np.concatenate([mismatch.real[pq], mismatch.imag[pq]])
        if np.max(np.abs(f)) < tol:
            break
        # dS/dθ and dS/d|V| of S = diag(V) conj(Y V).
        dv = np.diag(v)
        ds_dva = 1j * dv @ np.conj(np.diag(current) - Y @ dv)
        ds_dvm = dv @ np.conj(Y @ np.diag(v / vm)) + np.conj(np.diag(current)) @ np.diag(v / vm)
        jac = np.block([[ds_dva.real[np.ix_(pq, pq)], ds_dvm.real[np.ix_(pq, pq)]],
                        [ds_dva.imag[np.ix_(pq, pq)], ds_dvm.imag[np.ix_(pq, pq)]]])
        step = np.linalg.solve(jac, -f)
        va[pq] += step[:len(pq)]
        vm[pq] += step[len(pq):]
    else:
        raise AssertionError("the reference power flow did not converge")
    v = vm * np.exp(1j * va)
    slack_s = v[slack] * np.conj(Y[slack] @ v)
    return vm, va, slack_s


def test_steady_state_is_the_newton_power_flow():
    net = kron.Network.read(CASE)
    vm, va, slack_s = newton_power_flow(net)
    study = kron.Study(kron.Scenario.parse(SCENARIO, name="case33bw.toml"))
    steady = study.steady()
    e = np.array([steady["variables"][b]["electrical"]["E"] for b in net.bus_ids])
    theta = np.array([steady["theta"][b] for b in net.bus_ids])
    np.testing.assert_allclose(e, vm, rtol=0, atol=1e-9)
    np.testing.assert_allclose(theta - theta[0], va, rtol=0, atol=1e-9)
    losses = steady["P_e"]["1"] - net.total_load
    assert losses == pytest.approx(slack_s.real - net.total_load, abs=1e-9)
    assert losses > 0.005  # 0.2 MW of 3.7 MW on this feeder: a real check, not a zero
    # The voltage profile sags along the feeder: bus 18 (the end of the main branch) lowest.
    assert net.bus_ids[int(np.argmin(vm))] == "18"
    # The run from there holds it, and records E and Q_e at every bus.
    run = study.simulate()
    np.testing.assert_allclose(run.E[-1], vm, rtol=0, atol=1e-9)
    q_slack = run["Q_e:1"][-1]
    assert q_slack == pytest.approx(slack_s.imag, abs=1e-9)
