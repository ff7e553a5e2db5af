"""Random FMI call sequences against the FMUs through their C ABI, each status checked against a small reference
state machine written from the standard's table of allowed calls (../shared/fmi2-conformance.md, section 2)
and the Reference FMUs' conventions we follow: a call outside its state mask is an Error that changes nothing;
a bad argument to an allowed call (unknown or mistyped value reference, NULL array, non-finite Real, a Set the
variable's causality or variability forbids, a bad step) is an Error that leaves the instance in the error state,
where only Get, Reset, FreeInstance and the FMU-state functions work. Every Error must be logged. After each
sequence Reset must bring the instance back, and it must simulate again.

The counts run in the test command are small; CABLEROBOT_RANDOM_CALLS=N runs N sequences per FMU."""

import ctypes
import math
import os
import random
from ctypes import byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest

from fmpy.fmi2 import fmi2EventInfo

from fmi_raw import CO_SIMULATION, DISCARD, ERROR, MODEL_EXCHANGE, OK, RawFMU

INST, INIT, STEP, FAILED, TERMINATED, ERR = "instantiated", "initialization", "stepComplete", "stepFailed", "terminated", "error"
ANY = {INST, INIT, STEP, FAILED, TERMINATED, ERR}
MASKS = {  # the standard's table
    "SetDebugLogging": ANY, "Reset": ANY, "SetupExperiment": {INST}, "EnterInitializationMode": {INST},
    "ExitInitializationMode": {INIT}, "Terminate": {STEP, FAILED}, "Get": {INIT, STEP, FAILED, TERMINATED, ERR},
    "Set": {INST, INIT, STEP}, "FMUstate": ANY, "DoStep": {STEP}, "Status": {STEP, FAILED, TERMINATED},
    "CancelStep": {STEP}, "Derivatives": ANY, "DirectionalDerivative": {INIT, STEP, FAILED, TERMINATED},
}
EVENT, CONT = "eventMode", "continuousTimeMode"
ANY_ME = {INST, INIT, EVENT, CONT, TERMINATED, ERR}
ME_MASKS = {  # the standard's table for model exchange (section 3.2.3), lenient where the export crate says so
    "SetDebugLogging": ANY_ME, "Reset": ANY_ME, "SetupExperiment": {INST}, "EnterInitializationMode": {INST},
    "ExitInitializationMode": {INIT}, "Terminate": {EVENT, CONT}, "Get": {INIT, EVENT, CONT, TERMINATED, ERR},
    "Set": {INST, INIT, EVENT, CONT}, "SetDiscrete": {INST, INIT, EVENT}, "FMUstate": ANY_ME,
    "DoStep": set(), "Status": set(), "CancelStep": set(), "Derivatives": ANY_ME,
    "DirectionalDerivative": {INIT, EVENT, CONT, TERMINATED},
    "EnterEventMode": {EVENT, CONT}, "NewDiscreteStates": {EVENT}, "EnterContinuousTimeMode": {EVENT},
    "CompletedIntegratorStep": {CONT}, "SetTime": {EVENT, CONT}, "SetContinuousStates": {CONT},
    "GetEventIndicators": {INIT, EVENT, CONT, TERMINATED}, "GetContinuousStates": {INIT, EVENT, CONT, TERMINATED},
    "GetDerivatives": {INIT, EVENT, CONT, TERMINATED}, "GetNominalsOfContinuousStates": {INST, INIT, EVENT, CONT, TERMINATED},
}
MASKS["SetDiscrete"] = MASKS["Set"]
SEQUENCES = int(os.environ.get("CABLEROBOT_RANDOM_CALLS", "150"))
CALLS = 60


class Reference:
    """What the standard and our conventions say each call returns, and the state after it."""
    masks, initialized = MASKS, {STEP}

    def __init__(self, md):
        self.state, self.time, self.stop = INST, 0.0, None
        self.vars = {v.valueReference: v for v in md.modelVariables}

    def allowed(self, group):
        return self.state in self.masks[group]

    def refuse(self):
        """A bad argument to an allowed call."""
        self.state = ERR
        return ERROR


