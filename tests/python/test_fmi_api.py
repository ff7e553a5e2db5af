"""The FMI 2.0 state machine and error behaviour, through ctypes on the real binaries."""

import ctypes
import math
from ctypes import byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest

from fmi_raw import DISCARD, ERROR, MODEL_EXCHANGE, OK, RawFMU


@pytest.fixture
def plant(plant_fmu, tmp_path):
    return RawFMU(plant_fmu, tmp_path / "plant")


@pytest.fixture
def controller(controller_fmu, tmp_path):
    return RawFMU(controller_fmu, tmp_path / "controller")


# What the FMU-independent tests need of each FMU: four Real inputs to drive it and values for them, outputs
# that move when it runs, an output to refuse a Set of, a fixed parameter, and an invalid parameter value with
# a fragment of the message that must name it.
PROFILES = {
    "plant": dict(inputs=["u[1]", "u[2]", "u[3]", "u[4]"], u=[-0.3, -0.9, -0.3, -0.9], observed=["x", "y", "phi", "q[1]", "qdot[3]"],
                  calculated="tension[1]", fixed=("m", 3.0), invalid=("m", -1.0, "mass m")),
    "controller": dict(inputs=["x", "y", "phi", "omega"], u=[0.001, -0.002, 0.003, 0.01], observed=["u[1]", "u[2]", "e_x", "lambda"],
                       calculated="lambda", fixed=("r", 0.04), invalid=("r", -1.0, "r")),
    "drives": dict(inputs=["u_cmd[1]", "u_cmd[2]", "u_cmd[3]", "u_cmd[4]"], u=[-0.3, -0.9, -2.0, -5.0],
                   observed=["u[1]", "u[2]", "current[3]", "voltage[4]"], calculated="current[1]", fixed=("R", 0.5),
                   invalid=("L", -1.0, "parameter L must be")),
}


@pytest.fixture(params=list(PROFILES))
def fmu(request, tmp_path):
    raw = RawFMU(request.getfixturevalue(f"{request.param}_fmu"), tmp_path / request.param)
    raw.profile = PROFILES[request.param]
    return raw


def test_platform_and_version(fmu):
    assert fmu.GetTypesPlatform() == b"default"
    assert fmu.GetVersion() == b"2.0"


def test_instantiate_refuses_wrong_guid_and_type_with_a_logged_reason(fmu):
    assert not fmu.instantiate(guid=b"{00000000-0000-0000-0000-000000000000}")
    assert "GUID" in fmu.text()
    assert not fmu.instantiate(kind=7)
    assert "fmuType = 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)" in fmu.text()
    me = fmu.instantiate(kind=MODEL_EXCHANGE)
    assert me, "one archive, both interfaces"
    fmu.FreeInstance(me)
    assert not fmu.instantiate(name=b"")
    assert "instanceName" in fmu.text()
    # The logger gets the environment pointer unchanged.
    assert set(fmu.environments) == {0xC0FFEE}


def test_instantiate_accepts_null_and_percent_encoded_resource_locations(fmu):
    for resources in (None, b"file:/tmp/some%20dir/resources", b"file:///tmp/x"):
        c = fmu.Instantiate(b"r", 1, fmu.md.guid.encode(), resources, byref(fmu.callbacks), 0, 0)
        assert c, fmu.text()
        fmu.FreeInstance(c)


def test_logger_receives_a_copy_of_the_instance_name(fmu):
    name = ctypes.create_string_buffer(b"original")
    c = fmu.Instantiate(name, 1, fmu.md.guid.encode(), None, byref(fmu.callbacks), 0, 1)
    name.value = b"changed!"
    fmu.DoStep(c, 0.0, 1e-3, 1)  # illegal in state instantiated: logs an error
    assert fmu.messages[-1][0] == "original"
    assert "fmi2DoStep: Illegal call sequence." in fmu.messages[-1][3]
    assert fmu.messages[-1][2] == "logStatusError"
    fmu.FreeInstance(c)


