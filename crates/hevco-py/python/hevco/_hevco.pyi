"""Type stubs of the compiled core ``hevco._hevco`` (PyO3). Users import these names from ``hevco``."""

from typing import Any, Callable, Iterable, Optional, Sequence

__version__: str
TRACE_COLUMNS: list[str]

class Acor:
    """ACO_R (Socha & Dorigo 2008, doi:10.1016/j.ejor.2006.06.046) over a box, driven by ask/tell.

    ``bounds`` holds one ``(lo, hi)`` per variable. The defaults are Socha & Dorigo's: archive
    size k = 50, ants per iteration m = 2, q = 1e-4, ξ = 0.85, 10 000 evaluations (the initial
    archive included). ``bounds_handling`` is ``"resample"`` (truncated Gaussian, ``max_tries``
    draws then reflect), ``"reflect"`` or ``"clamp"``. A seed fixes the run.

    >>> opt = hevco.Acor([(-3.0, 7.0)] * 4, seed=42, max_evaluations=2000)
    >>> while opt.termination is None:
    ...     xs = opt.ask()
    ...     opt.tell([sum(v * v for v in x) for x in xs])
    >>> x, f = opt.best
    """

    def __init__(
        self,
        bounds: Sequence[tuple[float, float]],
        *,
        seed: int = 1,
        archive_size: int = 50,
        n_ants: int = 2,
        q: float = 1e-4,
        xi: float = 0.85,
        max_evaluations: int = 10_000,
        target_cost: Optional[float] = None,
        max_iterations: Optional[int] = None,
        stagnation_limit: Optional[int] = None,
        bounds_handling: str = "resample",
        max_tries: int = 16,
    ) -> None: ...
    def ask(self) -> list[list[float]]:
        """The next batch (the initial archive first, then m ants); the same batch until ``tell``."""
    def tell(self, costs: Iterable[float]) -> None:
        """Costs of the outstanding batch, in its order (NaN/inf rank worst). ValueError on a count mismatch."""
    @property
    def best(self) -> Optional[tuple[list[float], float]]:
        """Best point and cost, ``None`` before the initial archive is told."""
    @property
    def termination(self) -> Optional[str]:
        """``"max_evaluations"``, ``"max_iterations"``, ``"target_reached"``, ``"stagnation"`` or ``None``."""
    @property
    def evaluations(self) -> int:
        """Evaluations told so far, the initial archive included."""
    @property
    def iterations(self) -> int:
        """Iterations after the initial archive."""
    @property
    def is_waiting(self) -> bool:
        """Whether a batch waits for ``tell``."""
    @property
    def seed(self) -> Optional[int]:
        """The seed the run started from."""
    @property
    def archive(self) -> tuple[list[list[float]], list[float]]:
        """The archive, best first: (points, costs)."""
    def record(self) -> Optional[dict[str, Any]]:
        """``{iteration, evaluations, best_cost, best_x, archive_spread}`` of the current state."""
    def minimize(self, objective: Callable[..., Any], *, batch: bool = False) -> dict[str, Any]:
        """Runs until a termination applies. ``objective(x) -> float`` gets each point as a list; with
        ``batch=True``, ``objective(xs) -> costs`` gets the whole batch. Returns
        ``{x, f, evaluations, iterations, termination, seed}`` — what ``acor::minimize`` returns in Rust."""
    def to_json(self) -> str:
        """The whole state (RNG included) as JSON, for exact checkpoint and resume (also used by pickle)."""
    @staticmethod
    def from_json(text: str) -> "Acor":
        """An optimizer from ``to_json()``."""

def acor_minimize(
    function: str,
    bounds: Sequence[tuple[float, float]],
    *,
    seed: int = 1,
    archive_size: int = 50,
    n_ants: int = 2,
    q: float = 1e-4,
    xi: float = 0.85,
    max_evaluations: int = 10_000,
    target_cost: Optional[float] = None,
    max_iterations: Optional[int] = None,
    stagnation_limit: Optional[int] = None,
    bounds_handling: str = "resample",
    max_tries: int = 16,
) -> dict[str, Any]:
    """Runs Rust's ``acor::minimize`` on a built-in test function (``"sphere"``, ``"ellipsoid"``,
    ``"rosenbrock"``, ``"branin"``, ``"goldstein_price"``) entirely in Rust, GIL released. Same
    parameters and result dict as :meth:`Acor.minimize`."""

