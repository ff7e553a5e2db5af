"""The robot's sensors as a pythonfmu FMU, a component this project does not build with its own export layer:
what stands between the plant's true state and the controller's inputs on a real robot.

- Motor encoders: each pulley's angle q is quantized to 2 pi / counts (counts per pulley revolution: an
  encoder's counts times the gear ratio), and L2dot = r dq/dt is the difference of two quantized samples over
  the sampling step.
- Cable-length encoders: L1 is quantized to cable_resolution and L1dot is its sampled difference.
- The pose (x, y, phi) and its rates (vx, vy, omega), from a tracker, pass through with Gaussian noise of
  standard deviations pose_noise and rate_noise (SI units), drawn from a generator seeded with `seed`.
- Every measurement reaches the outputs `delay` seconds late (a whole number of sampling steps), held between
  samples.

Outputs are named as the controller's inputs with the suffix _m. Before the first step they are zero, which
is the truth for the paper's start (the platform at rest at the origin)."""

import math
import random
from collections import deque

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

POSE = ["x", "y", "phi"]
RATES = ["vx", "vy", "omega"]
CABLES = 4


class Sensors(Fmi2Slave):
    author = "cablerobot"
    description = "Encoders (quantized motor angles and cable lengths, sampled rates), a noisy pose tracker and a measurement delay"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.counts = 409600
        self.cable_resolution = 1e-6
        self.r = 0.035
        self.delay = 0.0
        self.pose_noise = 0.0
        self.rate_noise = 0.0
        self.seed = 1
        self.truth = {n: 0.0 for n in POSE + RATES}
        self.q = [0.0] * CABLES
        self.l1 = [0.0] * CABLES
        self.measured = {n: 0.0 for n in self.output_names()}
        self.previous = None
        self.queue = None
        self.random = None
        for name, unit_help in [("counts", "encoder counts per pulley revolution (the motor encoder's counts times the gear ratio)")]:
            self.register_variable(Integer(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description=unit_help))
        for name, text in [
            ("cable_resolution", "resolution of the cable-length encoders (m)"),
            ("r", "pulley radius (m): L2dot = r dq/dt"),
            ("delay", "measurement delay (s), a whole number of sampling steps"),
            ("pose_noise", "standard deviation of the noise on x, y (m) and phi (rad)"),
            ("rate_noise", "standard deviation of the noise on vx, vy (m/s) and omega (rad/s)"),
        ]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description=text))
        self.register_variable(Integer("seed", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description="seed of the noise"))
        for n in POSE + RATES:
            self.register_variable(Real(n, causality=Fmi2Causality.input, start=0.0, description=f"true {n} (the plant's)",
                                        getter=lambda n=n: self.truth[n], setter=lambda v, n=n: self.truth.__setitem__(n, v)))
        for i in range(CABLES):
            self.register_variable(Real(f"q[{i + 1}]", causality=Fmi2Causality.input, start=0.0, description=f"true angle of pulley {i + 1} (rad)",
                                        getter=lambda i=i: self.q[i], setter=lambda v, i=i: self.q.__setitem__(i, v)))
            self.register_variable(Real(f"L1[{i + 1}]", causality=Fmi2Causality.input, start=0.0, description=f"true length of cable {i + 1} (m)",
                                        getter=lambda i=i: self.l1[i], setter=lambda v, i=i: self.l1.__setitem__(i, v)))
        for n in self.output_names():
            self.register_variable(Real(n, causality=Fmi2Causality.output, description=f"measured {n[:-2]}",
                                        getter=lambda n=n: self.measured[n]))

    @staticmethod
    def output_names():
        return [f"{n}_m" for n in POSE + RATES] + [f"L1dot_m[{i + 1}]" for i in range(CABLES)] + [f"L2dot_m[{i + 1}]" for i in range(CABLES)]

    def sample(self, step_size):
        """This instant's measurements: quantized encoders differenced over the step, the noisy tracker."""
        angle_quantum = 2 * math.pi / self.counts
        angles = [round(q / angle_quantum) * angle_quantum for q in self.q]
        lengths = [round(l / self.cable_resolution) * self.cable_resolution for l in self.l1]
        if self.previous is None:
            self.previous = (angles, lengths)
        old_angles, old_lengths = self.previous
        self.previous = (angles, lengths)
        m = {}
        for n in POSE:
            m[f"{n}_m"] = self.truth[n] + (self.random.gauss(0.0, self.pose_noise) if self.pose_noise > 0 else 0.0)
        for n in RATES:
            m[f"{n}_m"] = self.truth[n] + (self.random.gauss(0.0, self.rate_noise) if self.rate_noise > 0 else 0.0)
        for i in range(CABLES):
            m[f"L1dot_m[{i + 1}]"] = (lengths[i] - old_lengths[i]) / step_size
            m[f"L2dot_m[{i + 1}]"] = self.r * (angles[i] - old_angles[i]) / step_size
        return m

    def do_step(self, current_time, step_size):
        # A refused step is a discard (pythonfmu's answer to False), with the reason logged.
        if self.queue is None:
            if not (self.counts > 0 and self.cable_resolution > 0 and self.delay >= 0 and step_size > 0):
                self.log(f"counts = {self.counts}, cable_resolution = {self.cable_resolution}, delay = {self.delay}: "
                         "counts and cable_resolution must be > 0 and delay >= 0", status=Fmi2Status.error)
                return False
            steps = round(self.delay / step_size)
            if abs(steps * step_size - self.delay) > 1e-9 * max(step_size, self.delay):
                self.log(f"delay = {self.delay} s is not a whole number of steps of {step_size} s", status=Fmi2Status.error)
                return False
            self.random = random.Random(self.seed)
            self.queue = deque([dict(self.measured)] * steps)
        self.queue.append(self.sample(step_size))
        self.measured = self.queue.popleft()
        return True
