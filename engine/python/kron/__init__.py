"""kron: the dynamics and control of power networks, from Python.

    import kron
    study = kron.Study("networks/ieee37/primary.toml")
    run = study.simulate()
    run.t, run.omega, run["P_e:DG712"], run.summary, run.to_pandas()
    study.steady(), study.analyze(), study.dispatch()

Networks come from files (kron.Network.read) or from columns (kron.Network(buses=...,
lines=...)); scenarios from files or TOML text (kron.Scenario.parse). Every refusal is
raised as kron.Error with the message the command line prints.
"""
import os as _os

from . import _kron
from ._kron import Error, Scenario, load_plugin, plugin_failures, plugins

__all__ = ["Error", "Network", "Scenario", "Study", "Result", "sweep", "plugins",
           "plugin_failures", "load_plugin"]


class Network(_kron.Network):
    __doc__ = _kron.Network.__doc__

    @staticmethod
    def read(path):
        """Read kron-network/1 JSON, MATPOWER (.m), GraphML or OpenDSS (.dss)."""
        return _kron.Network.read(_os.fspath(path))


class Result:
    """A run: t (s), the recorded columns ("omega:<bus>", "P_e:<bus>"), summary, and y,
    the final state of every variable of the DAE.

    result["omega:DG712"] is one column, result.omega the rows × recorded buses of every
    omega column (views of one array, no copy); result.buses names those buses.
    """

    def __init__(self, d):
        self.t = d["t"]
        self.values = d["values"]
        self.columns = d["columns"]
        self.buses = d["buses"]
        self.ok = d["ok"]
        self.error = d["error"]
        self.warnings = d["warnings"]
        self.summary = d["summary"]
        self.y = d["y"]

    def __getitem__(self, column):
        try:
            return self.values[:, self.columns.index(column)]
        except ValueError:
            raise KeyError(f"no column {column!r}; columns: {', '.join(self.columns)}") from None

    def __getattr__(self, variable):
        if variable.startswith("_"):
            raise AttributeError(variable)
        k = [i for i, c in enumerate(self.columns) if c.startswith(variable + ":")]
        if not k:
            names = sorted({c.split(":")[0] for c in self.columns})
            raise AttributeError(f"no recorded variable {variable!r}; recorded: {', '.join(names)}")
        return self.values[:, k[0]:k[-1] + 1]

    def to_pandas(self):
        """A DataFrame indexed by t with one column per recorded column."""
        import pandas
        return pandas.DataFrame(self.values, index=pandas.Index(self.t, name="t"),
                                columns=self.columns)

    def __repr__(self):
        status = "completed" if self.ok else "failed: " + self.error
        return f"<kron.Result {len(self.t)} rows × {len(self.columns)} columns, {status}>"


class Study(_kron.Study):
    """A scenario bound to its network and plugins; immutable, so runs never change it.

    kron.Study(scenario), kron.Study(scenario, network) or kron.Study(network, scenario),
    where scenario is a kron.Scenario or the path of a scenario file.
    """

    def __init__(self, *args, **kwargs):
        args = [Scenario.read(_os.fspath(a)) if isinstance(a, (str, _os.PathLike)) else a
                for a in args]
        if isinstance(kwargs.get("scenario"), (str, _os.PathLike)):
            kwargs["scenario"] = Scenario.read(_os.fspath(kwargs["scenario"]))
        super().__init__(*args, **kwargs)

    def simulate(self, params=None, check=True):
        """Integrate from the study's initial state; params = {bus id: {parameter: value}}
        overrides parameters for this run only (every node at the bus that has one).

        A solver failure raises kron.Error; with check=False it returns the rows so far,
        with ok False and the reason in error.
        """
        return Result(self._simulate(params, check))


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"a sweep value must be a number, string, list or dict, not {type(v).__name__}")


def _toml(d):
    """The TOML text of a sweep given as a dict: top-level keys, [metrics], [[vary]]."""
    lines, tables = [], []
    for k, v in d.items():
        if isinstance(v, dict) and k == "metrics":
            tables.append(f"[{k}]\n" + "".join(f"{a} = {_toml_value(b)}\n" for a, b in v.items()))
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
            for x in v:
                tables.append(f"[[{k}]]\n" + "".join(f"{a} = {_toml_value(b)}\n"
                                                     for a, b in x.items()))
        else:
            lines.append(f"{k} = {_toml_value(v)}\n")
    return "".join(lines) + "".join(tables)


def sweep(file_or_dict, jobs=1, case_timeout=0.0, base_dir=None):
    """Every case of a sweep (a kron-sweep/1 file, or the same as a dict) as a pandas
    DataFrame indexed by case: the axes' values, status, error and the metrics
    (docs/formats.md). jobs threads run the cases, each in a context of its own; a dict's
    scenario path resolves against base_dir (default: the working folder).

        kron.sweep({"format": "kron-sweep/1", "scenario": "networks/ieee37/dapi.toml",
                    "vary": [{"load": "scale", "values": [0.8, 1.0, 1.2]}]})
    """
    import io
    import pandas
    if isinstance(file_or_dict, dict):
        header, rows = _kron._sweep(_toml(file_or_dict), True, _os.fspath(base_dir or _os.getcwd()),
                                    jobs, case_timeout)
    else:
        header, rows = _kron._sweep(_os.fspath(file_or_dict), False, "", jobs, case_timeout)
    columns = header.split(",")
    axes = columns[1:columns.index("status")]
    table = pandas.read_csv(io.StringIO("\n".join([header] + rows) + "\n"),
                            dtype={"status": str, "error": str}, keep_default_na=False,
                            float_precision="round_trip",
                            na_values={c: [""] for c in columns if c not in axes + ["status", "error"]})
    return table.set_index("case")