def test_illegal_call_sequences_are_errors(fmu):
    out = fmu.profile["observed"][:1]
    c = fmu.instantiate()
    assert fmu.ExitInitializationMode(c) == ERROR
    assert fmu.Terminate(c) == ERROR
    status, _ = fmu.get_real(c, out)
    assert status == ERROR  # no Get before initialization mode
    assert "Illegal call sequence" in fmu.text()
    assert fmu.EnterInitializationMode(c) == OK
    assert fmu.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == ERROR
    assert fmu.ExitInitializationMode(c) == OK
    assert fmu.EnterInitializationMode(c) == ERROR
    assert fmu.DoStep(c, 0.0, 1e-3, 1) == OK
    assert fmu.Terminate(c) == OK
    assert fmu.DoStep(c, 1e-3, 1e-3, 1) == ERROR
    assert fmu.get_real(c, out)[0] == OK  # Get after Terminate is fine
    assert fmu.Reset(c) == OK
    assert fmu.EnterInitializationMode(c) == OK
    fmu.FreeInstance(c)


def test_get_in_initialization_mode_reflects_parameters(plant):
    c = plant.instantiate()
    assert plant.set_real(c, ["x0", "y0"], [0.1, -0.2]) == OK
    assert plant.EnterInitializationMode(c) == OK
    assert plant.get_real(c, ["x", "y"]) == (OK, [0.1, -0.2])
    assert plant.set_real(c, ["x0"], [0.2]) == OK  # libcosim sets parameters in initialization mode
    assert plant.get_real(c, ["x"]) == (OK, [0.2])
    plant.FreeInstance(c)


def test_bad_value_references_and_null_arrays(fmu):
    c = fmu.ready()
    out = (c_double * 1)()
    assert fmu.GetReal(c, (c_uint * 1)(100000), 1, out) == ERROR
    assert "unknown value reference 100000" in fmu.text()
    c = fmu.ready()
    assert fmu.GetReal(c, None, 1, out) == ERROR
    assert "NULL" in fmu.text()
    c = fmu.ready()
    assert fmu.GetReal(c, None, 0, None) == OK
    ints = (c_int * 1)()
    assert fmu.GetInteger(c, fmu.refs(fmu.profile["observed"][:1]), 1, ints) == ERROR
    assert "is Real, not Integer" in fmu.text()


def test_set_rules(fmu):
    c = fmu.ready()
    assert fmu.set_real(c, [fmu.profile["calculated"]], [1.0]) == ERROR
    assert "calculated output" in fmu.text()
    c = fmu.ready()
    name, value = fmu.profile["fixed"]
    assert fmu.set_real(c, [name], [value]) == ERROR
    assert f"{name} is a fixed parameter" in fmu.text()


def test_plant_integer_range(plant):
    c = plant.ready()
    ints = (c_int * 1)(7)
    assert plant.SetInteger(c, plant.refs(["solver"]), 1, ints) == ERROR


def test_invalid_parameter_is_named_at_initialization(fmu):
    name, value, named = fmu.profile["invalid"]
    c = fmu.instantiate()
    assert fmu.set_real(c, [name], [value]) == OK
    assert fmu.EnterInitializationMode(c) == OK
    assert fmu.ExitInitializationMode(c) == ERROR
    assert named in fmu.text() and "-1" in fmu.text(), fmu.text()


def test_nan_input_is_a_clear_error_and_get_still_answers(fmu):
    c = fmu.ready()
    name = fmu.profile["inputs"][1]
    assert fmu.set_real(c, [name], [math.nan]) == ERROR
    assert f"{name} = NaN is not finite" in fmu.text(), fmu.text()
    status, values = fmu.get_real(c, fmu.profile["observed"])
    assert status == OK and all(math.isfinite(v) for v in values)
    assert fmu.DoStep(c, 0.0, 1e-3, 1) == ERROR  # the error state allows no stepping
    assert fmu.Reset(c) == OK


