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

__all__ = ["Error", "Network", "Scenario", "Study", "Result", "plugins", "plugin_failures",
           "load_plugin"]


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
