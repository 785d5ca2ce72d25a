"""drillsim from Python: run studies in notebooks and scripts, and prototype a friction law without C++.

A study runs through the same C++ code as ``drillsim run``, so the same config and seed give the same bits::

    import drillsim
    study = drillsim.Study.from_toml("configs/quickstart.toml")
    study.set("solver.samples", 200)
    result = study.run(threads=2)
    result.summary["base"]["response_variance_z"]

See docs/python.md for the whole API, the cost of a Python law and the limitations.
"""
import json
import os
import sys
from pathlib import Path

from . import _core, _toml
from ._errors import ConfigError, PluginError, RunError
from ._paths import PLUGIN_DIR as _PLUGIN_DIR_RELATIVE

__all__ = ["Study", "Result", "FrictionLaw", "BitRockLaw", "RandomInput", "ConfigError", "PluginError", "RunError", "plugins", "plugin",
           "version"]

version = _core.version
_BUILTIN = str((Path(__file__).resolve().parent / _PLUGIN_DIR_RELATIVE).resolve())


def plugins(kind=None, config=None):
    """The plugin catalogue: a list of dicts (name, kind, version, summary, path, parameters with type, unit,
    default, minimum, maximum and doc; slots for solvers), as ``drillsim plugins --json`` prints its "plugins".

    kind: only this kind ("friction_law", "solver", ...). config: also search that config's [plugins] paths.
    """
    return json.loads(_core.catalogue_json(_BUILTIN, str(config or ""), "", kind or ""))["plugins"]


def plugin(name, kind=None, config=None):
    """One plugin's catalogue entry (a dict, see plugins(): parameters with type, unit, default, minimum, maximum
    and doc); raises PluginError naming the nearest valid name. kind: when two kinds share the name."""
    found = json.loads(_core.catalogue_json(_BUILTIN, str(config or ""), name, kind or ""))["plugins"]
    if len(found) > 1:
        raise PluginError(f"'{name}' names {len(found)} plugins ({', '.join(p['kind'] for p in found)}): "
                          f"give kind=")
    return found[0]


def _typed_parameters(parameters):
    """{name: (unit, default)} with the default's type (float, int, str) as the key's type, checked."""
    typed = {}
    for key, (unit, default) in (parameters or {}).items():
        if not isinstance(default, (str, int, float)) or isinstance(default, bool):
            raise TypeError(f"parameter '{key}': the default must be a float, int or str, got {default!r}")
        typed[str(key)] = (str(unit), default)
    return typed


class FrictionLaw:
    """A friction law written in Python, usable wherever a friction_law plugin is (``Study.set_law``).

    kinetic(speed, static_coefficient, parameters) is called with a block of contact points (or samples):
    ``speed`` a float64 numpy array of sliding-speed magnitudes (>= 0; rad/s or m/s as the model defines it),
    ``static_coefficient`` None or an array of per-point static coefficients (a random mu1), ``parameters`` a dict
    of the config table's numbers. It returns the kinetic coefficient (an array of the same length), or a tuple
    (coefficient, derivative d coefficient / d speed) -- a solver that needs the slope refuses a law without it.

    The config table keeps its keys: ``parameters`` declares them as {name: (unit, default)} besides the two every
    law has, static_coefficient (1) and stick_tolerance (rad/s). ``calls`` and ``seconds`` count the calls of the
    runs so far and the wall time inside them (GIL wait included).
    """

    def __init__(self, name, kinetic, static_coefficient=0.3, stick_tolerance=0.059, parameters=None, doc=""):
        if not callable(kinetic):
            raise TypeError("kinetic must be callable: kinetic(speed, static_coefficient, parameters)")
        self.name = str(name)
        self.kinetic = kinetic
        self.doc = doc or f"friction law '{name}' written in Python"
        self.parameters = {"static_coefficient": ("1", float(static_coefficient)),
                           "stick_tolerance": ("rad/s", float(stick_tolerance))}
        for key, spec in (parameters or {}).items():
            unit, default = spec
            self.parameters[str(key)] = (str(unit), float(default))
        self.calls = 0
        self.seconds = 0.0

    kind = "friction_law"

    def schema(self):
        """The law's parameters as (name, unit, default, doc) tuples, the schema the config is checked against."""
        return [(key, unit, default, f"{self.name} parameter ({unit})") for key, (unit, default) in
                self.parameters.items()]

    def __repr__(self):
        return f"FrictionLaw({self.name!r}, parameters={list(self.parameters)})"


