"""hevco: co-design of parallel hybrid electric vehicles, with the Rust core doing all the work.

Sizes the engine, motor and battery of a parallel HEV and tunes its energy-management
low-pass-filter time constant τ with nested ant-colony optimisation (ACO_R), after *Application of
Ant Colony Optimization for Co-Design of Hybrid Electric Vehicles*.

The functions mirror the ``hevco`` command line:

- :func:`simulate` — one design over a drive cycle; ``.summary`` is the ``hevco simulate --json``
  object, ``.trace`` converts to numpy arrays or a pandas DataFrame;
- :func:`optimize` — the nested co-design study; returns ``result.json`` of ``hevco optimize``;
- :func:`sweep` — a full-factorial grid of sizes, each with its own τ search (``hevco sweep``);
- :class:`Acor` — ACO_R ask/tell and ``minimize(fn)`` for any Python objective;
- :class:`Study` — the outer loop as ask/tell (what :mod:`hevco.ray` distributes);
- :func:`validate` — predicted against measured cars (``hevco validate --json``).

Every computation runs in Rust with the GIL released. Bad input raises ``ValueError`` with the
CLI's one-line message (without its ``error:`` prefix).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from typing import Any, Callable, Optional, Union

from . import _hevco
from ._hevco import Acor, Evaluation, StudyState, acor_minimize

__all__ = [
    "Acor",
    "Evaluation",
    "SimResult",
    "Study",
    "StudyState",
    "Trace",
    "acor_minimize",
    "optimize",
    "simulate",
    "sweep",
    "tune",
    "validate",
    "DESIGN_KEYS",
    "TRACE_COLUMNS",
]

__version__: str = _hevco.__version__

#: Keys of a design dict: engine kW, battery kWh, motor kW, low-pass-filter τ s.
DESIGN_KEYS = ("ice_kw", "batt_kwh", "em_kw", "tau_s")

#: Columns of :meth:`Trace.to_pandas`, as in the CLI's trace CSV (units in the names).
TRACE_COLUMNS = tuple(_hevco.TRACE_COLUMNS)

PathLike = Union[str, "os.PathLike[str]"]
#: A configuration: ``None`` (the paper's defaults), a TOML file path, TOML text, or a dict shaped
#: like the TOML file (``{"seed": 3, "outer": {"max_evaluations": 100}}``).
ConfigLike = Union[None, PathLike, str, Mapping[str, Any]]
#: A drive cycle: ``"nedc"``, a CSV path (``"udds.csv@0.4"`` gives it weight 0.4 in a mix),
#: ``(time_s, speed_mps)`` or ``(time_s, speed_mps, grade)`` arrays (grade as a fraction), or a
#: mapping / DataFrame with the columns a CSV file takes (``time_s`` or ``time_ms``; ``speed_mps``,
#: ``speed_kmh`` or ``speed_mph``; optionally ``grade`` (fraction) or ``grade_pct``; other columns are
#: ignored with a warning); ``(cycle, weight)``; or a list of these (a weighted mix: weights are
#: shares of distance that sum to 1, or all omitted). ``None``: the config's ``[[cycles]]``, else the
#: NEDC.
CycleLike = Any
#: A grid range: ``"start:stop:step"``, one number, or a ``(start, stop, step)`` tuple.
RangeLike = Union[str, float, int, Sequence[float]]


def _config_kwargs(config: ConfigLike) -> dict:
    if config is None:
        return {}
    if isinstance(config, os.PathLike):
        return {"config_path": os.fspath(config)}
    if isinstance(config, Mapping):
        return {"config_json": json.dumps(dict(config), allow_nan=False)}
    if isinstance(config, str):
        looks_like_toml = "\n" in config or "=" in config or config.lstrip().startswith("[")
        if looks_like_toml and not os.path.exists(config):
            return {"config_text": config}
        return {"config_path": config}
    raise TypeError(
        f"config: got {type(config).__name__}; allowed: None, a path, TOML text or a dict"
    )


def _floats(values: Any) -> list:
    if hasattr(values, "tolist"):
        values = values.tolist()
    return [float(v) for v in values]


def _floats_or_none(values: Any) -> Optional[list]:
    """The values as floats, or ``None`` when they are not all numbers (a ``road_type`` column)."""
    try:
        return _floats(values)
    except (TypeError, ValueError):
        return None


def _samples(cycle: Any, cycle_name: str, weight: float) -> Optional[tuple]:
    """``(name, time_s, speed_mps, grade, weight)`` of an array cycle, ``(name, [(column, values)],
    weight)`` of a mapping / DataFrame cycle."""
    columns = None
    if hasattr(cycle, "columns") and hasattr(cycle, "__getitem__"):  # a pandas DataFrame
        columns = {str(c): cycle[c] for c in cycle.columns}
    elif isinstance(cycle, Mapping):
        columns = dict(cycle)
    if columns is not None:
        # The columns go by name to the CSV reader's rules (units, columns ignored with a warning).
        return (cycle_name, [(str(k), _floats_or_none(v)) for k, v in columns.items()], float(weight))
    if isinstance(cycle, (tuple, list)) and len(cycle) in (2, 3) and all(map(_numbers, cycle)):
        time_s = _floats(cycle[0])
        speed = _floats(cycle[1])
        grade = _floats(cycle[2]) if len(cycle) == 3 else [0.0] * len(time_s)
        return (cycle_name, time_s, speed, grade, float(weight))
    return None


def _numbers(values: Any) -> bool:
    """An array of numbers (numpy array, or a list/tuple whose first item is a number)."""
    if hasattr(values, "dtype") and hasattr(values, "tolist"):
        return True
    if isinstance(values, (list, tuple)):
        return len(values) == 0 or (isinstance(values[0], (int, float)) and not isinstance(values[0], bool))
    return False


def _is_spec(item: Any) -> bool:
    return isinstance(item, (str, os.PathLike))


def _is_weighted(item: Any) -> bool:
    return (
        isinstance(item, tuple)
        and len(item) == 2
        and isinstance(item[1], (int, float))
        and not isinstance(item[1], bool)
        and (_is_spec(item[0]) or _samples(item[0], "", 1.0) is not None)
    )


def _cycle_item(item: Any, cycle_name: str) -> tuple:
    weight = None
    if _is_weighted(item):
        item, weight = item
    if _is_spec(item):
        return (os.fspath(item), None if weight is None else float(weight))
    samples = _samples(item, cycle_name, 1.0 if weight is None else weight)
    if samples is None:
        raise TypeError(
            f"cycle: got {type(item).__name__}; allowed: 'nedc', a CSV path, (time_s, speed_mps[, grade]) "
            "arrays, a mapping/DataFrame with time_s and speed_mps columns, (cycle, weight), or a list of these"
        )
    return samples


def _cycle_kwargs(cycle: CycleLike, cycle_name: str) -> dict:
    """The cycles argument of the compiled Study: a list of ``(spec, weight|None)`` or samples."""
    if cycle is None:
        return {"cycles": []}
    if _is_spec(cycle) or _is_weighted(cycle) or _samples(cycle, cycle_name, 1.0) is not None:
        return {"cycles": [_cycle_item(cycle, cycle_name)]}
    if isinstance(cycle, (list, tuple)):
        return {"cycles": [_cycle_item(c, f"{cycle_name}-{i}") for i, c in enumerate(cycle)]}
    return {"cycles": [_cycle_item(cycle, cycle_name)]}


def _map_path(path: Optional[PathLike]) -> Optional[str]:
    return None if path is None else os.fspath(path)


def _range_text(value: RangeLike) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return repr(value)
    parts = list(value)
    return ":".join(repr(float(v)) if isinstance(v, float) else str(v) for v in parts)


def result_without_history(result: dict) -> dict:
    """``result.json`` of ``hevco optimize``: the study result without its ``history``."""
    return {k: v for k, v in result.items() if k != "history"}


class Trace:
    """The per-step trace of a run.

    ``columns`` holds the CLI trace CSV's columns (kW, %, rpm, mode by name) at full precision,
    ``si`` the raw SI arrays of the Rust ``Trace`` (W, fraction, rad/s, mode code).
    """

    def __init__(self, columns: dict, si: dict):
        self.columns: dict = columns
        self.si: dict = si

    def __len__(self) -> int:
        return len(self.columns["time_s"])

    def to_numpy(self, si: bool = False) -> dict:
        """A dict of numpy arrays (CSV columns, or the SI arrays with ``si=True``)."""
        import numpy as np

        source = self.si if si else self.columns
        return {name: np.asarray(values) for name, values in source.items()}

    def to_pandas(self, si: bool = False):
        """A pandas DataFrame with the CLI trace CSV's columns (or the SI arrays with ``si=True``)."""
        import pandas as pd

        return pd.DataFrame(self.to_numpy(si=si))

    def __repr__(self) -> str:
        return f"Trace({len(self)} steps, columns={list(self.columns)})"