def test_do_step_checks_time_step_and_stop_time(fmu):
    c = fmu.ready(stop=0.002)
    assert fmu.DoStep(c, 0.0, 0.0, 1) == ERROR
    assert "must be > 0" in fmu.text()
    c = fmu.ready(stop=0.002)
    assert fmu.DoStep(c, 0.5, 1e-3, 1) == ERROR
    assert "does not match" in fmu.text()
    c = fmu.ready(stop=0.002)
    assert fmu.DoStep(c, 0.0, 1e-3, 1) == OK
    assert fmu.DoStep(c, 0.0009999999999, 1e-3, 1) == OK  # accumulated master time is tolerated
    assert fmu.DoStep(c, 0.002, 1e-3, 1) == ERROR
    assert "stop time" in fmu.text()
    c = fmu.ready()  # stopTimeDefined = 0: no limit
    assert fmu.DoStep(c, 0.0, 25.0, 1) in (OK, DISCARD)


def test_status_queries(fmu):
    c = fmu.ready()
    assert fmu.DoStep(c, 0.0, 1e-3, 1) == OK
    t = c_double()
    assert fmu.GetRealStatus(c, 2, byref(t)) == OK and t.value == pytest.approx(1e-3)
    b = c_int(7)
    assert fmu.GetBooleanStatus(c, 3, byref(b)) == OK and b.value == 0
    s = c_int()
    assert fmu.GetStatus(c, 0, byref(s)) == DISCARD
    assert fmu.CancelStep(c) == ERROR
    # Nothing asked: the plant provides directional derivatives (an empty answer), the others do not.
    provided = fmu.md.coSimulation.providesDirectionalDerivative
    assert fmu.GetDirectionalDerivative(c, None, 0, None, 0, None, None) == (OK if provided else ERROR)


def test_set_debug_logging(fmu):
    c = fmu.ready()
    assert fmu.SetDebugLogging(c, 1, 0, None) == OK
    cats = (c_char_p * 1)(b"logEvents")
    assert fmu.SetDebugLogging(c, 0, 1, cats) == OK
    bad = (c_char_p * 1)(b"logNoSuchThing")
    assert fmu.SetDebugLogging(c, 1, 1, bad) == ERROR
    assert "unknown log category" in fmu.text()


def test_diverging_plant_discards_the_step_and_keeps_the_last_good_state(plant):
    # Very stiff cables with a coarse RK4 step: the integration is unstable and blows up.
    c = plant.ready(K=1e9, solver_step=1e-3, integers={"solver": 1})
    t, status = 0.0, OK
    while status == OK and t < 10.0:
        status = plant.DoStep(c, t, 0.01, 1)
        if status == OK:
            t += 0.01
    assert status == DISCARD, plant.text()
    assert "discarded" in plant.text()
    last = c_double()
    assert plant.GetRealStatus(c, 2, byref(last)) == OK and last.value == pytest.approx(t)
    status, values = plant.get_real(c, ["x", "y", "phi"])
    assert status == OK and all(math.isfinite(v) for v in values)
    assert plant.DoStep(c, t, 0.01, 1) == ERROR  # step failed: only Terminate, Get, Reset, ...
    assert plant.Terminate(c) == OK


def _serialize(fmu, c, state):
    size = c_size_t()
    assert fmu.SerializedFMUstateSize(c, state, byref(size)) == OK
    buf = ctypes.create_string_buffer(size.value)
    assert fmu.SerializeFMUstate(c, state, buf, size.value) == OK
    return buf.raw


def _run(fmu, c, t0, steps, u):
    fmu.set_real(c, fmu.profile["inputs"], u)
    for k in range(steps):
        assert fmu.DoStep(c, t0 + k * 1e-3, 1e-3, 0) == OK
    return fmu.get_real(c, fmu.profile["observed"])[1]