class BitRockLaw:
    """A bit-rock law written in Python, usable wherever a bit_rock_law plugin is (``Study.set_law("bit_rock", ...)``).

    evaluate(state, parameters) is called once per block of samples and returns a dict of float64 arrays, one
    value per sample. ``state`` is a dict: ``time`` (s) and ``top_speed`` (rad/s) floats, ``count``, the arrays
    the solver gives -- ``depth_of_cut`` (m/rev), ``axial_velocity`` (m/s), ``angular_velocity`` (rad/s, the bit
    relative to the rock; the resisting torque's sign follows its sign bit), ``applied_weight_on_bit`` (N),
    ``sticking`` (uint8) -- and, when a friction law is wired, ``friction_coefficient`` and ``friction_slope``
    (that law's kinetic coefficient and d/d speed at |angular_velocity|) and ``static_coefficient`` (per sample).
    ``state["requested"]`` names the outputs the solver needs, among weight_on_bit (N), torque_on_bit (N m),
    weight_on_bit_slope (N/m), torque_on_bit_slope (N m/m), torque_on_bit_speed_slope (N m s/rad) and
    static_torque_capacity (N m): each must be in the returned dict, or the run stops with a ValueError.

    harmonic(top_speed, parameters) -> (mean, amplitude, angular_frequency), optional: the periodic cutting torque
    a solver with ``stick_cutting_torque = "harmonic"`` needs (eq 3.5). ``parameters`` declares the config
    table's keys as {name: (unit, default)}; the default's type (float, int, str) is the key's type.
    ``calls`` and ``seconds`` count the calls of the runs so far and the wall time inside them.
    """

    kind = "bit_rock_law"

    def __init__(self, name, evaluate, harmonic=None, parameters=None, doc=""):
        if not callable(evaluate):
            raise TypeError("evaluate must be callable: evaluate(state, parameters) -> dict of arrays")
        if harmonic is not None and not callable(harmonic):
            raise TypeError("harmonic must be None or callable: harmonic(top_speed, parameters)")
        self.name = str(name)
        self.kinetic = evaluate  # the attribute the C++ side calls, as for FrictionLaw
        self.evaluate = evaluate
        self.harmonic = harmonic
        self.doc = doc or f"bit-rock law '{name}' written in Python"
        self.parameters = _typed_parameters(parameters)
        self.calls = 0
        self.seconds = 0.0

    schema = FrictionLaw.schema

    def __repr__(self):
        return f"BitRockLaw({self.name!r}, parameters={list(self.parameters)})"


class RandomInput:
    """A random input written in Python, usable wherever a random_input plugin is
    (``Study.set_law("excitation", drillsim.RandomInput(...))``, or any other random-input table).

    draw(state, parameters) is called once per block of samples and step and returns the block's values: a float64
    array of ``state["count"]`` numbers. It must not draw randomness of its own -- numpy's generators would make
    the results depend on the thread and block layout. It transforms the counter-based variates drillsim hands it
    instead, each a pure function of (seed, stream, sample, step), so the results are the same bits for any thread
    count and block size:

    ``state["normals"]``: a (normals, count) float64 array of standard normals, row j the draw j of
    drillsim/random_block.hpp (row 0 is what the C++ white_noise plugin transforms);
    ``state["uniforms"]``: a (uniforms, count) array on the open interval (0, 1), row j the first word of
    drillsim/random.hpp's uniforms() at draw j (row 0 is what the C++ uniform plugin transforms);
    ``state["state"]``: for state_size > 0, a writable (count, state_size) view of the samples' carried state
    (zero before step 0; steps come in order 0, 1, 2, ... for each sample), valid during the call only;
    and the floats/ints ``time`` (s, step * dt), ``step``, ``dt`` (s; for a field along measured depth the
    element length, m), ``first_sample`` and ``count``.

    mean and variance: the exact mean and variance of one value (for a process: of the stationary marginal at this
    dt), numbers or callables (dt, parameters) -> float; solvers read them (e.g. to recognise white noise by its
    variance 2 pi S0 / dt), so they are required. process: a process in time (a value per step) or a random variable
    (one value per sample, drawn at step 0). ``parameters`` declares the config table's keys as
    {name: (unit, default)}; the default's type (float, int, str) is the key's type. ``calls`` and ``seconds``
    count the calls of the runs so far and the wall time inside them (GIL wait included).
    """

    kind = "random_input"

    def __init__(self, name, draw, mean, variance, unit="1", process=True, normals=1, uniforms=0, state_size=0,
                 parameters=None, doc=""):
        if not callable(draw):
            raise TypeError("draw must be callable: draw(state, parameters) -> array of state['count'] values")
        for label, value in (("mean", mean), ("variance", variance)):
            if not callable(value) and not isinstance(value, (int, float)):
                raise TypeError(f"{label} must be a number or callable(dt, parameters) -> float, got {value!r}")
        for label, value in (("normals", normals), ("uniforms", uniforms), ("state_size", state_size)):
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise TypeError(f"{label} must be an int >= 0, got {value!r}")
        if state_size > 0 and not process:
            raise ValueError("a random variable (process=False) carries no state: state_size must be 0")
        self.name = str(name)
        self.kinetic = draw  # the attribute the C++ side calls, as for the laws
        self.draw = draw
        self.mean = mean
        self.variance = variance
        self.unit = str(unit)
        self.process = bool(process)
        self.normals = normals
        self.uniforms = uniforms
        self.state_size = state_size
        self.harmonic = None
        self.doc = doc or f"random input '{name}' written in Python"
        self.parameters = _typed_parameters(parameters)
        self.calls = 0
        self.seconds = 0.0

    schema = FrictionLaw.schema

    def __repr__(self):
        return f"RandomInput({self.name!r}, parameters={list(self.parameters)})"


