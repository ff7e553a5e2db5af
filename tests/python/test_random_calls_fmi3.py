"""Random FMI 3.0 call sequences against the FMUs' fmi3 functions, each status checked against a reference state
machine written from the FMI 3.0 state tables (as the Reference FMUs' fmi3Functions.c encodes them) and our
conventions, as test_random_calls.py does for FMI 2.0: a call outside its state mask is an Error that changes
nothing; a bad argument to an allowed call (unknown value reference, an array element's value reference, a
variable of another type, a wrong nValues, NULL, a non-finite Float64, a Set its causality or variability forbids,
a bad step) is an Error that leaves the instance in the error state. Every Error must be logged. After each
sequence Reset must bring the instance back, and it must simulate again.

CABLEROBOT_RANDOM_CALLS=N runs N sequences per FMU and interface."""

import ctypes
import math
import os
import random
from ctypes import byref, c_bool, c_char_p, c_double, c_size_t, c_uint, c_void_p

import pytest

from fmi_raw import CO_SIMULATION, DISCARD, ERROR, MODEL_EXCHANGE, OK, RawFMU3

INST, INIT, STEP, FAILED, EVENT, CONT, TERMINATED, ERR = (
    "instantiated", "initialization", "stepMode", "stepDiscarded", "eventMode", "continuousTimeMode", "terminated",
    "error")