def test_fmu_state_round_trips_bit_identically(fmu):
    plant = fmu
    u = fmu.profile["u"]
    c = plant.ready()
    _run(plant, c, 0.0, 50, u)
    state = c_void_p()
    assert plant.GetFMUstate(c, byref(state)) == OK
    expected = _run(plant, c, 0.05, 50, u)
    assert plant.SetFMUstate(c, state) == OK
    assert _run(plant, c, 0.05, 50, u) == expected
    blob = _serialize(plant, c, state)
    assert plant.FreeFMUstate(c, byref(state)) == OK and not state.value
    # Into a fresh instance: continues bit-identically.
    fresh = plant.ready()
    restored = c_void_p()
    assert plant.DeSerializeFMUstate(fresh, blob, len(blob), byref(restored)) == OK
    assert plant.SetFMUstate(fresh, restored) == OK
    assert _run(plant, fresh, 0.05, 50, u) == expected
    # Truncated and corrupted buffers are rejected.
    for bad in (blob[:-1], blob[:10], blob[:40] + bytes([blob[40] ^ 1]) + blob[41:]):
        other = c_void_p()
        assert plant.DeSerializeFMUstate(fresh, bad, len(bad), byref(other)) == ERROR
    assert "corrupt" in plant.text() or "truncated" in plant.text()
    size = c_size_t()
    buf = ctypes.create_string_buffer(len(blob) - 1)
    assert plant.SerializeFMUstate(fresh, restored, buf, len(blob) - 1) == ERROR


def test_state_of_another_fmu_is_rejected(plant_fmu, controller, tmp_path):
    c = controller.ready()
    state = c_void_p()
    assert controller.GetFMUstate(c, byref(state)) == OK
    blob = _serialize(controller, c, state)
    plant = RawFMU(plant_fmu, tmp_path / "plant")  # created last: fmpy's logger proxy serves the newest harness
    p = plant.ready()
    other = c_void_p()
    assert plant.DeSerializeFMUstate(p, blob, len(blob), byref(other)) == ERROR
    assert "another FMU" in plant.text()


def test_instances_are_independent(fmu):
    a, b = fmu.ready(), fmu.ready()
    assert _run(fmu, a, 0.0, 20, fmu.profile["u"]) != _run(fmu, b, 0.0, 20, [0.0] * 4)


def test_controller_output_follows_set_inputs_without_a_step(controller):
    c = controller.ready()
    _, before = controller.get_real(c, ["u[1]"])
    assert controller.set_real(c, ["y"], [-0.01]) == OK
    _, after = controller.get_real(c, ["u[1]"])
    assert before != after


def test_controller_string_and_integer_parameters(controller):
    c = controller.instantiate()
    s = (c_char_p * 1)()
    vr = controller.refs(["distribution"])
    assert controller.SetString(c, vr, 1, (c_char_p * 1)(b"centre")) == OK
    assert controller.SetInteger(c, controller.refs(["reference"]), 1, (c_int * 1)(2)) == OK
    assert controller.EnterInitializationMode(c) == OK
    assert controller.GetString(c, vr, 1, s) == OK and s[0] == b"centre"
    assert controller.ExitInitializationMode(c) == OK
    c = controller.instantiate()
    assert controller.SetString(c, vr, 1, (c_char_p * 1)(b"uniform")) == OK
    assert controller.EnterInitializationMode(c) == OK
    assert controller.ExitInitializationMode(c) == ERROR
    assert "distribution" in controller.text()
    flag = (c_int * 1)()
    assert controller.GetBoolean(c, controller.refs(["tensions_feasible"]), 1, flag) == OK


def test_instances_run_concurrently_in_threads(fmu):
    import threading

    plant = fmu
    torques = [[x - 0.01 * k for x in fmu.profile["u"]] for k in range(4)]

    def simulate(u, out, index):
        c = plant.ready()
        out[index] = _run(plant, c, 0.0, 300, u)
        plant.FreeInstance(c)

    sequential = [None] * 4
    for k, u in enumerate(torques):
        simulate(u, sequential, k)
    concurrent = [None] * 4
    threads = [threading.Thread(target=simulate, args=(u, concurrent, k)) for k, u in enumerate(torques)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert concurrent == sequential
    assert len({tuple(r) for r in sequential}) == 4, "different torques give different results"