_LAW_KINDS = {"friction": FrictionLaw, "friction_law": FrictionLaw, "bit_rock": BitRockLaw,
              "bit_rock_law": BitRockLaw}


def _toml_literal(value):
    """A set() value as --set text: a str is passed as typed (the CLI's rule), anything else written as TOML."""
    return value if isinstance(value, str) else _toml.value(value)


class Study:
    """A study config held in memory, to check, change and run (see from_toml and from_dict)."""

    def __init__(self, file, text=None):
        self._file = str(file)
        self._text = text
        self._sets = []
        self._laws = {}
        self.seed = None
        self.cases = []

    @classmethod
    def from_toml(cls, path_or_text, base_dir=None):
        """A study from a TOML file (a path) or from TOML text.

        Text is told apart from a path by a newline or a '[' in it. Text's relative paths ([plugins] paths, file
        parameters) start from base_dir (default: the working folder), and its errors name
        <base_dir>/<string>.toml.
        """
        if isinstance(path_or_text, os.PathLike) or ("\n" not in path_or_text and "[" not in path_or_text):
            path = Path(path_or_text)
            if not path.is_file():
                raise FileNotFoundError(f"no study config at '{path}'")
            return cls(path)
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        return cls(base.resolve() / "<string>.toml", str(path_or_text))

    @classmethod
    def from_dict(cls, tree, base_dir=None):
        """A study from a dict shaped like the TOML file ({"study": {...}, "solver": {...}, ...}).

        It is written as TOML (see ``toml_text``) and read as from_toml reads text; errors name <dict>.toml.
        """
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        return cls(base.resolve() / "<dict>.toml", _toml.dumps(tree))

    @property
    def toml_text(self):
        """The config's TOML text (read from the file for a study from a file)."""
        return self._text if self._text is not None else Path(self._file).read_text()

    @property
    def overrides(self):
        """The set() overrides so far, as --set arguments."""
        return list(self._sets)

    def set(self, path, value):
        """Overrides one value, as ``drillsim run --set path=value`` does (e.g. set("solver.samples", 200)).

        A str is taken as typed on the command line (a bare word is a string, "[1, 2]" an array); numbers, bools
        and lists are written as TOML. A bad path or value is reported by check() and run(). Returns the study.
        """
        self._sets.append(f"{path}={_toml_literal(value)}")
        return self

    def set_law(self, table, law):
        """Uses a Python law for a config table: set_law("friction", drillsim.FrictionLaw(...)),
        set_law("bit_rock", drillsim.BitRockLaw(...)) or set_law("excitation", drillsim.RandomInput(...)) (any
        random-input table: "excitation", "random.friction", ...).

        The table's plugin becomes the law (an override `<table>.plugin = law.name`); its other keys must be among
        the law's parameters, and the solver's slot must take the law's kind (checked as for a plugin). Returns
        the study.
        """
        kind = table.split(".")[-1]
        expected = _LAW_KINDS.get(kind)
        if expected is None and not isinstance(law, (FrictionLaw, BitRockLaw, RandomInput)):
            raise TypeError(f"set_law('{table}', ...) takes a drillsim.FrictionLaw, BitRockLaw or RandomInput, got "
                            f"{type(law).__name__}")
        if expected is not None and not isinstance(law, expected):
            raise TypeError(f"set_law('{table}', ...) takes a drillsim.{expected.__name__}, got {type(law).__name__}")
        self._laws[law.name] = law
        return self.set(f"{table}.plugin", law.name)

    def _request(self):
        request = _core._Request()
        request.builtin = _BUILTIN
        request.file = self._file
        request.text = self._text
        request.sets = list(self._sets)
        request.seed = self.seed
        request.cases = list(self.cases)
        return request

    def check(self):
        """Validates the study as ``drillsim check`` does: raises ConfigError (every problem, with file, line,
        column, key and message) or PluginError; returns a dict (study, cases, runs, seed, warnings, notes,
        resolved_toml)."""
        return _core.check(self._request(), list(self._laws.values()))

    def run(self, threads=None, out=None, progress=True, force=False, sample_block=64, strict=False):
        """Runs the study; the same config and seed give the CLI's bits, for any thread count.

        threads: worker threads (default all cores). out: also write the results folder there, as
        ``drillsim run --out`` does (default: nothing is written). progress: a bar (tqdm when installed,
        plain text otherwise), False for none, or a callable(label, fraction). The GIL is released while the run
        computes; Ctrl-C raises KeyboardInterrupt and leaves no results folder. Returns a Result.
        """
        callback = _progress_callback(progress)
        try:
            raw = _core.run(self._request(), list(self._laws.values()), int(threads or 0),
                            str(out) if out is not None else "", bool(force), int(sample_block), bool(strict),
                            callback)
        finally:
            if hasattr(callback, "close"):
                callback.close()
        return Result(raw)

    def __repr__(self):
        return f"Study({self._file!r}, overrides={self._sets})"


