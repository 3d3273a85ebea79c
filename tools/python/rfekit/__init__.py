"""rfekit: crane motion planning by dynamic optimisation on RFE boom models (docs/python.md).

    import rfekit
    model = rfekit.load_model("examples/onshore.toml")   # or a TOML string; default_model()
    model.set("load.mass", 7000)                          # checked like a model file
    run = rfekit.simulate(model, boom="modal", modes=3)   # run.t, run.rope_force, run.objective
    study = rfekit.optimize(model, threads=2)             # study.drives["torque"](t), ...

Units are SI throughout (each channel's unit is in ``run.units``). Bad input raises ValueError
with the message of the command line (file:line:col for model and drive files); a run that fails
raises RuntimeError; Ctrl-C stops a run after its current integration step (KeyboardInterrupt).
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from . import _rfekit

__all__ = [
    "Model", "ModesResult", "Run", "OptimizeResult", "MapQueryResult", "DriveFunction",
    "load_model", "default_model", "modes", "simulate", "verify", "optimize", "map_query",
    "method_names",
]

Model = _rfekit.Model
DriveFunction = _rfekit.DriveFunction
PathLike = Union[str, os.PathLike]


def _is_toml_text(text: str) -> bool:
    # A model's text has a line break or an assignment; a path has neither (a missing file is
    # then reported as one, not as TOML).
    return "\n" in text or "=" in text


def load_model(path_or_toml: PathLike, *, source_name: str = "<string>") -> Model:
    """A model file (path), or the text of one (a string holding a line break or '=').

    Raises ValueError with the CLI's message (file:line:col, key, expected, found) when invalid.
    """
    if isinstance(path_or_toml, os.PathLike):
        return _rfekit.load_file(os.fspath(path_or_toml))
    if not isinstance(path_or_toml, str):
        raise TypeError(f"load_model: expected a path or a TOML string, got {type(path_or_toml).__name__}")
    if _is_toml_text(path_or_toml) and not os.path.exists(path_or_toml):
        return _rfekit.load_string(path_or_toml, source_name)
    return _rfekit.load_file(path_or_toml)


def default_model() -> Model:
    """The built-in model (examples/onshore.toml embedded at build time; source 'built-in')."""
    return _rfekit.builtin_model()


def method_names() -> List[str]:
    """The optimisers ``optimize(method=...)`` accepts."""
    return list(_rfekit.method_names())


def _short(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"array(shape={value.shape})"
    if isinstance(value, dict):
        keys = list(value)
        more = f", ... ({len(keys)} keys)" if len(keys) > 6 else ""
        return "{" + ", ".join(keys[:6]) + more + "}"
    if isinstance(value, float):
        return f"{value:.6g}"
    return repr(value)


class _Repr:
    """A dataclass __repr__ that shows arrays by shape and dicts by their keys."""

    def __repr__(self) -> str:
        fields = (f for f in dataclasses.fields(self) if f.repr)
        return f"{type(self).__name__}(" + ", ".join(
            f"{f.name}={_short(getattr(self, f.name))}" for f in fields) + ")"


@dataclasses.dataclass(repr=False)
class ModesResult(_Repr):
    """Clamped bending modes of the boom (``rfekit modes``)."""

    frequencies_hz: np.ndarray  # (K,) Hz, ascending
    omega: np.ndarray           # (K,) rad/s
    shapes: np.ndarray          # (n, K) rad: sde rotations per unit modal coordinate
    elements: int               # n sdes
    length: float               # m, the boom's length
    method: str                 # "dense" or "sparse"


def modes(model: Optional[Model] = None, *, elements: Optional[int] = None, modes: int = 6,
          method: str = "auto") -> ModesResult:
    """The ``modes`` lowest clamped modes of the model's boom (``rfekit modes``)."""
    d = _rfekit.modes(model if model is not None else default_model(), elements, modes, method)
    return ModesResult(**d)


