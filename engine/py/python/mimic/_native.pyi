from typing import Any

__version__: str

class MimicError(Exception): ...
class SystemFileError(MimicError): ...
class RunError(MimicError): ...

class System:
    @staticmethod
    def load(path: str, step: str | float | None = None, algorithm: str | None = None, stop: str | float | None = None) -> System:
        """A TOML system file, or an SSP archive (.ssp; step/algorithm/stop as `mimic run`'s flags)."""
    @property
    def name(self) -> str: ...
    @property
    def units(self) -> list[str]: ...
    @property
    def algorithm(self) -> str: ...
    def run(self, out: str | None = None, progress: bool = False) -> dict[str, Any]:
        """{"summary": {...}, "recordings": {file: {column: numpy.ndarray}}, "out": str}"""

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

def serve_system_unit(path: str, unit: str) -> None:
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