class MeReference(Reference):
    masks, initialized = ME_MASKS, {EVENT, CONT}


class Runner:
    kind, reference = CO_SIMULATION, Reference

    def __init__(self, raw, rng):
        self.raw, self.rng = raw, rng
        self.md = raw.md
        self.reals = [v for v in self.md.modelVariables if v.type == "Real"]
        self.c = raw.instantiate(kind=self.kind)
        assert self.c
        self.ref = self.reference(self.md)
        self.states = []  # (pointer, time) of FMU states taken in step-complete

    def check(self, name, status, expected, accept=()):
        logged_before = self.logged
        assert status == expected or status in accept, f"{name}: status {status}, expected {expected} (state {self.ref.state})\n{self.raw.text()[-600:]}"
        if status == ERROR:
            assert len(self.raw.messages) > logged_before and self.raw.messages[-1][2] == "logStatusError", f"{name}: an Error without a logged reason"
        return status

    def call(self):
        self.logged = len(self.raw.messages)
        if self.rng.random() < 0.35:
            # Half the time or so, what a master would do next, so that every state is visited often.
            nxt = {INST: self.enter, INIT: self.exit, STEP: self.step, FAILED: self.reset, TERMINATED: self.reset, ERR: self.reset}
            return nxt[self.ref.state]()
        kind = self.rng.choice(["get", "get", "set", "set", "typed", "typed", "step", "step", "step", "lifecycle", "lifecycle", "status", "state", "logging", "unsupported", "constants"])
        getattr(self, kind)()

    def enter(self):
        self.lifecycle("enter")

    def exit(self):
        self.lifecycle("exit")

    # --- the calls ---------------------------------------------------------------------------------------------

    def refs(self, good_type):
        """Value references: mostly valid ones of the right type, sometimes unknown or of another type."""
        roll = self.rng.random()
        vrs = [self.rng.choice(self.reals).valueReference for _ in range(self.rng.randint(1, 4))]
        if roll < 0.1:
            return vrs + [100000], False
        if roll < 0.15 and good_type:
            others = [v.valueReference for v in self.md.modelVariables if v.type != "Real"]
            if others:
                return vrs + [self.rng.choice(others)], False
        return vrs, True

    def get(self):
        vrs, good = self.refs(True)
        n = len(vrs)
        null = self.rng.random() < 0.05
        out = (c_double * n)()
        status = self.raw.GetReal(self.c, None if null else (c_uint * n)(*vrs), n, out)
        if not self.ref.allowed("Get"):
            expected = ERROR
        elif null or not good:
            expected = self.ref.refuse()
        else:
            expected = OK
        self.check("GetReal", status, expected)
        if status == OK and self.ref.state != ERR:
            assert all(math.isfinite(x) for x in out), list(out)

    def typed(self):
        """Get or Set of an Integer, Boolean or String variable, sometimes through the function of another type."""
        others = [v for v in self.md.modelVariables if v.type != "Real"]
        if not others:
            return self.get()
        v = self.rng.choice(others)
        as_type = v.type if self.rng.random() > 0.1 else self.rng.choice(["Integer", "Boolean", "String"])
        vr = (c_uint * 1)(v.valueReference)
        if self.rng.random() < 0.5:
            out = {"Integer": (c_int * 1)(), "Boolean": (c_int * 1)(), "String": (c_char_p * 1)()}[as_type]
            status = getattr(self.raw, f"Get{as_type}")(self.c, vr, 1, out)
            if not self.ref.allowed("Get"):
                expected = ERROR
            elif as_type != v.type:
                expected = self.ref.refuse()
            else:
                expected = OK
            return self.check(f"Get{as_type} {v.name}", status, expected)
        if as_type == "String":
            text = self.rng.choice([b"min-lift", b"centre"]) if v.name == "distribution" else b"x"
            value, valid = (c_char_p * 1)(text), v.name == "distribution"
        elif as_type == "Boolean":
            value, valid = (c_int * 1)(self.rng.choice([0, 1])), True
        else:
            n = self.rng.choice([1, 2, 2, 7, -3])
            low = float(v.min) if getattr(v, "min", None) is not None else -math.inf
            high = float(v.max) if getattr(v, "max", None) is not None else math.inf
            value, valid = (c_int * 1)(n), low <= n <= high
        status = getattr(self.raw, f"Set{as_type}")(self.c, vr, 1, value)
        fixed_now = v.causality == "parameter" and v.variability != "tunable" and self.ref.state in self.ref.initialized
        if not self.ref.allowed("SetDiscrete"):
            expected = ERROR
        elif as_type != v.type or v.causality in ("output", "local", "independent") or fixed_now or not valid:
            expected = self.ref.refuse()
        else:
            expected = OK
        self.check(f"Set{as_type} {v.name}", status, expected)

    def constants(self):
        assert self.raw.GetTypesPlatform() == b"default" and self.raw.GetVersion() == b"2.0"

    def value_for(self, v):
        roll = self.rng.random()
        if roll < 0.05:
            return self.rng.choice([math.nan, math.inf, -math.inf]), False
        if v.causality == "input":
            return self.rng.uniform(-1.0, 1.0) * (0.5 if v.name.startswith(("u", "Td")) else 0.01), True
        start = float(v.start) if v.start is not None else 0.0
        return start * self.rng.uniform(0.95, 1.05), True

    def set(self):
        v = self.rng.choice(self.reals)
        value, finite = self.value_for(v)
        null = self.rng.random() < 0.04
        status = self.raw.SetReal(self.c, (c_uint * 1)(v.valueReference), 1, None if null else (c_double * 1)(value))
        if not self.ref.allowed("Set"):
            expected = ERROR
        elif null or not finite or v.causality in ("output", "local", "independent") or v.variability == "constant":
            expected = self.ref.refuse()
        elif v.causality == "parameter" and v.variability != "tunable" and self.ref.state in self.ref.initialized:
            expected = self.ref.refuse()
        elif v.causality == "parameter" and self.ref.state == CONT:
            expected = self.ref.refuse()  # a tunable parameter changes in event mode, not in continuous time
        else:
            expected = OK
        self.check(f"SetReal {v.name} = {value}", status, expected)

    def step(self):
        roll = self.rng.random()
        h = self.rng.choice([1e-3, 1e-3, 1e-4, 5e-3]) if roll > 0.12 else self.rng.choice([0.0, -1e-3, math.nan])
        t = self.ref.time if self.rng.random() > 0.08 else self.ref.time + self.rng.choice([0.5, -0.5])
        status = self.raw.DoStep(self.c, t, h, 1)
        if not self.ref.allowed("DoStep"):
            return self.check("DoStep", status, ERROR)
        good = h > 0 and abs(t - self.ref.time) < 1e-9 + 1e-6 * h and (self.ref.stop is None or t + h <= self.ref.stop + 1e-9)
        if not good:
            return self.check(f"DoStep({t}, {h})", status, self.ref.refuse())
        status = self.check(f"DoStep({t}, {h})", status, OK, accept=(DISCARD,))
        if status == OK:
            self.ref.time = t + h
        else:
            self.ref.state = FAILED

    def lifecycle(self, what=None):
        what = what or self.rng.choice(["setup", "enter", "exit", "terminate", "reset"])
        if what == "setup":
            start = self.rng.choice([0.0, 0.0, 0.25, math.nan])
            stop_defined = self.rng.random() < 0.5
            stop = self.rng.choice([start + 10.0 if math.isfinite(start) else 1.0, -1.0])
            status = self.raw.SetupExperiment(self.c, 0, 0.0, start, stop_defined, stop)
            if not self.ref.allowed("SetupExperiment"):
                return self.check("SetupExperiment", status, ERROR)
            if not math.isfinite(start) or (stop_defined and stop < start):
                return self.check(f"SetupExperiment({start}, {stop_defined}, {stop})", status, self.ref.refuse())
            self.check("SetupExperiment", status, OK)
            self.ref.time, self.ref.stop = start, (stop if stop_defined else None)
        elif what == "enter":
            status = self.raw.EnterInitializationMode(self.c)
            self.check("EnterInitializationMode", status, OK if self.ref.allowed("EnterInitializationMode") else ERROR)
            if status == OK:
                self.ref.state = INIT
        elif what == "exit":
            status = self.raw.ExitInitializationMode(self.c)
            self.check("ExitInitializationMode", status, OK if self.ref.allowed("ExitInitializationMode") else ERROR)
            if status == OK:
                self.ref.state = STEP
        elif what == "terminate":
            status = self.raw.Terminate(self.c)
            self.check("Terminate", status, OK if self.ref.allowed("Terminate") else ERROR)
            if status == OK:
                self.ref.state = TERMINATED
        else:
            self.reset()

    def reset(self):
        self.logged = len(self.raw.messages)
        status = self.raw.Reset(self.c)
        self.check("Reset", status, OK)
        self.ref.state, self.ref.time, self.ref.stop = INST, 0.0, None
        for s, *_ in self.states:
            self.raw.FreeFMUstate(self.c, byref(s))
        self.states = []

    def status(self):
        kind = self.rng.choice([0, 1, 2, 3, 4])  # fmi2DoStepStatus, PendingStatus, LastSuccessfulTime, Terminated, ...
        which = self.rng.choice(["Status", "Real", "Boolean", "Integer", "String"])
        if which == "Status":
            status = self.raw.GetStatus(self.c, kind, byref(c_int()))
            expected = DISCARD
        elif which == "Real":
            value = c_double()
            status = self.raw.GetRealStatus(self.c, kind, byref(value))
            expected = OK if kind == 2 else DISCARD
        elif which == "Boolean":
            status = self.raw.GetBooleanStatus(self.c, kind, byref(c_int()))
            expected = OK if kind == 3 else DISCARD
        elif which == "Integer":
            status, expected = self.raw.GetIntegerStatus(self.c, kind, byref(c_int())), DISCARD
        else:
            status, expected = self.raw.GetStringStatus(self.c, kind, byref(c_char_p())), DISCARD
        self.check(f"Get{which}Status({kind})", status, expected if self.ref.allowed("Status") else ERROR)
        if which == "Real" and status == OK and self.ref.state == STEP:
            assert abs(value.value - self.ref.time) < 1e-12, (value.value, self.ref.time)

    def state(self):
        what = self.rng.choice(["get", "get", "set", "serialize", "null"])
        if what == "null":
            return self.check("GetFMUstate(NULL)", self.raw.GetFMUstate(self.c, None), ERROR)
        if what == "get":
            s = c_void_p()
            status = self.check("GetFMUstate", self.raw.GetFMUstate(self.c, byref(s)), OK)
            if self.ref.state in self.ref.initialized:
                self.states.append((s, self.ref.time, self.ref.state))
            else:
                self.raw.FreeFMUstate(self.c, byref(s))
        elif what == "set" and self.states and self.ref.state in self.ref.initialized:
            s, t, state = self.rng.choice(self.states)
            self.check("SetFMUstate", self.raw.SetFMUstate(self.c, s), OK)
            self.ref.time, self.ref.state = t, state
        elif what == "serialize" and self.states:
            s, t, state = self.rng.choice(self.states)
            size = c_size_t()
            self.check("SerializedFMUstateSize", self.raw.SerializedFMUstateSize(self.c, s, byref(size)), OK)
            buf = ctypes.create_string_buffer(size.value)
            self.check("SerializeFMUstate", self.raw.SerializeFMUstate(self.c, s, buf, size.value), OK)
            blob = bytearray(buf.raw)
            damaged = self.rng.random() < 0.5
            if damaged:
                blob[self.rng.randrange(len(blob))] ^= 1 << self.rng.randrange(8)
            back = c_void_p()
            status = self.raw.DeSerializeFMUstate(self.c, bytes(blob), len(blob), byref(back))
            self.check("DeSerializeFMUstate", status, ERROR if damaged else OK)
            if status == OK:
                if self.ref.state in self.ref.initialized:
                    self.states.append((back, t, state))
                else:
                    self.raw.FreeFMUstate(self.c, byref(back))

    def logging(self):
        roll = self.rng.random()
        if roll < 0.4:
            status, expected = self.raw.SetDebugLogging(self.c, 1, 0, None), OK
        elif roll < 0.8:
            status, expected = self.raw.SetDebugLogging(self.c, 0, 1, (c_char_p * 1)(b"logEvents")), OK
        else:
            status = self.raw.SetDebugLogging(self.c, 1, 1, (c_char_p * 1)(b"logNoSuchThing"))
            expected = self.ref.refuse() if self.ref.allowed("SetDebugLogging") else ERROR
        self.check("SetDebugLogging", status, expected)

    def unsupported(self):
        which = self.rng.choice(["CancelStep", "GetDirectionalDerivative", "SetRealInputDerivatives", "GetRealOutputDerivatives"])
        expected = ERROR
        if which == "CancelStep":
            status = self.raw.CancelStep(self.c)
        elif which == "GetDirectionalDerivative":
            # Nothing asked: fine where the FMU provides directional derivatives and the state allows them.
            status = self.raw.GetDirectionalDerivative(self.c, None, 0, None, 0, None, None)
            if self.md.modelExchange.providesDirectionalDerivative and self.ref.allowed("DirectionalDerivative"):
                expected = OK
        else:
            vr, order, value = (c_uint * 1)(self.reals[0].valueReference), (c_int * 1)(1), (c_double * 1)(0.5)
            status = getattr(self.raw, which)(self.c, vr, 1, order, value)
        self.check(which, status, expected)

    def recover(self):
        """Reset, then a short simulation: the instance is usable again."""
        self.reset()
        for name, status in [("SetupExperiment", self.raw.SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0)),
                             ("EnterInitializationMode", self.raw.EnterInitializationMode(self.c)),
                             ("ExitInitializationMode", self.raw.ExitInitializationMode(self.c))]:
            assert status == OK, f"after Reset, {name}: {status}\n{self.raw.text()[-400:]}"
        for k in range(3):
            assert self.raw.DoStep(self.c, k * 1e-3, 1e-3, 1) == OK, self.raw.text()[-400:]

    def close(self):
        for s, *_ in self.states:
            self.raw.FreeFMUstate(self.c, byref(s))
        self.raw.FreeInstance(self.c)


