"""kron.sweep: a DataFrame of the cases, the same table as kron sweep writes, and the
closed form ω_sync = ΣP*/ΣD across loading levels."""
import json
import os
import subprocess

import numpy as np
import pandas
import pytest

import kron

SOURCE = os.environ["KRON_TEST_SOURCE_DIR"]
KRON = os.environ["KRON_TEST_BINARY"]
IEEE37 = os.path.join(SOURCE, "networks", "ieee37")
KD = 3.7699111843  # D_i = rating / KD in the IEEE 37 studies
WALL = ["wall_s", "simulate_s"]  # the only columns that differ between runs


def test_a_dict_sweep_gives_the_synchronous_frequency_per_load_level(tmp_path):
    (tmp_path / "base.toml").write_text(f"""format = "kron-scenario/1"
network = "{os.path.join(IEEE37, 'ieee37.json')}"
[[node]]
model = "kron.inverter.droop"
select = "sources"
D = "rating / {KD}"
P_star = "0.6 * rating"
[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
[solver]
t_end = 1.0
""")
    levels = [0.5, 1.0, 1.5]
    table = kron.sweep({"format": "kron-sweep/1", "scenario": "base.toml",
                        "vary": [{"load": "scale", "values": levels}]}, base_dir=tmp_path)
    assert isinstance(table, pandas.DataFrame)
    assert list(table.index) == [0, 1, 2]
    assert (table["status"] == "ok").all()
    net = json.load(open(os.path.join(IEEE37, "ieee37.json")))
    rating = sum(b["rating"] for b in net["buses"])
    load = sum(b["p_load"] for b in net["buses"])
    omega = (0.6 * rating - np.array(levels) * load) / (rating / KD)
    np.testing.assert_allclose(table["f_final_hz"], omega / (2 * np.pi), rtol=0, atol=1e-10)
    np.testing.assert_array_equal(table["load"], levels)


def test_the_table_is_the_command_lines_and_threads_change_nothing(tmp_path):
    sweep = os.path.join(IEEE37, "sweep.toml")
    subprocess.run([KRON, "sweep", sweep, "--out", str(tmp_path), "--quiet"], check=True,
                   capture_output=True)
    cli = pandas.read_csv(tmp_path / "cases.csv", keep_default_na=False,
                          float_precision="round_trip").set_index("case")
    one = kron.sweep(sweep)
    two = kron.sweep(sweep, jobs=2)
    assert len(one) == 432 and (one["status"] == "ok").all()
    for other in (cli, two):
        pandas.testing.assert_frame_equal(one.drop(columns=WALL + ["error"]),
                                          other.drop(columns=WALL + ["error"]), check_exact=True)


def test_a_bad_sweep_is_a_kron_error_naming_its_line(tmp_path):
    with pytest.raises(kron.Error, match=r"<sweep>:5: 'values' is empty"):
        kron.sweep({"format": "kron-sweep/1",
                    "scenario": os.path.join(IEEE37, "dapi.toml"),
                    "vary": [{"load": "scale", "values": []}]})


def test_hdf5_holds_the_table_and_every_cases_rows(tmp_path):
    h5py = pytest.importorskip("h5py")
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f"""format = "kron-sweep/1"
scenario = "{os.path.join(IEEE37, 'dapi.toml')}"
[[vary]]
load = "scale"
values = [0.8, 1.2]
[[vary]]
contingency = "unit"
among = ["DG712", "DG799"]
t = 1.0
""")
    run = subprocess.run([KRON, "sweep", str(sweep), "--out", str(tmp_path / "out"), "--jobs", "2",
                          "--timeseries", "--quiet"], capture_output=True, text=True)
    meta = json.load(open(tmp_path / "out" / "sweep.json"))
    if not meta["hdf5_built_in"]:
        assert run.returncode != 0 and "built without HDF5" in run.stderr
        pytest.skip("kron built without HDF5")
    assert run.returncode == 0, run.stderr
    table = pandas.read_csv(tmp_path / "out" / "cases.csv", keep_default_na=False,
                            float_precision="round_trip")
    with h5py.File(tmp_path / "out" / "cases.h5") as f:
        for column in ("case", "load", "f_nadir_hz", "steps"):
            np.testing.assert_array_equal(f["table"][column][:], table[column].to_numpy(float))
        assert [s.decode() for s in f["table"]["unit"][:]] == list(table["unit"])
        subprocess.run([KRON, "sweep", str(sweep), "--case", "3", "--out", str(tmp_path / "c3")],
                       check=True, capture_output=True)
        alone = pandas.read_csv(tmp_path / "c3" / "timeseries.csv")
        values = f["cases"]["3"]["values"]
        assert list(values.attrs["columns"]) == list(alone.columns[1:])
        np.testing.assert_allclose(f["cases"]["3"]["t"][:], alone["t"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(values[:], alone.to_numpy()[:, 1:], rtol=1e-9, atol=1e-12)