@dataclasses.dataclass(repr=False)
class Run(_Repr):
    """One simulated drive (``rfekit simulate``/``verify``, or a run of a study).

    ``t`` (s) and one array per output channel (``channels[name]``, also ``run.<name>``), each
    of shape (N,), in the unit ``units[name]``; ``constraints[name]`` is a dict with value,
    limit, kind ('<=' or '>='), satisfied and unit; ``summary`` is the CLI's summary.json.
    """

    name: str
    model: str
    ok: bool
    objective_name: str
    objective: float
    feasible: bool
    constraints: Dict[str, Dict[str, Any]]
    metrics: Dict[str, float]
    t: np.ndarray
    channels: Dict[str, np.ndarray]
    drives: Dict[str, DriveFunction]
    units: Dict[str, str] = dataclasses.field(default_factory=dict, repr=False)
    summary: Optional[Dict[str, Any]] = dataclasses.field(default=None, repr=False)
    decision: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))
    variant: str = ""
    dof: int = 0
    steps: int = 0
    integrator: str = ""
    checks: Dict[str, Dict[str, Any]] = dataclasses.field(default_factory=dict, repr=False)
    descriptions: Dict[str, str] = dataclasses.field(default_factory=dict, repr=False)
    drive_units: Dict[str, str] = dataclasses.field(default_factory=dict, repr=False)
    objective_time: float = float("nan")
    valid: bool = False
    warnings: List[str] = dataclasses.field(default_factory=list)
    wall_seconds: float = float("nan")

    def __getattr__(self, name: str) -> np.ndarray:
        channels = self.__dict__.get("channels", {})
        if name in channels:
            return channels[name]
        raise AttributeError(f"{type(self).__name__} has no attribute or output channel {name!r}")

    def __dir__(self):
        return list(super().__dir__()) + list(self.__dict__.get("channels", {}))


def _run(d: Optional[dict]) -> Optional[Run]:
    if d is None:
        return None
    d = dict(d)
    d.pop("message", None)
    return Run(**d)