CS = {INST, INIT, STEP, FAILED, TERMINATED, ERR}
ME = {INST, INIT, EVENT, CONT, TERMINATED, ERR}
MASKS = {  # per interface: (co-simulation, model exchange)
    "EnterInitializationMode": ({INST}, {INST}),
    "ExitInitializationMode": ({INIT}, {INIT}),
    "Terminate": ({STEP, FAILED}, {EVENT, CONT}),
    "Get": (CS, ME),
    "Set": ({INST, INIT, STEP}, {INST, INIT, EVENT, CONT}),
    "SetDiscrete": ({INST, INIT, STEP}, {INST, INIT, EVENT}),
    "DoStep": ({STEP}, set()),
    "EnterEventMode": (set(), {EVENT, CONT}),
    "UpdateDiscreteStates": (set(), {EVENT}),
    "EnterContinuousTimeMode": (set(), {EVENT}),
    "CompletedIntegratorStep": (set(), {CONT}),
    "SetTime": (set(), {EVENT, CONT}),
    "SetContinuousStates": (set(), {CONT}),
    "GetContinuousStateDerivatives": (set(), {INIT, EVENT, CONT, TERMINATED}),
    "GetEventIndicators": (set(), {INIT, EVENT, CONT, TERMINATED}),
    "GetContinuousStates": (set(), {INIT, EVENT, CONT, TERMINATED}),
    "GetNominalsOfContinuousStates": (set(), {INST, INIT, EVENT, CONT, TERMINATED}),
}
SEQUENCES = int(os.environ.get("CABLEROBOT_RANDOM_CALLS", "60"))
CALLS = 60
OTHER_TYPES = ["Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "Int64", "UInt64"]


class Runner:
    def __init__(self, raw, rng, kind):
        self.raw, self.rng, self.kind = raw, rng, kind
        self.md = raw.md
        self.vars = [v for v in self.md.modelVariables]
        self.floats = [v for v in self.vars if v.type == "Float64"]
        self.c = raw.instantiate(kind)
        assert self.c, raw.text()
        self.state, self.time, self.stop = INST, 0.0, None
        self.initialized = {STEP} if kind == CO_SIMULATION else {EVENT, CONT}
        self.states = []

    def allowed(self, group):
        return self.state in MASKS[group][0 if self.kind == CO_SIMULATION else 1]

    def refuse(self):
        self.state = ERR
        return ERROR

    def check(self, name, status, expected, accept=()):
        assert status == expected or status in accept, f"{name}: status {status}, expected {expected} (state {self.state})\n{self.raw.text()[-600:]}"
        if status == ERROR:
            assert len(self.raw.messages) > self.logged and self.raw.messages[-1][1] == "logStatusError", f"{name}: an Error without a logged reason"
        return status

    def size(self, v):
        return int(math.prod(v.shape)) if getattr(v, "shape", None) else 1

    def call(self):
        self.logged = len(self.raw.messages)
        if self.rng.random() < 0.35:
            nxt = {INST: self.enter, INIT: self.exit, STEP: self.step, EVENT: self.me, CONT: self.me, FAILED: self.reset,
                   TERMINATED: self.reset, ERR: self.reset}
            return nxt[self.state]()
        kind = self.rng.choice(["get", "get", "set", "set", "typed", "step", "step", "me", "me", "lifecycle", "fmu_state",
                                "unsupported"])
        getattr(self, kind)()

    def enter(self):
        self.lifecycle("enter")

    def exit(self):
        self.lifecycle("exit")

    def get(self):
        chosen = [self.rng.choice(self.floats) for _ in range(self.rng.randint(1, 3))]
        vrs, n, good = [v.valueReference for v in chosen], sum(self.size(v) for v in chosen), True
        roll = self.rng.random()
        if roll < 0.06:
            vrs, good = vrs + [100000], False
        elif roll < 0.12:
            n, good = n + self.rng.choice([-1, 1]), False
        elif roll < 0.18:
            arrays = [v for v in self.floats if self.size(v) > 1]
            vrs, good = vrs + [arrays[0].valueReference + 1], False  # an element, no value reference in FMI 3.0
        elif roll < 0.22:
            others = [v.valueReference for v in self.vars if v.type != "Float64"]
            if others:
                vrs, good = vrs + [self.rng.choice(others)], False
        null = self.rng.random() < 0.04
        out = (c_double * max(n, 1))()
        status = self.raw.GetFloat64(self.c, None if null else (c_uint * len(vrs))(*vrs), len(vrs), out, n)
        if not self.allowed("Get"):
            expected = ERROR
        elif null or not good:
            expected = self.refuse()
        else:
            expected = OK
        self.check(f"GetFloat64 {vrs} ({n})", status, expected)
        if status == OK and self.state != ERR:
            assert all(math.isfinite(x) for x in out[:n]), list(out)

    def settable(self, v):
        """None if a Set of `v` is refused for its causality or variability in this state, else True."""
        fixed_now = v.causality == "parameter" and v.variability != "tunable" and self.state in self.initialized
        tunable_in_continuous_time = v.causality == "parameter" and self.state == CONT
        return not (v.causality in ("output", "local", "independent") or fixed_now or tunable_in_continuous_time)

    def set(self):
        v = self.rng.choice(self.floats)
        n = self.size(v)
        roll = self.rng.random()
        if v.causality == "input":
            values = [self.rng.uniform(-1.0, 1.0) * (0.5 if v.name.startswith(("u", "Td")) else 0.01) for _ in range(n)]
        else:
            values = [(float(s) if s is not None else 0.0) * self.rng.uniform(0.95, 1.05)
                      for s in (str(v.start).split() if v.start is not None else [None] * n)]
        good = True
        if roll < 0.05:
            values[self.rng.randrange(n)], good = self.rng.choice([math.nan, math.inf]), False
        elif roll < 0.1:
            values, good = values + [0.0], False
        status = self.raw.SetFloat64(self.c, (c_uint * 1)(v.valueReference), 1, (c_double * len(values))(*values), len(values))
        if not self.allowed("Set"):
            expected = ERROR
        elif not good or not self.settable(v):
            expected = self.refuse()
        else:
            expected = OK
        self.check(f"SetFloat64 {v.name} = {values}", status, expected)

    def typed(self):
        """A Boolean, Int32 or String variable through its own function or another type's, or a type nobody has."""
        others = [v for v in self.vars if v.type in ("Boolean", "Int32", "String")]
        v = self.rng.choice(others)
        ty = v.type if self.rng.random() > 0.2 else self.rng.choice(["Boolean", "Int32", "String"] + OTHER_TYPES)
        n = self.size(v)
        ctype = self.raw.ctypes_of[ty]
        get = self.rng.random() < 0.5 or v.causality == "output"
        if get:
            status = getattr(self.raw, f"Get{ty}")(self.c, (c_uint * 1)(v.valueReference), 1, (ctype * n)(), n)
            expected = ERROR if not self.allowed("Get") else self.refuse() if ty != v.type else OK
            return self.check(f"Get{ty} {v.name}", status, expected)
        if ty == "String":
            text = self.rng.choice([b"min-lift", b"centre"])
            values, valid = (c_char_p * n)(*[text] * n), True
        elif ty == "Boolean":
            values, valid = (c_bool * n)(*[self.rng.random() < 0.5] * n), True
        else:
            k = self.rng.choice([0, 1, 2, 7, -3])
            low = float(v.min) if getattr(v, "min", None) is not None else -math.inf
            high = float(v.max) if getattr(v, "max", None) is not None else math.inf
            values, valid = (ctype * n)(*[k] * n), low <= k <= high
        status = getattr(self.raw, f"Set{ty}")(self.c, (c_uint * 1)(v.valueReference), 1, values, n)
        if not self.allowed("SetDiscrete"):
            expected = ERROR
        elif ty != v.type or not valid or not self.settable(v):
            expected = self.refuse()
        else:
            expected = OK
        self.check(f"Set{ty} {v.name}", status, expected)

    def step(self):
        roll = self.rng.random()
        h = self.rng.choice([1e-3, 1e-3, 1e-4, 5e-3]) if roll > 0.12 else self.rng.choice([0.0, -1e-3, math.nan])
        t = self.time if self.rng.random() > 0.08 else self.time + self.rng.choice([0.5, -0.5])
        event, terminate, early, last = c_bool(True), c_bool(True), c_bool(True), c_double(-1.0)
        status = self.raw.DoStep(self.c, t, h, True, byref(event), byref(terminate), byref(early), byref(last))
        if not self.allowed("DoStep"):
            return self.check("DoStep", status, ERROR)
        good = h > 0 and abs(t - self.time) < 1e-9 + 1e-6 * h and (self.stop is None or t + h <= self.stop + 1e-9)
        if not good:
            return self.check(f"DoStep({t}, {h})", status, self.refuse())
        status = self.check(f"DoStep({t}, {h})", status, OK, accept=(DISCARD,))
        assert (event.value, terminate.value, early.value) == (False, False, False)
        if status == OK:
            assert last.value == t + h, (last.value, t + h)
            self.time = t + h
        else:
            self.state = FAILED

    def me(self):
        n, nz = self.md.numberOfContinuousStates, self.md.numberOfEventIndicators
        which = self.rng.choice(["EnterEventMode", "UpdateDiscreteStates", "EnterContinuousTimeMode",
                                 "CompletedIntegratorStep", "SetTime", "SetContinuousStates", "GetEventIndicators",
                                 "GetContinuousStates", "GetContinuousStateDerivatives", "GetNominalsOfContinuousStates"])
        wrong = self.rng.random() < 0.08  # a wrong array length or a non-finite value
        allowed = self.allowed(which)
        if which in ("EnterEventMode", "EnterContinuousTimeMode"):
            status = self.check(which, getattr(self.raw, which)(self.c), OK if allowed else ERROR)
            if status == OK:
                self.state = EVENT if which == "EnterEventMode" else CONT
        elif which == "UpdateDiscreteStates":
            flags, t = [c_bool(True) for _ in range(5)], c_double()
            status = self.check(which, self.raw.UpdateDiscreteStates(self.c, *[byref(f) for f in flags], byref(t)),
                                OK if allowed else ERROR)
            if status == OK:
                assert not flags[0].value and not flags[1].value
        elif which == "CompletedIntegratorStep":
            event, terminate = c_bool(True), c_bool(True)
            status = self.check(which, self.raw.CompletedIntegratorStep(self.c, True, byref(event), byref(terminate)),
                                OK if allowed else ERROR)
            if status == OK:
                assert (event.value, terminate.value) == (False, False)
        elif which == "SetTime":
            t = math.nan if wrong else self.time + self.rng.choice([0.0, 1e-3, 1e-2])
            status = self.check(which, self.raw.SetTime(self.c, t), ERROR if not allowed else self.refuse() if wrong else OK)
            if status == OK:
                self.time = t
        elif which == "SetContinuousStates":
            status, x = self.raw.array("GetContinuousStates", self.c, n) if self.state != ERR else (ERROR, [0.0] * n)
            x = (x + [0.0] if self.rng.random() < 0.5 else x[:-1] + [math.nan]) if wrong else [v * self.rng.uniform(0.999, 1.001) for v in x]
            status = self.raw.SetContinuousStates(self.c, (c_double * len(x))(*x), len(x))
            self.check(which, status, ERROR if not allowed else self.refuse() if wrong else OK)
        else:
            size = (nz if which == "GetEventIndicators" else n) + (1 if wrong else 0)
            status, values = self.raw.array(which, self.c, size)
            self.check(f"{which}({size})", status, ERROR if not allowed else self.refuse() if wrong else OK)
            if status == OK:
                assert all(math.isfinite(v) for v in values), (which, values)

    def lifecycle(self, what=None):
        what = what or self.rng.choice(["enter", "enter", "exit", "terminate", "reset"])
        if what == "enter":
            start = self.rng.choice([0.0, 0.0, 0.25, math.nan])
            stop_defined = self.rng.random() < 0.5
            stop = self.rng.choice([start + 10.0 if math.isfinite(start) else 1.0, -1.0])
            status = self.raw.EnterInitializationMode(self.c, False, 0.0, start, stop_defined, stop)
            if not self.allowed("EnterInitializationMode"):
                return self.check("EnterInitializationMode", status, ERROR)
            if not math.isfinite(start) or (stop_defined and stop < start):
                return self.check(f"EnterInitializationMode({start}, {stop_defined}, {stop})", status, self.refuse())
            self.check("EnterInitializationMode", status, OK)
            self.state, self.time, self.stop = INIT, start, (stop if stop_defined else None)
        elif what == "exit":
            status = self.raw.ExitInitializationMode(self.c)
            self.check("ExitInitializationMode", status, OK if self.allowed("ExitInitializationMode") else ERROR)
            if status == OK:
                self.state = STEP if self.kind == CO_SIMULATION else EVENT
        elif what == "terminate":
            status = self.raw.Terminate(self.c)
            self.check("Terminate", status, OK if self.allowed("Terminate") else ERROR)
            if status == OK:
                self.state = TERMINATED
        else:
            self.reset()

    def reset(self):
        self.logged = len(self.raw.messages)
        self.check("Reset", self.raw.Reset(self.c), OK)
        self.state, self.time, self.stop = INST, 0.0, None
        for s, *_ in self.states:
            self.raw.FreeFMUState(self.c, byref(s))
        self.states = []

    def fmu_state(self):
        what = self.rng.choice(["get", "get", "set", "serialize"])
        if what == "get":
            s = c_void_p()
            self.check("GetFMUState", self.raw.GetFMUState(self.c, byref(s)), OK)
            if self.state in self.initialized:
                self.states.append((s, self.time, self.state))
            else:
                self.raw.FreeFMUState(self.c, byref(s))
        elif what == "set" and self.states and self.state in self.initialized:
            s, t, state = self.rng.choice(self.states)
            self.check("SetFMUState", self.raw.SetFMUState(self.c, s), OK)
            self.time, self.state = t, state
        elif what == "serialize" and self.states:
            s, t, state = self.rng.choice(self.states)
            size = c_size_t()
            self.check("SerializedFMUStateSize", self.raw.SerializedFMUStateSize(self.c, s, byref(size)), OK)
            buf = ctypes.create_string_buffer(size.value)
            self.check("SerializeFMUState", self.raw.SerializeFMUState(self.c, s, buf, size.value), OK)
            blob = bytearray(buf.raw)
            damaged = self.rng.random() < 0.5
            if damaged:
                blob[self.rng.randrange(len(blob))] ^= 1 << self.rng.randrange(8)
            back = c_void_p()
            status = self.raw.DeserializeFMUState(self.c, bytes(blob), len(blob), byref(back))
            self.check("DeserializeFMUState", status, ERROR if damaged else OK)
            if status == OK:
                self.raw.FreeFMUState(self.c, byref(back))

    def unsupported(self):
        which = self.rng.choice(["EnterConfigurationMode", "ExitConfigurationMode", "EvaluateDiscreteStates",
                                 "EnterStepMode", "GetClock", "GetAdjointDerivative", "ActivateModelPartition",
                                 "GetOutputDerivatives"])
        if which == "GetClock":
            status = self.raw.GetClock(self.c, (c_uint * 1)(0), 1, (c_bool * 1)())
        elif which == "GetAdjointDerivative":
            status = self.raw.GetAdjointDerivative(self.c, None, 0, None, 0, None, 0, None, 0)
        elif which == "ActivateModelPartition":
            status = self.raw.ActivateModelPartition(self.c, 0, self.time)
        elif which == "GetOutputDerivatives":
            v = self.floats[0]
            status = self.raw.GetOutputDerivatives(self.c, (c_uint * 1)(v.valueReference), 1, (ctypes.c_int * 1)(1),
                                                   (c_double * 1)(), 1)
        else:
            status = getattr(self.raw, which)(self.c)
        self.check(which, status, ERROR)

    def recover(self):
        self.reset()
        steps = [("EnterInitializationMode", lambda: self.raw.EnterInitializationMode(self.c, False, 0.0, 0.0, False, 0.0)),
                 ("ExitInitializationMode", lambda: self.raw.ExitInitializationMode(self.c))]
        if self.kind == CO_SIMULATION:
            steps += [(f"DoStep {k}", lambda k=k: self.raw.DoStep(self.c, k * 1e-3, 1e-3, True, None, None, None, None))
                      for k in range(3)]
        else:
            n = self.md.numberOfContinuousStates
            steps += [("EnterContinuousTimeMode", lambda: self.raw.EnterContinuousTimeMode(self.c)),
                      ("SetTime", lambda: self.raw.SetTime(self.c, 1e-3)),
                      ("GetContinuousStateDerivatives", lambda: self.raw.array("GetContinuousStateDerivatives", self.c, n)[0])]
        for name, call in steps:
            assert call() == OK, f"after Reset, {name}\n{self.raw.text()[-400:]}"

    def close(self):
        for s, *_ in self.states:
            self.raw.FreeFMUState(self.c, byref(s))
        self.raw.FreeInstance(self.c)


@pytest.mark.parametrize("interface", ["CS", "ME"])
@pytest.mark.parametrize("which", ["plant", "controller", "drives", "robot_plant", "robot_controller"])
def test_random_fmi3_call_sequences_follow_the_reference_state_machine(which, interface, request, tmp_path):
    raw = RawFMU3(request.getfixturevalue(f"{which}_fmu3"), tmp_path / which)
    kind = CO_SIMULATION if interface == "CS" else MODEL_EXCHANGE
    calls = 0
    for seed in range(SEQUENCES):
        runner = Runner(raw, random.Random(f"fmi3-{which}-{interface}-{seed}"), kind)
        try:
            for _ in range(CALLS):
                runner.call()
                calls += 1
            runner.recover()
        except AssertionError as e:
            raise AssertionError(f"{which} {interface}, sequence {seed}: {e}") from None
        finally:
            runner.close()
        raw.messages.clear()
    print(f"{which} ({interface}, FMI 3.0): {SEQUENCES} sequences, {calls} random calls")
