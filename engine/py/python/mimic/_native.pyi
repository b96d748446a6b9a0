from typing import Any, Callable

from .result import Result

__version__: str

class MimicError(Exception): ...
class SystemFileError(MimicError): ...
class RunError(MimicError): ...

class SimulationError(MimicError): ...

_Time = float | int | str
_Value = Any  # float | int | bool | str | bytes | numpy.ndarray | list

class System:
    """A system: loaded from a file or an SSP archive, or built in code."""

    def __init__(
        self,
        name: str = "system",
        *,
        stop: _Time,
        step: _Time,
        start: _Time | None = None,
        algorithm: str | None = None,
        real_time_factor: float | None = None,
        early_return: bool | None = None,
        tolerance: float | None = None,
        order: list[str] | None = None,
        variable: dict[str, Any] | None = None,
        zenoh: dict[str, Any] | None = None,
        base_dir: str | None = None,
    ) -> None: ...
    @staticmethod
    def load(
        path: str,
        set: dict[str, Any] | None = None,
        step: _Time | None = None,
        algorithm: str | None = None,
        stop: _Time | None = None,
    ) -> System:
        """A TOML system file (``set`` as the command line's --set), or an SSP archive (.ssp;
        step/algorithm/stop as `mimic run`'s flags). Validated at once (SystemFileError)."""
    @staticmethod
    def from_toml(text: str, base_dir: str | None = None, set: dict[str, Any] | None = None) -> System: ...
    def add_unit(
        self,
        name: str,
        kind: str | type | object,
        *,
        step: _Time | None = None,
        remote: bool | None = None,
        timeout_ms: int | None = None,
        wait_ms: int | None = None,
        **parameters: Any,
    ) -> System:
        """A kind name, a mimic.Unit subclass (built with ``parameters``) or a mimic.Unit object."""
    def connect(self, source: str, target: str, *, gain: float | None = None, offset: float | None = None) -> System: ...
    def record(self, file: str, variables: str | list[str], *, every: int | None = None) -> System: ...
    def event(self, time: _Time, target: str, value: _Value) -> System: ...
    def set(self, key: str, value: Any) -> System:
        """``"system.KEY"`` or ``"UNIT.PARAM"``, as the command line's --set."""
    def to_toml(self) -> str: ...
    def validate(self) -> None: ...
    def start(self, out: str | None = None) -> Simulation: ...
    def run(self, out: str | None = None, progress: bool = False) -> Result: ...
    @property
    def name(self) -> str: ...
    @property
    def units(self) -> list[str]: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def base_dir(self) -> str: ...
    @property
    def path(self) -> str | None: ...

class SavedState:
    @property
    def time(self) -> float: ...

class Simulation:
    """A started system (``System.start()``); a context manager that closes on exit."""

    @property
    def time(self) -> float: ...
    @property
    def stop_time(self) -> float: ...
    @property
    def out(self) -> str: ...
    @property
    def running(self) -> bool: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    def step(self) -> float: ...
    def run_until(self, t: _Time, progress: bool = False) -> float: ...
    def run(self, progress: bool = False) -> Result: ...
    def get(self, name: str) -> _Value: ...
    def get_many(self, names: list[str]) -> dict[str, _Value]: ...
    def set(self, name: str, value: _Value) -> None: ...
    def save_state(self) -> SavedState: ...
    def restore_state(self, state: SavedState) -> None: ...
    def on_step(self, callback: Callable[[float, dict[str, _Value]], bool | None], variables: list[str] | None = None) -> None: ...
    def clear_hooks(self) -> None: ...
    def recordings(self) -> dict[str, dict[str, Any]]: ...
    def result(self) -> Result: ...
    def close(self) -> None: ...
    def __enter__(self) -> Simulation: ...
    def __exit__(self, *exc: object) -> bool: ...

def describe(kind: str) -> str: ...
def kinds() -> list[tuple[str, str]]: ...
def fmu_inspect(path: str) -> dict[str, Any]: ...
def fmu_export(kind: str, path: str, library: str, params: dict[str, Any]) -> str: ...

# --- mimic._native.classify (engine/py/src/classify.rs) ---------------------------------

class ClassifyError(MimicError): ...

