"""A trivial Python unit for overhead measurements: y(t + dt) = u(t) + 1."""

import mimic


class Delay(mimic.Unit):
    """unit delay in Python"""

    def __init__(self):
        self.u = 0.0
        self.y = 0.0

    def describe(self):
        return [mimic.input("u", 0.0), mimic.output("y", 0.0)]

    def do_step(self, t, dt):
        self.y = self.u + 1.0