class Evaluation:
    """One evaluated outer candidate: sizes, the best τ its inner search found, fuel, cost and
    objective at that τ, feasibility. Picklable (exactly), comparable with ``==``."""

    @property
    def index(self) -> int:
        """Index in evaluation order (the inner search is seeded from the sizes)."""
    @property
    def design(self) -> dict[str, float]:
        """``{ice_kw, batt_kwh, em_kw, tau_s}``."""
    @property
    def fuel_l_per_100km(self) -> float: ...
    @property
    def fuel_l_per_100km_corrected(self) -> float: ...
    @property
    def cost_eur(self) -> float: ...
    @property
    def objective(self) -> float:
        """Outer objective (cost + penalties [+ fuel cost]), €."""
    @property
    def feasible(self) -> bool: ...
    @property
    def inner_evaluations(self) -> int: ...
    @property
    def cached(self) -> bool:
        """True when the sizes were answered from the study's history (no inner search)."""
    def to_dict(self) -> dict[str, Any]:
        """The entry of ``result["history"]``."""
    @staticmethod
    def from_pickle(text: str) -> "Evaluation":
        """An evaluation from the text ``__reduce__`` gives (its serde form as TOML, every field by
        name, exact)."""

class StudyState:
    """The outer loop's state: outer ACO_R (archive, RNG, counters), evaluations, convergence.
    ``to_json`` is the CLI's ``state.json`` checkpoint format."""

    def to_json(self) -> str:
        """The state as JSON (ValueError while a batch is outstanding)."""
    @staticmethod
    def from_json(text: str) -> "StudyState":
        """A state from ``to_json()`` or a CLI ``--checkpoint`` ``state.json``."""
    @property
    def evaluations(self) -> int: ...
    @property
    def elapsed_s(self) -> float: ...
    @property
    def is_waiting(self) -> bool: ...
    @property
    def history(self) -> list[Evaluation]: ...

class Study:
    """The compiled study; use :class:`hevco.Study`, which wraps it."""

    def __init__(
        self,
        *,
        config_path: Optional[str] = None,
        config_text: Optional[str] = None,
        config_source: Optional[str] = None,
        config_json: Optional[str] = None,
        cycles: Sequence[tuple] = (),
        engine_map: Optional[str] = None,
        motor_map: Optional[str] = None,
        battery_map: Optional[str] = None,
        seed: Optional[int] = None,
        outer_evaluations: Optional[int] = None,
        inner_evaluations: Optional[int] = None,
        outer_n_ants: Optional[int] = None,
        for_simulate: bool = False,
    ) -> None: ...
    @staticmethod
    def from_portable(text: str) -> "Study": ...
    def portable(self) -> str: ...
    def config_toml(self) -> str: ...
    def config_json(self) -> str: ...
    def inputs(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def outer_n_ants(self) -> int: ...
    @property
    def outer_budget(self) -> int: ...
    def simulate(
        self,
        ice_kw: Optional[float] = None,
        batt_kwh: Optional[float] = None,
        em_kw: Optional[float] = None,
        tau_s: Optional[float] = None,
        trace: bool = False,
        ems: Optional[str] = None,
        ecms_s: Optional[float] = None,
        dp_soc_points: Optional[int] = None,
        dp_control_points: Optional[int] = None,
    ) -> tuple[str, Optional[dict[str, list]], Optional[dict[str, list]]]: ...
    def start(self) -> StudyState: ...
    def check_state(self, state: StudyState) -> None: ...
    def is_done(self, state: StudyState) -> bool: ...
    def ask(self, state: StudyState) -> tuple[int, list[list[float]]]: ...
    def evaluate(self, index: int, x: Sequence[float]) -> Evaluation: ...
    def evaluate_batch(
        self, first_index: int, xs: Sequence[Sequence[float]], threads: Optional[int] = None
    ) -> list[Evaluation]: ...
    def tell(self, state: StudyState, evaluations: Sequence[Evaluation]) -> dict[str, Any]: ...
    def finish(self, state: StudyState, interrupted: bool = False) -> str: ...
    def run(
        self,
        state: Optional[StudyState] = None,
        threads: Optional[int] = None,
        progress: Optional[Callable[[dict], Any]] = None,
        evaluate: Optional[Callable[[int, list[list[float]]], Sequence[Evaluation]]] = None,
        checkpoint: Optional[Callable[[str], Any]] = None,
    ) -> str: ...
    def grid(self, ice_kw: str, batt_kwh: str, em_kw: str) -> list[list[float]]: ...
    def sweep_point(self, x: list[float], evaluation: Evaluation) -> str: ...
    def sweep(self, ice_kw: str, batt_kwh: str, em_kw: str, threads: Optional[int] = None) -> str: ...

def tune_design(
    study: Study,
    ice_kw: Optional[float] = None,
    batt_kwh: Optional[float] = None,
    em_kw: Optional[float] = None,
) -> str:
    """Tunes the controller of one design on the study's cycles (``hevco tune --json``); JSON text."""

def validate_vehicles(vehicles: str, technology: Optional[str] = None) -> str:
    """Validates a certification list against its measurements (``hevco validate --json``); JSON text."""