class MeRunner(Runner):
    """The same random calls on a model-exchange instance: the co-simulation calls are always refused, and the
    model-exchange calls take the place of DoStep."""
    kind, reference = MODEL_EXCHANGE, MeReference

    def call(self):
        self.logged = len(self.raw.messages)
        if self.rng.random() < 0.35:
            nxt = {INST: self.enter, INIT: self.exit, EVENT: self.me, CONT: self.me, TERMINATED: self.reset, ERR: self.reset}
            return nxt[self.ref.state]()
        kind = self.rng.choice(["get", "set", "typed", "me", "me", "me", "me", "step", "lifecycle", "lifecycle", "status",
                                "state", "logging", "unsupported", "constants"])
        getattr(self, kind)()

    def lifecycle(self, what=None):
        what = what or self.rng.choice(["setup", "enter", "exit", "terminate", "reset"])
        if what != "exit":
            return super().lifecycle(what)
        status = self.raw.ExitInitializationMode(self.c)
        self.check("ExitInitializationMode", status, OK if self.ref.allowed("ExitInitializationMode") else ERROR)
        if status == OK:
            self.ref.state = EVENT

    def me(self):
        n, nz = len(self.md.derivatives), self.md.numberOfEventIndicators
        which = self.rng.choice(["EnterEventMode", "NewDiscreteStates", "EnterContinuousTimeMode", "CompletedIntegratorStep",
                                 "SetTime", "SetContinuousStates", "GetEventIndicators", "GetContinuousStates",
                                 "GetDerivatives", "GetNominalsOfContinuousStates"])
        wrong = self.rng.random() < 0.08  # a wrong array length, a NULL pointer or a non-finite value
        allowed = self.ref.allowed(which)
        if which in ("EnterEventMode", "EnterContinuousTimeMode"):
            status = getattr(self.raw, which)(self.c)
            self.check(which, status, OK if allowed else ERROR)
            if status == OK:
                self.ref.state = EVENT if which == "EnterEventMode" else CONT
        elif which == "NewDiscreteStates":
            info = fmi2EventInfo()
            status = self.raw.NewDiscreteStates(self.c, None if wrong else byref(info))
            self.check(which, status, ERROR if not allowed else self.ref.refuse() if wrong else OK)
            if status == OK:
                assert not info.newDiscreteStatesNeeded and not info.terminateSimulation
        elif which == "CompletedIntegratorStep":
            event, terminate = c_int(7), c_int(7)
            status = self.raw.CompletedIntegratorStep(self.c, 1, None if wrong else byref(event), byref(terminate))
            self.check(which, status, ERROR if not allowed else self.ref.refuse() if wrong else OK)
            if status == OK:
                assert (event.value, terminate.value) == (0, 0)
        elif which == "SetTime":
            t = math.nan if wrong else self.ref.time + self.rng.choice([0.0, 1e-3, 1e-2])
            status = self.check(which, self.raw.SetTime(self.c, t), ERROR if not allowed else self.ref.refuse() if wrong else OK)
            if status == OK:
                self.ref.time = t
        elif which == "SetContinuousStates":
            status, x = self.raw.array("GetContinuousStates", self.c, n) if self.ref.state != ERR else (ERROR, [0.0] * n)
            if wrong:
                x = x + [0.0] if self.rng.random() < 0.5 or not x else x[:-1] + [math.nan]
            else:
                x = [v * self.rng.uniform(0.999, 1.001) for v in x]
            status = self.raw.SetContinuousStates(self.c, (c_double * len(x))(*x) if x else None, len(x))
            self.check(which, status, ERROR if not allowed else self.ref.refuse() if wrong else OK)
        else:
            size = {"GetEventIndicators": nz}.get(which, n) + (1 if wrong else 0)
            status, values = self.raw.array(which, self.c, size)
            self.check(f"{which}({size})", status, ERROR if not allowed else self.ref.refuse() if wrong else OK)
            if status == OK:
                assert all(math.isfinite(v) for v in values), (which, values)

    def recover(self):
        """Reset, then initialization, an event iteration and a few evaluations: the instance is usable again."""
        self.reset()
        n = len(self.md.derivatives)
        for name, status in [("SetupExperiment", self.raw.SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0)),
                             ("EnterInitializationMode", self.raw.EnterInitializationMode(self.c)),
                             ("ExitInitializationMode", self.raw.ExitInitializationMode(self.c)),
                             ("NewDiscreteStates", self.raw.new_discrete_states(self.c)[0]),
                             ("EnterContinuousTimeMode", self.raw.EnterContinuousTimeMode(self.c)),
                             ("SetTime", self.raw.SetTime(self.c, 1e-3)),
                             ("GetDerivatives", self.raw.array("GetDerivatives", self.c, n)[0])]:
            assert status == OK, f"after Reset, {name}: {status}\n{self.raw.text()[-400:]}"


@pytest.mark.parametrize("interface", ["CS", "ME"])
@pytest.mark.parametrize("which", ["plant", "controller", "drives", "robot_plant", "robot_controller"])
def test_random_call_sequences_follow_the_reference_state_machine(which, interface, request, tmp_path):
    raw = RawFMU(request.getfixturevalue(f"{which}_fmu"), tmp_path / which)
    calls = 0
    for seed in range(SEQUENCES):
        rng = random.Random(f"{which}-{interface}-{seed}" if interface == "ME" else f"{which}-{seed}")
        runner = (MeRunner if interface == "ME" else Runner)(raw, rng)
        try:
            for _ in range(CALLS):
                runner.call()
                calls += 1
            runner.recover()
        except AssertionError as e:
            raise AssertionError(f"{which}, sequence {seed}: {e}") from None
        finally:
            runner.close()
        raw.messages.clear()
    print(f"{which} ({interface}): {SEQUENCES} sequences, {calls} random calls")