class SimResult:
    """The result of :func:`simulate`: ``summary`` (the ``hevco simulate --json`` object as a dict)
    and ``trace`` (a :class:`Trace`, or ``None`` unless ``trace=True``)."""

    def __init__(self, summary: dict, trace: Optional[Trace]):
        self.summary: dict = summary
        self.trace: Optional[Trace] = trace

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"SimResult({s['cycle']['name']}: {s['fuel_l_per_100km']:.3f} L/100 km, "
            f"SoC {s['soc_initial']:.3f} -> {s['soc_final']:.3f}, all_ok={s['all_ok']})"
        )


class Study:
    """A configured co-design study (config, cycle and maps loaded and validated, as the CLI does).

    The outer loop is exposed as ask/tell so that a driver can hand each outer candidate — a whole
    inner τ search — to another process or machine::

        study = hevco.Study(config, seed=3)
        state = study.start()
        while not study.is_done(state):
            first, xs = study.ask(state)
            evaluations = [study.evaluate(first + j, x) for j, x in enumerate(xs)]  # anywhere
            study.tell(state, evaluations)
        result = study.finish(state)

    Each candidate's inner search is seeded from the study seed and its sizes alone, so the result
    equals ``hevco optimize`` with the same seed wherever the candidates ran. A ``Study`` pickles
    (its inputs travel as text and samples), so it can be shipped to workers.
    """

    def __init__(
        self,
        config: ConfigLike = None,
        *,
        cycle: CycleLike = None,
        engine_map: Optional[PathLike] = None,
        motor_map: Optional[PathLike] = None,
        battery_map: Optional[PathLike] = None,
        seed: Optional[int] = None,
        outer_evaluations: Optional[int] = None,
        inner_evaluations: Optional[int] = None,
        outer_n_ants: Optional[int] = None,
        cycle_name: str = "custom",
        _for_simulate: bool = False,
    ):
        kwargs = _config_kwargs(config)
        kwargs.update(_cycle_kwargs(cycle, cycle_name))
        self._core = _hevco.Study(
            engine_map=_map_path(engine_map),
            motor_map=_map_path(motor_map),
            battery_map=_map_path(battery_map),
            seed=seed,
            outer_evaluations=outer_evaluations,
            inner_evaluations=inner_evaluations,
            outer_n_ants=outer_n_ants,
            for_simulate=_for_simulate,
            **kwargs,
        )

    @classmethod
    def from_portable(cls, text: str) -> "Study":
        """Rebuilds a study from :meth:`portable` (in another process or on another machine)."""
        study = cls.__new__(cls)
        study._core = _hevco.Study.from_portable(text)
        return study

    def portable(self) -> str:
        """The study's inputs (config, cycle samples, map files' text) as JSON text."""
        return self._core.portable()

    def __reduce__(self):
        return (Study.from_portable, (self.portable(),))

    @property
    def seed(self) -> int:
        """The study seed."""
        return self._core.seed

    @property
    def outer_n_ants(self) -> int:
        """Outer candidates per iteration (the size of an ``ask`` batch)."""
        return self._core.outer_n_ants

    @property
    def outer_budget(self) -> int:
        """Outer evaluation budget (``[outer] max_evaluations``)."""
        return self._core.outer_budget

    @property
    def config(self) -> dict:
        """The effective configuration, as a dict."""
        return json.loads(self._core.config_json())

    def config_toml(self) -> str:
        """The effective configuration as TOML (as written into a results folder)."""
        return self._core.config_toml()

    def inputs(self) -> str:
        """Cycle and maps this study runs on, as text."""
        return self._core.inputs()

    def simulate(
        self,
        design: Optional[Mapping[str, float]] = None,
        trace: bool = False,
        ems: Optional[str] = None,
        ecms_s: Optional[float] = None,
        dp_soc_points: Optional[int] = None,
        dp_control_points: Optional[int] = None,
    ) -> SimResult:
        """Simulates one design (keys of :data:`DESIGN_KEYS`; missing keys = the config's design
        and initial τ) over every cycle of the study (one result each under ``summary["mix"]``,
        and the study's weighted fuel), with its mass model and performance requirements, and the
        controller ``ems`` (default the config's ``[controller]``): ``"rule"``
        (the paper's rules, low-pass filter τ), ``"ecms"`` (equivalence factor ``ecms_s``, found
        for charge sustaining when ``None``) or ``"dp"`` (dynamic programming on a
        ``dp_soc_points`` × ``dp_control_points`` grid: the design's fuel lower bound)."""
        design = dict(design or {})
        unknown = sorted(set(design) - set(DESIGN_KEYS))
        if unknown:
            raise ValueError(
                f"design: unknown key `{unknown[0]}`; allowed: {', '.join(DESIGN_KEYS)}"
            )
        summary, columns, si = self._core.simulate(
            trace=trace,
            ems=ems,
            ecms_s=ecms_s,
            dp_soc_points=dp_soc_points,
            dp_control_points=dp_control_points,
            **design,
        )
        return SimResult(json.loads(summary), Trace(columns, si) if columns is not None else None)

    def start(self) -> StudyState:
        """A fresh study state: the outer optimizer seeded from the study seed."""
        return self._core.start()

    def check_state(self, state: StudyState) -> None:
        """Raises ValueError unless ``state`` belongs to this study (same config, cycle, maps)."""
        self._core.check_state(state)

    def is_done(self, state: StudyState) -> bool:
        """True when the outer search has finished."""
        return self._core.is_done(state)

    def ask(self, state: StudyState) -> tuple:
        """The next batch: ``(first_index, [[ice_kw, batt_kwh, em_kw], ...])``; candidate ``j`` of
        the batch has index ``first_index + j``. Empty when done."""
        return self._core.ask(state)

    def evaluate(self, index: int, x: Sequence[float]) -> Evaluation:
        """Evaluates outer candidate ``index`` at sizes ``x`` (its whole inner τ search)."""
        return self._core.evaluate(index, list(x))

    def evaluate_batch(
        self, first_index: int, xs: Sequence[Sequence[float]], threads: Optional[int] = None
    ) -> list:
        """Evaluates candidates ``first_index + j`` at ``xs[j]`` on ``threads`` threads."""
        return self._core.evaluate_batch(first_index, [list(x) for x in xs], threads)

    def tell(self, state: StudyState, evaluations: Sequence[Evaluation]) -> dict:
        """Tells the outstanding batch's evaluations (any order); returns the progress dict
        ``{evaluations, budget, best_objective, best}``."""
        return self._core.tell(state, list(evaluations))

    def finish(self, state: StudyState, interrupted: bool = False) -> dict:
        """The study result (``result.json`` plus ``history``) of a finished or interrupted state."""
        return json.loads(self._core.finish(state, interrupted))

    def run(
        self,
        state: Optional[StudyState] = None,
        threads: Optional[int] = None,
        progress: Optional[Callable[[dict], Any]] = None,
        evaluate: Optional[Callable[[int, list], Sequence[Evaluation]]] = None,
        checkpoint: Optional[Callable[[str], Any]] = None,
    ) -> dict:
        """Runs the whole study (from ``state``, continued in place, or a fresh start) on the
        executor ``hevco optimize`` runs, and returns the full result.

        Each batch is evaluated in this process on ``threads`` threads, or with ``evaluate`` by
        ``evaluate(first_index, xs)``, which returns the :class:`Evaluation` of each candidate
        (``first_index + j`` at ``xs[j]``, in any order; :mod:`hevco.ray` sends them to a cluster).
        ``progress(dict)`` and ``checkpoint(state_json)`` are called after every outer iteration;
        an exception in ``progress`` (or Ctrl-C) stops the run after that iteration's checkpoint."""
        return json.loads(self._core.run(state, threads, progress, evaluate, checkpoint))

    def grid(self, ice_kw: RangeLike, batt_kwh: RangeLike, em_kw: RangeLike) -> list:
        """The sweep grid in ``hevco sweep``'s order (engine, then battery, then motor)."""
        return self._core.grid(_range_text(ice_kw), _range_text(batt_kwh), _range_text(em_kw))

    def sweep(
        self,
        ice_kw: RangeLike = "30:120:10",
        batt_kwh: RangeLike = "3:20:1",
        em_kw: RangeLike = "50:120:10",
        threads: Optional[int] = None,
    ) -> list:
        """Sweeps the grid in this process; one dict per point (``hevco sweep``'s CSV columns)."""
        return json.loads(
            self._core.sweep(_range_text(ice_kw), _range_text(batt_kwh), _range_text(em_kw), threads)
        )

    def __repr__(self) -> str:
        return f"Study(seed={self.seed}, {self.inputs()})"