@dataclasses.dataclass(repr=False)
class OptimizeResult(_Repr):
    """The study (``rfekit optimize``): the optimum on the reduced model and its replay.

    ``decision`` is the full nodal decision of the optimum, ``drives[name]`` its drive functions
    (callables of t in s, also on numpy arrays) and ``drive_arrays(t)`` their values;
    ``verification`` the replay on the full model (None with verify=False). ``failed_checks``
    lists the checks the result fails (``optimum_feasible``, ``verification_feasible``,
    ``verification_agreement``: each a dict with ``check``, ``message`` and ``cause``); where the
    command line exits with code 3, ``checks_passed`` is False: do not use such a result as an
    optimum.
    """

    objective_name: str
    initial_objective: float
    objective: float
    feasible: bool
    constraints: Dict[str, Dict[str, Any]]
    verification: Optional[Run]
    relative_difference: float
    agreement: float
    decision: np.ndarray
    variable_names: List[str]
    drives: Dict[str, DriveFunction]
    method: str
    variant: str
    evaluations: int
    summary: Dict[str, Any]
    initial: Run = dataclasses.field(repr=False)
    optimal: Run = dataclasses.field(repr=False)
    rigid_optimal: Optional[Run] = dataclasses.field(repr=False, default=None)
    drive_csv: str = dataclasses.field(repr=False, default="")
    wall_seconds: float = float("nan")
    failed_checks: List[Dict[str, str]] = dataclasses.field(default_factory=list)

    @property
    def checks_passed(self) -> bool:
        """True when every check passed (the command line's exit code 0, not 3)."""
        return not self.failed_checks

    def drive_arrays(self, t: np.ndarray) -> Dict[str, np.ndarray]:
        """Every drive's values at the times ``t`` (s), in its channel's unit."""
        t = np.asarray(t, dtype=float)
        return {name: f(t) for name, f in self.drives.items()}

    def write_drive_csv(self, path: PathLike) -> None:
        """drive.csv of the optimum (as ``rfekit optimize`` writes it; ``verify`` reads it)."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.drive_csv)


def simulate(model: Optional[Model] = None, *, boom: str = "modal", modes: Optional[int] = None,
             drive: Optional[PathLike] = None, dt: Optional[float] = None, variant: str = "",
             elements: Optional[int] = None, integrator: str = "default") -> Run:
    """One simulation (``rfekit simulate``): the model's initial drive, or a drive CSV.

    boom: 'rigid', 'modal' (``modes`` m, default 3; 0 = rigid) or 'full'; dt: the RK4 step in s
    (default: the model's integration.dt); integrator: 'default' (RK4 for reduced forms, CVODE
    for the full one), 'rk4', 'dopri5' or 'cvode'.
    """
    d = _rfekit.simulate(model if model is not None else default_model(), boom, modes, elements,
                         variant, os.fspath(drive) if drive is not None else "", dt, integrator,
                         "simulate")
    return _run(d)


def verify(model: Optional[Model] = None, drive: Union[PathLike, OptimizeResult, None] = None, *,
           elements: Optional[int] = None, variant: str = "") -> Run:
    """A drive replayed on the full model (``rfekit verify``): a drive CSV, or an optimisation's
    optimum (its decision, on the model's nodes)."""
    model = model if model is not None else default_model()
    if drive is None:
        raise ValueError("verify: a drive is required (a drive CSV path or an OptimizeResult)")
    if isinstance(drive, OptimizeResult):
        return _run(_rfekit.verify_decision(model, variant or drive.variant, drive.decision, elements))
    d = _rfekit.simulate(model, "full", None, elements, variant, os.fspath(drive), None, "default",
                         "verify")
    return _run(d)


def optimize(model: Optional[Model] = None, *, method: str = "", starts: int = 1, seed: int = 1,
             threads: int = 1, max_evaluations: Optional[int] = None, variant: str = "",
             boom: str = "modal", modes: Optional[int] = None, initial_step: float = 0.1,
             penalty_weight: float = 100.0, elements: Optional[int] = None,
             drive: Optional[PathLike] = None, rigid: bool = True,
             verify: bool = True, verify_tolerance: float = 0.05) -> OptimizeResult:
    """The study (``rfekit optimize``): optimise the drive on the reduced model (boom 'modal'
    with ``modes`` m, default 3, or 'rigid'), replay the optimum on the full model (``verify``),
    and, with ``rigid``, also optimise on the rigid boom (the paper's curve II).

    method: one of method_names() ('' = the crane's suggestion); max_evaluations: the budget per
    start (None = the crane's suggestion); results do not depend on ``threads``;
    verify_tolerance: the relative difference of the objective between the reduced and the full
    model that passes the verification_agreement check (0.05 = the CLI's default 5 %).
    """
    d = _rfekit.optimize(model if model is not None else default_model(), variant, boom, modes,
                         method, starts, seed, threads, max_evaluations, initial_step,
                         penalty_weight, elements, os.fspath(drive) if drive is not None else "",
                         rigid, verify, verify_tolerance)
    optimal = _run(d["optimal"])
    return OptimizeResult(
        objective_name=optimal.objective_name,
        initial_objective=d["initial"]["objective"],
        objective=optimal.objective,
        feasible=optimal.feasible,
        constraints=optimal.constraints,
        verification=_run(d["verification"]),
        relative_difference=d["relative_difference"],
        agreement=d["agreement"],
        decision=d["decision"],
        variable_names=list(d["variable_names"]),
        drives=optimal.drives,
        method=d["method"],
        variant=d["variant"],
        evaluations=d["evaluations"],
        summary=d["summary"],
        initial=_run(d["initial"]),
        optimal=optimal,
        rigid_optimal=_run(d["rigid_optimal"]),
        drive_csv=d["drive_csv"],
        wall_seconds=d["wall_seconds"],
        failed_checks=[dict(c) for c in d["summary"]["result_checks"]["failed"]],
    )


@dataclasses.dataclass(repr=False)
class MapQueryResult(_Repr):
    """A query of a map of base functions (``rfekit map query``): the drive interpolated between
    the optima around ``point``, run on the map's reduced model at that point.

    ``nodes`` lists the surrounding grid nodes (``node``, ``point``, ``weight``, ``objective``
    of the node's optimum, ``feasible``); ``interpolated`` is the run of the interpolated drive,
    ``refined`` (with refine=True) the optimum found from it. ``failed_checks`` holds
    ``interpolated_feasible`` (or ``refined_feasible``) when the drive to use violates a
    constraint; where the command line exits with code 3, ``checks_passed`` is False.
    """

    point: Dict[str, float]
    objective_name: str
    objective: float
    feasible: bool
    nodes: List[Dict[str, Any]]
    decision: np.ndarray
    drives: Dict[str, DriveFunction]
    interpolated: Run = dataclasses.field(repr=False)
    refined: Optional[Run] = dataclasses.field(repr=False, default=None)
    variant: str = ""
    summary: Dict[str, Any] = dataclasses.field(repr=False, default_factory=dict)
    drive_csv: str = dataclasses.field(repr=False, default="")
    refined_drive_csv: Optional[str] = dataclasses.field(repr=False, default=None)
    failed_checks: List[Dict[str, str]] = dataclasses.field(default_factory=list)

    @property
    def checks_passed(self) -> bool:
        """True when the drive to use satisfies every constraint (the command line's exit 0)."""
        return not self.failed_checks

    def write_drive_csv(self, path: PathLike) -> None:
        """drive.csv of the interpolated drive (as ``rfekit map query`` writes it)."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.drive_csv)


def map_query(path: PathLike, at: Optional[Dict[str, float]] = None, *, refine: bool = False,
              threads: int = 1, **axes: float) -> MapQueryResult:
    """The drive of a map of base functions (``rfekit map build``) at a point, simulated.

    The point gives a value for every axis of the map, as a dict ``at`` keyed by the axes'
    model-file keys, as keywords, or both::

        q = rfekit.map_query("map.h5", {"load.mass": 9000, "deck.heave_amplitude": 0.75})
        q = rfekit.map_query("map.h5", load_mass=9000, deck_heave_amplitude=0.75)

    A keyword names an axis with its dots written as underscores (when exactly one axis fits).
    refine: also optimise afresh from the interpolated drive (``--refine``); threads: its
    worker threads. A point outside the grid or a missing axis raises ValueError naming the axis.
    """
    point: Dict[str, float] = {k: float(v) for k, v in (at or {}).items()}
    if axes:
        names = list(_rfekit.map_axes(os.fspath(path)))
        for keyword, value in axes.items():
            matches = [n for n in names if n == keyword or n.replace(".", "_") == keyword]
            if len(matches) != 1:
                raise ValueError(f"map_query: {keyword!r} names no axis of the map "
                                 f"(its axes: {', '.join(names)})" if not matches else
                                 f"map_query: {keyword!r} fits several axes: {', '.join(matches)}")
            if matches[0] in point:
                raise ValueError(f"map_query: {matches[0]} is given twice")
            point[matches[0]] = float(value)
    d = _rfekit.map_query(os.fspath(path), point, refine, threads)
    interpolated = _run(d["interpolated"])
    interpolated.variant = d["variant"]
    refined = _run(d["refined"])
    if refined is not None:
        refined.variant = d["variant"]
    return MapQueryResult(
        point=dict(d["point"]),
        objective_name=d["objective_name"],
        objective=interpolated.objective,
        feasible=interpolated.feasible,
        nodes=[dict(n) for n in d["nodes"]],
        decision=d["decision"],
        drives=interpolated.drives,
        interpolated=interpolated,
        refined=refined,
        variant=d["variant"],
        summary=d["summary"],
        drive_csv=d["drive_csv"],
        refined_drive_csv=d["refined_drive_csv"],
        failed_checks=[dict(c) for c in d["summary"]["result_checks"]["failed"]],
    )
