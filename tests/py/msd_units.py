"""Python twins of the Rust reference units `msd_mass` and `msd_coupled`
(engine/cosim/src/reference/msd.rs), written with the same floating-point operations in the
same order, so that a system mixing Rust and Python halves reproduces the all-Rust run to
the last bit."""

import mimic


def rk4(x, v, h, a):
    k1x, k1v = v, a(x, v)
    k2x, k2v = v + 0.5 * h * k1v, a(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
    k3x, k3v = v + 0.5 * h * k2v, a(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
    k4x, k4v = v + h * k3v, a(x + h * k3x, v + h * k3v)
    return (
        x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )


class Mass(mimic.Unit):
    """mass m on spring k / damper c to the wall, driven by the coupling force F"""

    can_get_and_set_state = True

    def __init__(self, m=1.0, k=10.0, c=0.1, x0=1.0, v0=0.0, substeps=10):
        self.m, self.k, self.c, self.substeps = float(m), float(k), float(c), int(substeps)
        self.x, self.v, self.F = float(x0), float(v0), 0.0

    def describe(self):
        return [
            mimic.parameter("m", self.m, unit="kg"),
            mimic.input("F", 0.0, unit="N"),
            mimic.output("x", self.x, unit="m"),
            mimic.output("v", self.v, unit="m/s"),
        ]

    def do_step(self, t, dt):
        m, k, c, f = self.m, self.k, self.c, self.F
        h = dt / float(self.substeps)
        x, v = self.x, self.v
        for _ in range(self.substeps):
            x, v = rk4(x, v, h, lambda x, v: (-k * x - c * v + f) / m)
        self.x, self.v = x, v


class Exploding(mimic.Unit):
    """raises in do_step after `after` seconds"""

    def __init__(self, after=0.5, nan=False):
        self.after, self.nan, self.y = after, nan, 0.0

    def describe(self):
        return [mimic.output("y", 0.0)]

    def do_step(self, t, dt):
        if t + dt > self.after:
            if self.nan:
                self.y = float("nan")
                return None
            raise ZeroDivisionError("the unit divided by zero on purpose")
        self.y = t + dt


class Vector(mimic.Unit):
    """an array-valued output: q = [t, 2t, 3t]"""

    def __init__(self):
        import numpy as np

        self.q = np.zeros(3)

    def describe(self):
        return [mimic.output("q", shape=(3,))]

    def do_step(self, t, dt):
        import numpy as np

        self.q = (t + dt) * np.array([1.0, 2.0, 3.0])
