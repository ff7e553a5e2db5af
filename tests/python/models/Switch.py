"""An Integer and a Boolean input, as a pythonfmu FMU: y = n while on, else 0, for testing how cablesim feeds
discrete inputs from a file."""

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer


class Switch(Fmi2Slave):
    author = "cablerobot tests"
    description = "y = n while on, else 0"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.n = 0
        self.on = False
        self.y = 0
        self.register_variable(Integer("n", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("on", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(Integer("y", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))

    def do_step(self, current_time, step_size):
        self.y = self.n if self.on else 0
        return True