class classify:  # submodule mimic._native.classify
    import numpy as _np
    import numpy.typing as _npt

    ClassifyError: type[ClassifyError]
    MAX_DEPTH: int
    BASE_SHAPE_NAMES: list[str]
    PAUSED_BASES: list[int]

    class CurvatureTree:
        def __init__(self, path: _npt.NDArray[_np.float64], *, max_depth: int = 5, method: str = "parent") -> None: ...
        def similarity(self, other: classify.CurvatureTree, depth: int | None = None) -> float: ...
        def similarity_symmetric(self, other: classify.CurvatureTree, depth: int | None = None) -> float: ...
        @property
        def dim(self) -> int: ...
        @property
        def n_points(self) -> int: ...
        @property
        def max_depth(self) -> int: ...
        @property
        def depth(self) -> int: ...
        @property
        def method(self) -> str: ...
        @property
        def levels(self) -> int: ...
        @property
        def n_nodes(self) -> int: ...
        @property
        def stride(self) -> int: ...
        @property
        def r_mid(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def features(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def segments(self) -> _npt.NDArray[_np.int64]: ...
        def level_range(self, depth: int) -> tuple[int, int]: ...
        def to_json(self) -> str: ...
        @staticmethod
        def from_json(text: str) -> classify.CurvatureTree: ...

    @staticmethod
    def similarity_matrix(
        trees: list[classify.CurvatureTree], depth: int | None = None, symmetric: bool = False
    ) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def dtw(a: _npt.NDArray[_np.float64], b: _npt.NDArray[_np.float64], window: float | None = None) -> float: ...
    @staticmethod
    def lcss_distance(
        a: _npt.NDArray[_np.float64], b: _npt.NDArray[_np.float64], epsilon: float, time_window: float | None = None
    ) -> float: ...
    @staticmethod
    def lcss_length(
        a: _npt.NDArray[_np.float64], b: _npt.NDArray[_np.float64], epsilon: float, time_window: float | None = None
    ) -> int: ...
    @staticmethod
    def frechet(a: _npt.NDArray[_np.float64], b: _npt.NDArray[_np.float64]) -> float: ...
    @staticmethod
    def center_and_scale(path: _npt.NDArray[_np.float64]) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def dataset(
        name: str, seed: int = 2012, *, samples_per_class: int = 5, sigma_m: float = 0.002
    ) -> tuple[list[_npt.NDArray[_np.float64]], list[int]]: ...

def serve(unit: Any, system: str, name: str, endpoint: str | None = None) -> None:
    """Serve a mimic.Unit object over Zenoh until the master terminates it."""

def serve_system_unit(path: str, unit: str, run: str | None = None) -> None:
    """Serve unit `unit` of a system file over Zenoh (used by `python -m mimic_adapters`)."""

# --- mimic._native.lte (engine/py/src/lte.rs) -------------------------------------------

class LteError(MimicError): ...

class lte:  # submodule mimic._native.lte
    LteError: type[LteError]

    class Solver:
        def __init__(
            self,
            points: _npt.NDArray[_np.float64],
            constraints: dict[int, Any] | None = None,
            *,
            omega: float | None = 1e6,
            operator: str | list[tuple[str, float]] | None = None,
            umbrella: str = "uniform",
            times: _npt.NDArray[_np.float64] | None = None,
            dt: float = 1.0,
        ) -> None: ...
        def set_target(self, index: int, row: Any) -> None: ...
        def repin(self, constraints: dict[int, Any]) -> None: ...
        def solve(self) -> _npt.NDArray[_np.float64]: ...
        def arap(self, max_iterations: int = 50, tolerance: float = 1e-9) -> _npt.NDArray[_np.float64]: ...
        @property
        def indices(self) -> list[int]: ...

    @staticmethod
    def deform(
        points: _npt.NDArray[_np.float64],
        constraints: dict[int, Any] | None = None,
        *,
        omega: float | None = 1e6,
        operator: str | list[tuple[str, float]] | None = None,
        umbrella: str = "uniform",
        times: _npt.NDArray[_np.float64] | None = None,
        dt: float = 1.0,
        out: _npt.NDArray[_np.float64] | None = None,
    ) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def arap(
        points: _npt.NDArray[_np.float64],
        constraints: dict[int, Any],
        *,
        max_iterations: int = 50,
        tolerance: float = 1e-9,
        times: _npt.NDArray[_np.float64] | None = None,
        dt: float = 1.0,
    ) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def multires(
        points: _npt.NDArray[_np.float64],
        constraints: dict[int, Any],
        *,
        support_points: int = 50,
        smoothing: str | None = "sma",
        half_window: int = 2,
        keep: float = 0.1,
        reconstruction: str = "slerp",
        max_iterations: int = 200,
        tolerance: float = 1e-10,
        times: _npt.NDArray[_np.float64] | None = None,
        dt: float = 1.0,
    ) -> tuple[_npt.NDArray[_np.float64], list[int]]: ...
    @staticmethod
    def spline(
        points: _npt.NDArray[_np.float64],
        constraints: dict[int, Any],
        *,
        kind: str = "acceleration",
        times: _npt.NDArray[_np.float64] | None = None,
        dt: float = 1.0,
    ) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def e1(
        reference: _npt.NDArray[_np.float64],
        deformed: _npt.NDArray[_np.float64],
        *,
        operator: str | list[tuple[str, float]] | None = None,
        umbrella: str = "uniform",
    ) -> float: ...
    @staticmethod
    def e2(reference: _npt.NDArray[_np.float64], deformed: _npt.NDArray[_np.float64], *, umbrella: str = "uniform") -> float: ...
    @staticmethod
    def e3(reference: _npt.NDArray[_np.float64], deformed: _npt.NDArray[_np.float64], *, umbrella: str = "uniform") -> float: ...
    @staticmethod
    def e4(reference: _npt.NDArray[_np.float64], deformed: _npt.NDArray[_np.float64]) -> float: ...

# --- mimic._native.mesh (engine/py/src/mesh.rs) -----------------------------------------

class MeshError(MimicError): ...

class mesh:  # submodule mimic._native.mesh
    import numpy as _np
    import numpy.typing as _npt

    MeshError: type[MeshError]

    class Chmm:
        """A continuous HMM over time and distance mesh (thesis Sec. 3.6)."""

        @staticmethod
        def train(
            demos: list[tuple[_npt.NDArray[_np.float64], _npt.NDArray[_np.float64]]],
            *,
            states: int = 5,
            topology: str = "left-right",
            max_iter: int = 100,
            tol: float = 1e-6,
            var_floor_rel: float = 1e-4,
            var_floor_abs: float = 1e-8,
        ) -> mesh.Chmm:
            """Baum-Welch over `(times (T,), meshes (T, m))` pairs; `topology` "left-right" or "ergodic"."""
        @staticmethod
        def from_parameters(
            prior: _npt.NDArray[_np.float64],
            transition: _npt.NDArray[_np.float64],
            weight: _npt.NDArray[_np.float64],
            mu_t: _npt.NDArray[_np.float64],
            var_t: _npt.NDArray[_np.float64],
            mu_s: _npt.NDArray[_np.float64],
            cov_ts: _npt.NDArray[_np.float64],
            var_s: _npt.NDArray[_np.float64],
        ) -> mesh.Chmm:
            """A model from its parameters: (K,), (K, K), (K,), (K,), (K,), (K, m), (K, m), (K, m)."""
        def log_likelihood(self, times: _npt.NDArray[_np.float64], meshes: _npt.NDArray[_np.float64]) -> float:
            """Forward-algorithm log-likelihood of one demonstration."""
        def score(self, demos: list[tuple[_npt.NDArray[_np.float64], _npt.NDArray[_np.float64]]]) -> float:
            """Sum of `log_likelihood` over the demonstrations."""
        def log_emission(self, g: int, t: float, d: _npt.NDArray[_np.float64]) -> float: ...
        def regress(
            self, t: float | _npt.NDArray[_np.float64], *, variance: str = "calinon"
        ) -> tuple[_npt.NDArray[_np.float64], _npt.NDArray[_np.float64]]:
            """GMR: `(d_hat, var)`, (m,) each for a float `t`, (n, m) for an array; `variance` "calinon" or "total"."""
        def responsibilities(self, t: float | _npt.NDArray[_np.float64]) -> _npt.NDArray[_np.float64]: ...
        def parameters(self) -> dict[str, _npt.NDArray[_np.float64]]: ...
        @property
        def states(self) -> int: ...
        @property
        def dim(self) -> int: ...
        @property
        def prior(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def transition(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def weight(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def mu_t(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def var_t(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def mu_s(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def cov_ts(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def var_s(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def history(self) -> _npt.NDArray[_np.float64]: ...
        @property
        def iterations(self) -> int: ...
        @property
        def converged(self) -> bool: ...

    @staticmethod
    def weights_from_variance(var: _npt.NDArray[_np.float64], floor: float = 0.0) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def cost_cf(
        d_tilde: _npt.NDArray[_np.float64], d_hat: _npt.NDArray[_np.float64], w: _npt.NDArray[_np.float64], *, grad: bool = False
    ) -> float | tuple[float, _npt.NDArray[_np.float64]]: ...
    @staticmethod
    def weighted_residual(
        d_tilde: _npt.NDArray[_np.float64], d_hat: _npt.NDArray[_np.float64], w: _npt.NDArray[_np.float64]
    ) -> tuple[_npt.NDArray[_np.float64], _npt.NDArray[_np.float64]]: ...
    @staticmethod
    def relative_deviation(d_tilde: _npt.NDArray[_np.float64], d_hat: _npt.NDArray[_np.float64]) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def select_largest(w: _npt.NDArray[_np.float64], keep: int | float) -> _npt.NDArray[_np.int64]: ...
    @staticmethod
    def select_springs(points: _npt.NDArray[_np.float64], w: _npt.NDArray[_np.float64], keep: int | float) -> dict[str, Any]: ...
    @staticmethod
    def spring_cost(points: _npt.NDArray[_np.float64], w: _npt.NDArray[_np.float64], kept: list[int]) -> dict[str, Any]: ...
    @staticmethod
    def distance_mesh(points: _npt.NDArray[_np.float64]) -> _npt.NDArray[_np.float64]: ...
    @staticmethod
    def mesh_pairs(n: int) -> _npt.NDArray[_np.int64]: ...
