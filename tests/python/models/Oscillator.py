"""A damped oscillator with a force input, as a pythonfmu FMU: a third-party FMU (it embeds CPython) for
testing that cablesim runs FMUs this project did not write."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Oscillator(Fmi2Slave):
    author = "cablerobot tests"
    description = "Damped oscillator x'' = -k x - c x' + F, ten explicit Euler sub-steps per communication step"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 4.0
        self.c = 0.5
        self.F = 0.0
        self.x = 1.0
        self.v = 0.0
        self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("c", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("F", causality=Fmi2Causality.input))
        self.register_variable(Real("x", causality=Fmi2Causality.output))
        self.register_variable(Real("v", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        h = step_size / 10
        for _ in range(10):
            a = -self.k * self.x - self.c * self.v + self.F
            self.x += h * self.v
            self.v += h * a
        return True