def simulate(
    design: Optional[Mapping[str, float]] = None,
    cycle: CycleLike = None,
    config: ConfigLike = None,
    engine_map: Optional[PathLike] = None,
    motor_map: Optional[PathLike] = None,
    trace: bool = False,
    ems: Optional[str] = None,
    ecms_s: Optional[float] = None,
    dp_soc_points: Optional[int] = None,
    dp_control_points: Optional[int] = None,
    cycle_name: str = "custom",
    battery_map: Optional[PathLike] = None,
) -> SimResult:
    """Simulates one design over a drive cycle, like ``hevco simulate --json``.

    ``design`` is a dict with any of ``ice_kw``, ``batt_kwh``, ``em_kw``, ``tau_s`` (missing keys:
    the config's design, by default the paper's "before" design 84 kW / 9 kWh / 97 kW, and its
    initial τ = 20 s). ``cycle`` is one cycle or several (one result each; weights are for
    studies); by default the config's ``[[cycles]]``, else the NEDC. The config's mass model,
    controller and performance requirements apply, as in ``hevco simulate``. ``ems`` chooses the
    controller as ``--ems`` does (default the config's): ``"rule"``, ``"ecms"`` (``ecms_s``) or
    ``"dp"`` (``dp_soc_points``, ``dp_control_points``); an argument of another controller is
    refused. ``battery_map`` is a battery cell table (CSV, as ``--battery-map``: a first-order
    Thevenin table or ADVISOR's Rint table) that replaces the ``[battery]`` tables (default: the
    config's ``[maps] battery``, relative to the config file); every function and :class:`Study`
    take it. ``result.summary`` has the same keys and
    values as the CLI's JSON; ``result.trace`` (with ``trace=True``) converts with
    ``.to_pandas()`` / ``.to_numpy()``.

    >>> r = hevco.simulate({"ice_kw": 75, "batt_kwh": 7, "em_kw": 80, "tau_s": 40})
    >>> r.summary["fuel_l_per_100km"]
    """
    study = Study(
        config, cycle=cycle, engine_map=engine_map, motor_map=motor_map, battery_map=battery_map,
        cycle_name=cycle_name, _for_simulate=True,
    )
    return study.simulate(
        design, trace=trace, ems=ems, ecms_s=ecms_s, dp_soc_points=dp_soc_points,
        dp_control_points=dp_control_points,
    )


