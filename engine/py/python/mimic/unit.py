"""The base class of units written in Python (FMI 3.0 co-simulation semantics).

A unit lists its variables in :meth:`Unit.describe`, keeps their values as attributes
(``self.x``), and advances in :meth:`Unit.do_step`. The master calls, in order::

    Class(**parameters)          # parameters from the system file
    describe()                   # once
    setup(start, stop)           # enter initialization
    set(name, value) / get(name) # inputs before, outputs after every step
    do_step(t, dt)               # seconds; return None, an early-return time, or "discard"
    save_state() / restore_state(state)   # only if can_get_and_set_state
    serialize_state(state) / deserialize_state(data)   # checkpoints (pickle by default)
    terminate()
"""

from __future__ import annotations

import copy
import pickle
from dataclasses import dataclass, field
from typing import Any, Sequence

_TYPES = {"float", "int", "bool", "str", "bytes"}


@dataclass(frozen=True)
class Variable:
    """One variable of a unit: name, causality, type, shape (``()`` for scalars), start."""

    name: str
    causality: str
    type: str = "float"
    shape: tuple[int, ...] = ()
    start: Any = None
    unit: str | None = None
    description: str | None = None
    #: For outputs: the inputs this output depends on within a step (direct feedthrough).
    depends_on: Sequence[str] = field(default_factory=tuple)
    #: For parameters: FMI ``variability="tunable"``, so a master may change it between steps
    #: (``sim.set`` or a timed event); the unit must read it at every step.
    tunable: bool = False

    def __post_init__(self) -> None:
        if self.type not in _TYPES:
            raise ValueError(f"variable '{self.name}': type must be one of {sorted(_TYPES)}, not {self.type!r}")
        if self.causality not in {"input", "output", "parameter", "local"}:
            raise ValueError(f"variable '{self.name}': unknown causality {self.causality!r}")
        object.__setattr__(self, "shape", tuple(int(n) for n in self.shape))
        object.__setattr__(self, "depends_on", tuple(self.depends_on))


def input(name: str, start: Any = None, **kw: Any) -> Variable:  # noqa: A001 - mirrors FMI's causality
    """An input variable."""
    return Variable(name, "input", start=start, **kw)


def output(name: str, start: Any = None, **kw: Any) -> Variable:
    """An output variable."""
    return Variable(name, "output", start=start, **kw)


def parameter(name: str, start: Any, **kw: Any) -> Variable:
    """A parameter: fixed before initialization, or changeable between steps with ``tunable=True``."""
    return Variable(name, "parameter", start=start, **kw)


def local(name: str, start: Any = None, **kw: Any) -> Variable:
    """A local variable (observable, not connectable as input)."""
    return Variable(name, "local", start=start, **kw)


class Unit:
    """Base class for Python units. Override :meth:`describe` and :meth:`do_step`."""

    #: FMI ``canGetAndSetFMUState``: the default save/restore deep-copies the attributes.
    can_get_and_set_state: bool = False
    #: FMI ``canSerializeFMUState`` (checkpoints): ``None`` follows ``can_get_and_set_state``.
    can_serialize_state: bool | None = None
    #: FMI ``canReturnEarlyAfterIntermediateUpdate``.
    can_return_early: bool = False
    #: FMI ``canHandleVariableCommunicationStepSize``.
    can_handle_variable_step_size: bool = True

    def describe(self) -> list[Variable]:
        raise NotImplementedError(f"{type(self).__name__}.describe() must list the unit's variables")

    def setup(self, start: float, stop: float | None) -> None:
        """Enter initialization. Start values are applied here by default."""
        for v in self.describe():
            if v.start is not None and not hasattr(self, v.name):
                setattr(self, v.name, copy.deepcopy(v.start))

    def get(self, name: str) -> Any:
        return getattr(self, name)

    def set(self, name: str, value: Any) -> None:
        setattr(self, name, value)

    def do_step(self, t: float, dt: float) -> float | str | None:
        raise NotImplementedError(f"{type(self).__name__}.do_step(t, dt) must advance the unit")

    def save_state(self) -> Any:
        return copy.deepcopy(self.__dict__)

    def restore_state(self, state: Any) -> None:
        self.__dict__.clear()
        self.__dict__.update(copy.deepcopy(state))

    def serialize_state(self, state: Any) -> bytes:
        """A state from :meth:`save_state` as bytes, for checkpoints (pickle by default).

        A checkpoint file is unpickled on resume: treat checkpoints like the system file."""
        return pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)

    def deserialize_state(self, data: bytes) -> Any:
        """The inverse of :meth:`serialize_state`."""
        return pickle.loads(data)  # noqa: S301 - checkpoints are trusted like system files

    def terminate(self) -> None:
        pass
