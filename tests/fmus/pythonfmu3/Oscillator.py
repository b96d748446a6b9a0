"""A test FMU built by a third-party tool: pythonfmu3 (PyPI) packs this class as an
FMI 3.0 Co-Simulation FMU (`pythonfmu3 build -f Oscillator.py`).

x'' = -k x - d x' + u, semi-implicit Euler with the communication step; n counts steps,
`moving` says whether |v| > 0.1, `phase` names the sign of x.
"""

from pythonfmu3 import Boolean, Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64, Int32, String


class Oscillator(Fmi3Slave):
    author = "mimic tests"
    description = "damped oscillator (pythonfmu3)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 4.0
        self.d = 0.1
        self.u = 0.0
        self.x = 1.0
        self.v = 0.0
        self.n = 0
        self.moving = False
        self.phase = "positive"
        self.register_variable(Float64("time", causality=Fmi3Causality.independent, variability=Fmi3Variability.continuous))
        self.register_variable(Float64("k", causality=Fmi3Causality.parameter, variability=Fmi3Variability.fixed))
        self.register_variable(Float64("d", causality=Fmi3Causality.parameter, variability=Fmi3Variability.fixed))
        self.register_variable(Float64("u", causality=Fmi3Causality.input))
        self.register_variable(Float64("x", causality=Fmi3Causality.output))
        self.register_variable(Float64("v", causality=Fmi3Causality.output))
        self.register_variable(Int32("n", causality=Fmi3Causality.output))
        self.register_variable(Boolean("moving", causality=Fmi3Causality.output))
        self.register_variable(String("phase", causality=Fmi3Causality.output))

    def do_step(self, current_time, step_size):
        self.v += step_size * (-self.k * self.x - self.d * self.v + self.u)
        self.x += step_size * self.v
        self.n += 1
        self.moving = abs(self.v) > 0.1
        self.phase = "positive" if self.x >= 0 else "negative"
        return True