def optimize(
    config: ConfigLike = None,
    seed: Optional[int] = None,
    cycle: CycleLike = None,
    engine_map: Optional[PathLike] = None,
    motor_map: Optional[PathLike] = None,
    outer_evaluations: Optional[int] = None,
    inner_evaluations: Optional[int] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[dict], Any]] = None,
    battery_map: Optional[PathLike] = None,
    with_history: bool = False,
    cycle_name: str = "custom",
) -> dict:
    """Runs the nested co-design, like ``hevco optimize``, and returns its ``result.json`` as a dict
    (with ``with_history=True`` also the ``history`` of every outer evaluation).

    ``seed``, ``outer_evaluations`` and ``inner_evaluations`` override the config like the CLI's
    flags. ``progress(dict)`` is called after every outer iteration. The result does not depend on
    ``threads``.
    """
    study = Study(
        config,
        cycle=cycle,
        engine_map=engine_map,
        motor_map=motor_map,
        battery_map=battery_map,
        seed=seed,
        outer_evaluations=outer_evaluations,
        inner_evaluations=inner_evaluations,
        cycle_name=cycle_name,
    )
    result = study.run(threads=threads, progress=progress)
    return result if with_history else result_without_history(result)


def tune(
    design: Optional[Mapping[str, float]] = None,
    cycle: CycleLike = None,
    config: ConfigLike = None,
    engine_map: Optional[PathLike] = None,
    motor_map: Optional[PathLike] = None,
    seed: Optional[int] = None,
    cycle_name: str = "custom",
    battery_map: Optional[PathLike] = None,
) -> dict:
    """Tunes the controller of one design (the inner loop alone), like ``hevco tune --json``, and
    returns its object: ``control`` (the tuned vector by name), ``fuel_l_per_100km``, ``all_ok``,
    ``constraints``, ``margins``, ``dp_reference`` (``fuel_l_per_100km_dp``, ``gap_pct``, ``gap_pct_corrected``) and the
    full ``outcome``. ``design`` has any of ``ice_kw``, ``batt_kwh``, ``em_kw`` (missing keys: the
    config's design); ``cycle`` as for :func:`optimize` (a mix is tuned as a study tunes it).

    >>> r = hevco.tune({"ice_kw": 60, "batt_kwh": 15, "em_kw": 70})
    >>> r["dp_reference"]["gap_pct"]
    """
    design = dict(design or {})
    allowed = ("ice_kw", "batt_kwh", "em_kw")
    unknown = sorted(set(design) - set(allowed))
    if unknown:
        raise ValueError(f"design: unknown key `{unknown[0]}`; allowed: {', '.join(allowed)}")
    study = Study(
        config, cycle=cycle, engine_map=engine_map, motor_map=motor_map, battery_map=battery_map,
        seed=seed, cycle_name=cycle_name,
    )
    return json.loads(_hevco.tune_design(study._core, **design))