class _TextProgress:
    """A plain progress line on stderr (redrawn in place), for when tqdm is not installed."""

    def __init__(self):
        self.label = None

    def __call__(self, label, fraction):
        if label == "done":
            return
        self.label = label
        sys.stderr.write(f"\r{label[:40]:40s} {100 * fraction:5.1f} %")
        sys.stderr.flush()

    def close(self):
        if self.label is not None:
            sys.stderr.write("\n")


class _TqdmProgress:
    """One tqdm bar per stage (tqdm.auto: a widget in Jupyter, text in a terminal)."""

    def __init__(self, tqdm):
        self.tqdm = tqdm
        self.bar = None
        self.label = None

    def __call__(self, label, fraction):
        if label == "done":
            return
        if label != self.label:
            self.close()
            self.label = label
            self.bar = self.tqdm(total=1000, desc=label, leave=False)
        self.bar.n = int(1000 * fraction)
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _progress_callback(progress):
    if progress is False or progress is None:
        return None
    if callable(progress):
        return progress
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _TextProgress()
    return _TqdmProgress(tqdm)


class Result:
    """What a run produced.

    summary: summary.json as a dict ({case: {quantity: value}}, sweeps under "sweep", comparisons).
    tables: {name: table}; a table is a pandas DataFrame when pandas is installed (units in ``df.attrs["units"]``),
    else a dict of numpy arrays with a ``units`` dict attribute. A sweep's tables have the swept values as their
    first columns, one table per quantity over all points.
    arrays: {name: numpy array}; ``arrays.units`` / ``arrays.dimensions`` / ``arrays.docs`` map names to units,
    dimension names and descriptions. folder: the results folder (a Path) when run(out=...) wrote one, else None.
    warnings: the run's warnings. seed: the master seed used.
    """

    def __init__(self, raw):
        self.summary = json.loads(raw["summary_json"]) if raw["summary_json"] else {}
        self.folder = Path(raw["folder"]) if raw["folder"] else None
        self.files = list(raw["files"])
        self.warnings = list(raw["warnings"])
        self.seed = raw["seed"]
        self.tables = {t["name"]: _make_table(t) for t in raw["tables"]}
        self.arrays = _Arrays(raw["arrays"])

    def __repr__(self):
        return (f"Result(cases={list(self.summary)}, tables={len(self.tables)}, arrays={len(self.arrays)}, "
                f"folder={self.folder})")


class _ColumnDict(dict):
    """A table as {column: numpy array} when pandas is missing; ``units`` maps a column to its unit."""

    units = None
    doc = ""


def _make_table(raw):
    units = {name: unit for name, unit, _ in raw["columns"]}
    try:
        import pandas
    except ImportError:
        table = _ColumnDict((name, values) for name, _, values in raw["columns"])
        table.units = units
        table.doc = raw["doc"]
        return table
    frame = pandas.DataFrame({name: values for name, _, values in raw["columns"]})
    frame.attrs["units"] = units
    frame.attrs["doc"] = raw["doc"]
    return frame


class _Arrays(dict):
    """{name: numpy array} with ``units``, ``dimensions``, ``docs`` and ``attributes`` mappings by name."""

    def __init__(self, raw):
        super().__init__((a["name"], a["data"]) for a in raw)
        self.units = {a["name"]: a["unit"] for a in raw}
        self.dimensions = {a["name"]: list(a["dimensions"]) for a in raw}
        self.docs = {a["name"]: a["doc"] for a in raw}
        self.attributes = {a["name"]: dict(a["attributes"]) for a in raw}
