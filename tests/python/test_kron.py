"""The Python module against the closed forms, the command line and bad input."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import kron

SOURCE = os.environ["KRON_TEST_SOURCE_DIR"]
KRON = os.environ["KRON_TEST_BINARY"]
IEEE37 = os.path.join(SOURCE, "networks", "ieee37")
PRIMARY = os.path.join(IEEE37, "primary.toml")
KD = 3.7699111843  # D_i = rating / KD in the IEEE 37 studies

DROOP = """format = "kron-scenario/1"
name = "droop"
[[node]]
model = "kron.inverter.droop"
select = "sources"
D = "rating"
P_star = "0.5 * rating"
[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
[solver]
t_end = 2
"""


def three_buses(**changes):
    buses = {"id": ["A", "L", "B"], "p_load": np.array([0.0, 0.9, 0.0]),
             "rating": np.array([1.0, 0.0, 0.5])}
    lines = {"from": ["A", "L"], "to": ["L", "B"], "x": np.array([0.1, 0.2])}
    buses.update(changes.get("buses", {}))
    lines.update(changes.get("lines", {}))
    return kron.Network(buses=buses, lines=lines, name="three")


def cli(*args):
    return subprocess.run([KRON, *args], check=True, capture_output=True, text=True).stdout


def test_primary_frequency_is_the_closed_form():
    # Theorem 3.2 at t = 0: ω_sync = Σ P* / Σ D, with P* = 0.6 P̄ at the sources and the
    # loads' −p_load; after the +20 % load step the same with 1.2 p_load (Theorem 3.3:
    # every inverter then carries the same share of its rating).
    net = kron.Network.read(os.path.join(IEEE37, "ieee37.json"))
    rating, load = net.total_rating, net.total_load
    omega0 = (0.6 * rating - load) / (rating / KD)
    omega1 = (0.6 * rating - 1.2 * load) / (rating / KD)
    study = kron.Study(PRIMARY)
    assert study.steady()["omega_sync"][0] == pytest.approx(omega0, abs=1e-12)
    run = study.simulate()
    assert run.ok and run.summary["status"] == "completed"
    assert run.omega.shape == (len(run.t), 16)
    np.testing.assert_allclose(run.omega[-1], omega1, atol=1e-7)
    ratings = dict(zip(net.bus_ids, net.buses["rating"]))
    shares = [run[f"P_e:{b}"][-1] / ratings[b] for b in run.buses]
    np.testing.assert_allclose(shares, 1.2 * load / rating, atol=1e-7)


def test_simulate_equals_the_command_line(tmp_path):
    cli("simulate", PRIMARY, "--out", str(tmp_path), "--quiet")
    with open(tmp_path / "timeseries.csv") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(tmp_path / "timeseries.csv", delimiter=",", skiprows=1)
    run = kron.Study(PRIMARY).simulate()
    assert header == ["t"] + run.columns
    np.testing.assert_allclose(run.t, table[:, 0], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(run.values, table[:, 1:], rtol=1e-11, atol=1e-13)
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    for key in ("steps", "newton_iters", "residual_evals", "jacobian_evals"):
        assert run.summary["solver"][key] == summary["solver"][key]
    assert run.summary["final"] == summary["final"]


@pytest.mark.parametrize("command,scenario", [("steady", "primary.toml"),
                                              ("analyze", "dapi_pnp.toml"),
                                              ("dispatch", "economic.toml")])
def test_results_are_the_json_of_the_command_line(command, scenario):
    path = os.path.join(IEEE37, scenario)
    expected = json.loads(cli(command, path, "--json"))
    assert getattr(kron.Study(path), command)() == expected


def test_network_from_columns_in_code():
    study = kron.Study(three_buses(), kron.Scenario.parse(DROOP))
    omega = (0.5 + 0.25 - 0.9) / 1.5  # Σ P* / Σ D
    steady = study.steady()
    assert steady["omega_sync"][0] == pytest.approx(omega, abs=1e-12)
    assert steady["P_e"]["A"] == pytest.approx(0.5 - omega, abs=1e-12)
    assert steady["P_e"]["B"] == pytest.approx(0.25 - 0.5 * omega, abs=1e-12)
    run = study.simulate()
    np.testing.assert_allclose(run.omega[-1], omega, atol=1e-9)
    frame = run.to_pandas()
    assert list(frame.columns) == ["omega:A", "omega:B", "P_e:A", "P_e:B"]
    assert frame.index.name == "t" and len(frame) == len(run.t)


def test_network_rows_as_dicts_and_extra_attributes():
    net = kron.Network(buses=[{"id": 1, "rating": 1.0, "E": 1.02}, {"id": 2, "p_load": 0.5}],
                       lines=[{"from": 1, "to": 2, "x": 0.1, "r": 0.01}])
    assert net.bus_ids == ["1", "2"]
    assert net.num_lines == 1 and net.lines["r"][0] == pytest.approx(0.01)


def test_network_from_data_frames():
    pandas = pytest.importorskip("pandas")
    buses = pandas.DataFrame({"id": ["A", "L", "B"], "p_load": [0.0, 0.9, 0.0],
                              "rating": [1.0, 0.0, 0.5], "E": [1.0, 1.0, 1.0]})
    lines = pandas.DataFrame({"from": ["A", "L"], "to": ["L", "B"], "x": [0.1, 0.2]})
    net = kron.Network(buses=buses, lines=lines)
    study = kron.Study(net, kron.Scenario.parse(DROOP))
    assert study.steady()["omega_sync"][0] == pytest.approx((0.75 - 0.9) / 1.5, abs=1e-12)


def test_a_parameter_override_is_for_one_run():
    study = kron.Study(PRIMARY)
    base = study.steady()["omega_sync"][0]
    # Doubling D at DG799 adds its D to Σ D: ω = Σ P* / (Σ D + D_799).
    net = study.network
    d799 = dict(zip(net.bus_ids, net.buses["rating"]))["DG799"] / KD
    sum_d = net.total_rating / KD
    changed = study.steady(params={"DG799": {"D": 2 * d799}})["omega_sync"][0]
    assert changed == pytest.approx(base * sum_d / (sum_d + d799), abs=1e-12)
    assert study.steady()["omega_sync"][0] == base  # the study is unchanged
    run = study.simulate(params={"DG799": {"D": 2 * d799}})
    assert run.ok
    with pytest.raises(kron.Error, match="no node at bus DG799 has a parameter 'Dx'"):
        study.steady(params={"DG799": {"Dx": 1.0}})
    with pytest.raises(kron.Error, match="unknown bus 'nowhere'"):
        study.steady(params={"nowhere": {"D": 1.0}})
    with pytest.raises(TypeError, match=r"params\['DG799'\]\['D'\] must be a number"):
        study.steady(params={"DG799": {"D": "big"}})
    with pytest.raises(kron.Error, match="parameter D = -1 is out of bounds"):
        study.steady(params={"DG799": {"D": -1.0}})


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match=r"buses\['p_load'\] has 2 values, expected 3"):
        three_buses(buses={"p_load": [0.0, 0.9]})
    with pytest.raises(TypeError, match=r"buses\['rating'\] must be a one-dimensional"):
        three_buses(buses={"rating": [[1.0], [0.0], [0.5]]})
    with pytest.raises(TypeError, match=r"buses\['rating'\] must be a one-dimensional"):
        three_buses(buses={"rating": ["a", "b", "c"]})
    with pytest.raises(ValueError, match=r"lines\['to'\]\[1\] = 'C' is not a bus id"):
        three_buses(lines={"to": ["L", "C"]})
    with pytest.raises(ValueError, match="buses has no 'id' column"):
        kron.Network(buses={"rating": [1.0]})
    with pytest.raises(TypeError, match="must be a mapping"):
        kron.Network(buses=3)
    with pytest.raises(kron.Error, match="line A–L: reactance x must be > 0"):
        three_buses(lines={"x": np.array([0.0, 0.2])})
    with pytest.raises(kron.Error, match="duplicate bus id 'A'"):
        three_buses(buses={"id": ["A", "L", "A"]})


def test_refusals_are_kron_errors_with_the_cli_message(tmp_path):
    with pytest.raises(kron.Error, match="mine:3: TOML syntax error"):
        kron.Scenario.parse('format = "kron-scenario/1"\n\n[solver\n', name="mine")
    with pytest.raises(kron.Error, match="no such scenario file"):
        kron.Study(tmp_path / "none.toml")
    infeasible = DROOP.replace('P_star = "-p_load"', 'P_star = "-30 * p_load"')
    bad = tmp_path / "bad.toml"
    bad.write_text(infeasible)
    with pytest.raises(kron.Error, match="infeasible operating point") as err:
        kron.Study(three_buses(), kron.Scenario.parse(infeasible)).steady()
    message = str(err.value)
    network = tmp_path / "three.json"
    three_buses().write(str(network))
    bad.write_text(f'network = "{network}"\n' + infeasible)
    cli_run = subprocess.run([KRON, "steady", str(bad)], capture_output=True, text=True)
    assert cli_run.returncode == 1
    assert message in cli_run.stderr


def test_a_failed_run_keeps_its_rows():
    # Tripping 744–729 leaves bus 729 in an island without droop at t = 0.5 s.
    text = open(PRIMARY).read().replace("[solver]", '[[event]]\nt = 0.5\naction = "trip"\n'
                                        'line = ["744", "729"]\n\n[solver]')
    study = kron.Study(kron.Scenario.parse(text, IEEE37))
    with pytest.raises(kron.Error, match="no unit with droop"):
        study.simulate()
    run = study.simulate(check=False)
    assert not run.ok and "island containing bus 729" in run.error
    assert run.t[-1] == pytest.approx(0.5) and run.summary["status"] == "failed"


def test_two_threads_give_the_runs_of_one():
    study = kron.Study(os.path.join(IEEE37, "dapi_pnp.toml"))
    alone = study.simulate()
    runs = [None, None]

    def work(k):
        runs[k] = study.simulate()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for run in runs:
        assert np.array_equal(run.values, alone.values)
        assert run.summary["solver"]["steps"] == alone.summary["solver"]["steps"]


def test_plugins_are_listed_and_a_bad_one_is_refused(tmp_path):
    ids = {m["id"] for m in kron.plugins()}
    assert {"kron.inverter.droop", "kron.secondary.dapi", "kron.line.ac"} <= ids
    droop = next(m for m in kron.plugins() if m["id"] == "kron.inverter.droop")
    assert "D" in [p["name"] for p in droop["params"]]
    assert droop["variables"] == ["theta"]
    dapi = next(m for m in kron.plugins() if m["id"] == "kron.secondary.dapi")
    assert {"name": "u", "unit": "pu", "formula": "−D·z"} in dapi["outputs"]
    fake = tmp_path / "libfake.so"
    fake.write_text("not a library")
    with pytest.raises(kron.Error, match="libfake.so: cannot load the plugin"):
        kron.load_plugin(str(fake))


def test_dispatch_in_two_threads_is_the_dispatch_of_one():
    # Ipopt's MUMPS is not thread-safe: the engine solves one dispatch problem at a time.
    study = kron.Study(os.path.join(IEEE37, "economic.toml"))
    alone = study.dispatch("dc")
    results = [None, None]

    def work(k):
        results[k] = study.dispatch("dc")

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] == alone and results[1] == alone


def test_a_cost_override_reaches_the_tertiary():
    # The tertiary sets D_i = β/α_i at t = 0, and under DAPI the units share in proportion
    # to D_i (Theorem 4.3: P_e,i − P*_i ∝ D_i): a run's α for DG799 (1 → 4) changes its
    # share against DG701's (α = 1.5) from 1.5/1 to 1.5/4.
    study = kron.Study(os.path.join(IEEE37, "economic.toml"))
    rating = dict(zip(study.network.bus_ids, study.network.buses["rating"]))

    def ratio(steady):
        extra = {b: steady["P_e"][b] - 0.6 * rating[b] for b in ("DG799", "DG701")}
        return extra["DG799"] / extra["DG701"]
    assert ratio(study.steady()) == pytest.approx(1.5 / 1.0, rel=1e-9)
    assert ratio(study.steady(params={"DG799": {"alpha": 4.0}})) == pytest.approx(1.5 / 4.0, rel=1e-9)
