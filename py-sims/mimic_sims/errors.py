"""One exception root for mimic_sims."""


class SimError(Exception):
    """Base class of every error raised by mimic_sims."""


class UnknownNameError(SimError, KeyError):
    """A body, joint, site, actuator, sensor or keyframe name the model does not have."""

    def __init__(self, kind: str, name: str, available: list[str]):
        self.kind, self.name, self.available = kind, name, available
        super().__init__(f"no {kind} named {name!r} (available: {', '.join(available) or 'none'})")

    def __str__(self) -> str:  # KeyError would quote the message
        return self.args[0]


class ShapeError(SimError, ValueError):
    """An array of the wrong shape was passed in."""

    def __init__(self, what: str, expected: tuple, found: tuple):
        self.what, self.expected, self.found = what, expected, found
        super().__init__(f"{what} has shape {found}, expected {expected}")