def sweep(
    ice_kw: RangeLike = "30:120:10",
    batt_kwh: RangeLike = "3:20:1",
    em_kw: RangeLike = "50:120:10",
    config: ConfigLike = None,
    cycle: CycleLike = None,
    engine_map: Optional[PathLike] = None,
    motor_map: Optional[PathLike] = None,
    inner_evaluations: Optional[int] = None,
    threads: Optional[int] = None,
    cycle_name: str = "custom",
    battery_map: Optional[PathLike] = None,
) -> list:
    """Evaluates every point of a grid of sizes, each with its own τ search, like ``hevco sweep``.

    Returns one dict per point in grid order with the keys of ``sweep.csv``: ``ice_kw``,
    ``batt_kwh``, ``em_kw``, ``tau_s``, ``fuel_l_per_100km``, ``fuel_l_per_100km_corrected``,
    ``cost_eur``, ``objective``, ``feasible`` (``pandas.DataFrame(points)`` makes a table).
    """
    study = Study(
        config,
        cycle=cycle,
        engine_map=engine_map,
        motor_map=motor_map,
        battery_map=battery_map,
        inner_evaluations=inner_evaluations,
        cycle_name=cycle_name,
    )
    return study.sweep(ice_kw, batt_kwh, em_kw, threads=threads)


def validate(vehicles: PathLike, technology: Optional[PathLike] = None) -> dict:
    """Predicts the FTP-75 and HWFET fuel economy of each vehicle of a certification list (a CSV
    with the columns of ``../shared/data/vehicles/epa_2022_parallel_hev.csv``) and sets it against
    the measured figures, like ``hevco validate --json``, and returns its object: ``vehicles`` (each
    with ``test_vehicle_id``, ``model``, ``ftp`` and ``hwfet``: ``measured_mpg``, ``predicted_mpg``
    (ECMS, the production controller), ``error_pct``, ``dp_mpg`` (the DP reference), …; ``label``),
    ``mean_abs_error_pct`` and ``max_abs_error_pct``. ``technology``: a technology file (TOML), else
    the shipped assumptions. A figure without a measurement has ``None`` for its error.

    >>> v = hevco.validate("../shared/data/vehicles/epa_2022_parallel_hev.csv")
    >>> v["mean_abs_error_pct"]
    """
    tech = None if technology is None else os.fspath(technology)
    return json.loads(_hevco.validate_vehicles(os.fspath(vehicles), tech))
