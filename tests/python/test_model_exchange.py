"""Model exchange from the outside: every FMU is also an ME FMU in the same archive, fmpy validates it and
simulates it with CVODE, and the ME equations are the CS model's (the plant fed the same torques agrees with the
CS plant; the ME controller's derivatives are its tracking errors and its outputs those of the CS controller for
the same inputs and integral; the drives' limits are events)."""

import ctypes

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import closed_loop
from conftest import FMU_DIR
from fmi_raw import CO_SIMULATION, ERROR, MODEL_EXCHANGE, OK, RawFMU

ALL = ["CableRobotPlant", "CableRobotController", "CableRobotDrives", "examples/MassSpring", "examples/Passthrough",
       "examples/BouncingBall"]
STATES = {"CableRobotPlant": 14, "CableRobotController": 3, "CableRobotDrives": 8, "examples/MassSpring": 2,
          "examples/Passthrough": 0, "examples/BouncingBall": 2}
INDICATORS = {"CableRobotPlant": 4, "CableRobotController": 0, "CableRobotDrives": 8, "examples/MassSpring": 0,
              "examples/Passthrough": 0, "examples/BouncingBall": 1}


def path(name):
    p = FMU_DIR / f"{name}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo xtask fmu` first")
    return str(p)


@pytest.mark.parametrize("name", ALL)
def test_each_fmu_is_a_valid_me_and_cs_fmu_and_simulates_both_ways(name):
    fmu = path(name)
    assert validate_fmu(fmu) == []
    md = read_model_description(fmu, validate_model_structure=True)
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert (len(md.derivatives), md.numberOfEventIndicators) == (STATES[name], INDICATORS[name])
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9, stop_time=0.5,
                      output_interval=0.01)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=0.5, output_interval=0.01)
    assert me["time"][-1] == cs["time"][-1] == 0.5
    for column in me.dtype.names:
        assert np.all(np.isfinite(me[column])), column
    # Left alone (the plant falls on its cables, the drives rest), ME and CS agree at the end to the solvers'
    # tolerances (the precise comparisons are the tests below). Not the controller: its CS integral is sampled
    # (I += h e at each step) by design, its ME integral exact.
    if name == "CableRobotController":
        return
    for column in me.dtype.names:
        a, b = float(me[column][-1]), float(cs[column][-1])
        assert abs(a - b) <= 1e-5 * max(1.0, abs(b)), column


def test_the_me_mass_spring_is_the_closed_form_damped_oscillator():
    result = simulate_fmu(path("examples/MassSpring"), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                          stop_time=5.0, output_interval=0.01, start_values={"k": 9.0, "x0": 0.5}, output=["x", "der(v)"])
    t = result["time"]
    m, k, c = 1.0, 9.0, 0.5
    w, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    wd = w * np.sqrt(1 - zeta**2)
    exact = 0.5 * np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t))
    assert np.max(np.abs(result["x"] - exact)) < 1e-7
    assert result["der(v)"][0] == pytest.approx(-k * 0.5 / m)


def test_the_me_bouncing_ball_bounces_where_the_closed_form_says():
    result = simulate_fmu(path("examples/BouncingBall"), fmi_type="ModelExchange", solver="CVode",
                          relative_tolerance=1e-10, stop_time=1.0, output_interval=1e-3, record_events=True)
    first = np.sqrt(2.0 / 9.81)
    t = result["time"]
    events = t[1:][t[1:] == t[:-1]]
    assert abs(events[0] - first) < 1e-8, (events[0], first)
    k = np.argmin(np.abs(t - 0.9))
    since = t[k] - first
    v1 = 0.7 * 9.81 * first
    assert abs(result["h"][k] - (v1 * since - 0.5 * 9.81 * since**2)) < 1e-7


def held(times, values, names):
    """An fmpy input table that holds each row's values until the next row (a zero-order hold, as a CS master's
    communication steps do): every time after the first appears twice, before and after the jump."""
    rows = [(times[0], *values[0])]
    for k in range(1, len(times)):
        rows.append((times[k], *values[k - 1]))
        rows.append((times[k], *values[k]))
    return np.array(rows, dtype=[("time", float)] + [(n, float) for n in names])


def cs_plant_fed(plant, times, torques, values):
    """The CS plant stepped at the table's times with each row's torques held; returns its outputs per row."""
    s = closed_loop.Slave(plant, "plant")
    try:
        s.start(None)
        s.set_values(values)
        u = s.refs(closed_loop.TORQUES)
        s.set_real(u, list(torques[0]))
        s.enter_initialization_mode()
        s.fmu.exitInitializationMode()
        out = s.refs(["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)])
        rows = [s.get_real(out)]
        for k in range(1, len(times)):
            s.set_real(u, list(torques[k - 1]))
            s.do_step(times[k - 1], times[k] - times[k - 1])
            rows.append(s.get_real(out))
        s.fmu.terminate()
        return np.array(rows)
    finally:
        s.close()


# The CS plant's own Dormand-Prince has converged to 1e-12 rad here (checked against rtol 1e-11); CVODE's BDF,
# restarted at each of the 20000 torque jumps, needs 1e-13 for 2e-8 (1e-11 gives 2e-6, 1e-12 gives 2e-7).
TIGHT = {"rtol": 1e-12, "atol": 1e-14}
CVODE_RTOL = 1e-13


def fed_runs(plant_fmu, controller_fmu, corrective, stop, rtol=CVODE_RTOL):
    """The torques of a closed-loop CS run, fed to the ME plant (CVODE, tight) and to the CS plant (its own
    Dormand-Prince, tight): (times, CS rows, ME result)."""
    times, rows, _ = closed_loop.run(plant_fmu, controller_fmu, stop=stop, corrective=corrective, runaway=1e9)
    torques = rows[:, 11:15]
    cs = cs_plant_fed(plant_fmu, times, torques, TIGHT)
    me = simulate_fmu(plant_fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                      stop_time=times[-1], output_interval=times[1] - times[0], start_values=TIGHT,
                      input=held(times, torques, closed_loop.TORQUES), record_events=True,
                      output=["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)])
    return times, cs, me


def test_the_me_plant_fed_a_composite_runs_torques_agrees_with_the_cs_plant(plant_fmu, controller_fmu):
    times, cs, me = fed_runs(plant_fmu, controller_fmu, corrective=True, stop=20.0)
    # The rows at the sampling instants (after each input jump: the last row of each time).
    last = np.r_[me["time"][1:] != me["time"][:-1], True]
    me_t = me["time"][last]
    assert np.allclose(me_t, times, atol=1e-9, rtol=0)
    for j, name in enumerate(["x", "y", "phi"]):
        gap = np.max(np.abs(me[name][last] - cs[:, j]))
        assert gap < 1e-7, f"{name}: ME and CS plants differ by {gap:.2e}"


def test_the_rigid_only_runs_slack_events_are_located_where_a_tension_crosses_zero(plant_fmu, controller_fmu):
    # The rigid law alone runs away from t = 2 s; its first cable goes slack at 10.65 s.
    # Locating the kinks needs no extreme tolerance (and at 1e-13 CVODE cannot pass them).
    times, cs, me = fed_runs(plant_fmu, controller_fmu, corrective=False, stop=10.8, rtol=1e-9)
    tensions = np.column_stack([me[f"tension[{i}]"] for i in range(1, 5)])
    slack = tensions <= 0.0
    changes = np.nonzero(np.any(slack[1:] != slack[:-1], axis=1))[0]
    assert len(changes) > 0, "the rigid-only run has cables going slack"
    # Every change of a cable's slack/taut state happens at an event the solver located: fmpy records an event as
    # two rows at the same time (before and after it), the change shows at one of them, and the tension there is
    # zero to the solver's resolution.
    t = me["time"]
    at_event = np.zeros(len(t), dtype=bool)
    at_event[:-1] |= t[1:] == t[:-1]
    at_event[1:] |= t[1:] == t[:-1]
    for k in changes:
        j = k + 1 if at_event[k + 1] else k
        assert at_event[j], f"a cable's slack state changes between t = {t[k]} and {t[k + 1]}, at no event"
        crossing = np.nonzero(slack[k + 1] != slack[k])[0]
        assert np.all(np.abs(tensions[j, crossing]) < 1e-3), (t[j], tensions[j, crossing])
    # The first one lies in the sampling interval in which the CS plant fed the same torques first shows a slack cable.
    first_cs = np.nonzero(np.any(cs[:, 3:7] <= 0.0, axis=1))[0][0]
    assert times[first_cs - 1] < t[changes[0] + 1] <= times[first_cs], (t[changes[0] + 1], times[first_cs])
    print(f"{len(changes)} slack changes, each at a located event")


def test_the_me_controllers_derivatives_are_its_errors_and_its_outputs_the_cs_controllers(controller_fmu, tmp_path):
    inputs = {"x": 0.01, "y": 0.3, "phi": 0.02, "vx": 0.1, "vy": -0.2, "omega": 0.05,
              **{f"L1dot[{i}]": 0.01 * i for i in range(1, 5)}, **{f"L2dot[{i}]": -0.02 * i for i in range(1, 5)}}
    outputs = ["e_x", "e_y", "e_phi", "lambda"] + closed_loop.TORQUES + [f"tension_cmd[{i}]" for i in range(1, 5)]
    integral = ["I_x", "I_y", "I_phi"]
    names, values = list(inputs), list(inputs.values())

    # The CS controller: one step of 1 s from t = 0.7 samples I = 1 s * e(0.7); read at t = 1.7.
    cs = RawFMU(controller_fmu, tmp_path / "cs")
    s = cs.instantiate(kind=CO_SIMULATION)
    assert cs.SetupExperiment(s, 0, 0.0, 0.7, 0, 0.0) == OK
    assert cs.set_real(s, names, values) == OK
    assert cs.EnterInitializationMode(s) == OK and cs.ExitInitializationMode(s) == OK
    status, errors_before = cs.get_real(s, ["e_x", "e_y", "e_phi"])
    assert cs.DoStep(s, 0.7, 1.0, 1) == OK
    status, sampled = cs.get_real(s, integral)
    assert sampled == errors_before, "I = h e with h = 1"
    cs_outputs = cs.get_real(s, outputs)[1]

    # The ME controller at the same time, inputs and integral.
    me = RawFMU(controller_fmu, tmp_path / "me")
    c = me.instantiate(kind=MODEL_EXCHANGE)
    assert me.set_real(c, names, values) == OK
    assert me.EnterInitializationMode(c) == OK and me.ExitInitializationMode(c) == OK
    status, info = me.new_discrete_states(c)
    assert status == OK and not info.newDiscreteStatesNeeded
    assert me.EnterContinuousTimeMode(c) == OK
    assert me.SetTime(c, 1.7) == OK
    assert me.set_states(c, sampled) == OK
    assert me.get_real(c, outputs)[1] == cs_outputs, "same inputs, time and integral: the same torques"
    assert me.array("GetContinuousStates", c, 3) == (OK, sampled)
    status, derivatives = me.array("GetDerivatives", c, 3)
    assert status == OK and derivatives == me.get_real(c, ["e_x", "e_y", "e_phi"])[1], "dI/dt = e"
    assert me.get_real(c, [f"der({n})" for n in integral])[1] == derivatives


def test_the_plants_directional_derivatives_are_its_jacobian_by_finite_differences(plant_fmu, tmp_path):
    """fmi2GetDirectionalDerivative of the ME plant: every state derivative and output along random directions of
    all states and inputs, against central differences of fmi2GetDerivatives and fmi2GetReal at a taut, moving
    state; and a known that is no state or input is refused by name."""
    raw = RawFMU(plant_fmu, tmp_path)
    md = raw.md
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    c = raw.instantiate(kind=MODEL_EXCHANGE)
    assert raw.EnterInitializationMode(c) == OK and raw.ExitInitializationMode(c) == OK
    assert raw.new_discrete_states(c)[0] == OK and raw.EnterContinuousTimeMode(c) == OK
    status, x0 = raw.array("GetContinuousStates", c, 14)
    x0 = np.array(x0) + 0.01 * np.array([((-1) ** k) * (k % 5) for k in range(14)])  # moving, cables taut
    inputs = [f"u[{i}]" for i in range(1, 5)] + [f"Td[{i}]" for i in range(1, 4)]
    u0 = np.array([-1.0, -2.0, -0.5, -1.5, 0.2, -0.1, 0.01])
    state_vrs = [u.variable.derivative.valueReference for u in md.derivatives]
    derivative_vrs = [u.variable.valueReference for u in md.derivatives]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    unknowns = derivative_vrs + outputs
    known = state_vrs + [raw.vr[n] for n in inputs]
    uint, real = ctypes.c_uint, ctypes.c_double

    def evaluate(x, u):
        assert raw.set_states(c, list(x)) == OK and raw.set_real(c, inputs, list(u)) == OK
        status, dx = raw.array("GetDerivatives", c, 14)
        out = (real * len(outputs))()
        assert status == OK and raw.GetReal(c, (uint * len(outputs))(*outputs), len(outputs), out) == OK
        return np.array(dx + list(out))

    def directional(seed):
        out = (real * len(unknowns))()
        status = raw.GetDirectionalDerivative(c, (uint * len(unknowns))(*unknowns), len(unknowns),
                                              (uint * len(known))(*known), len(known), (real * len(seed))(*seed), out)
        assert status == OK, raw.text()[-300:]
        return np.array(list(out))

    h = 1e-6
    rng = np.random.default_rng(7)
    for _ in range(5):
        dx, du = rng.uniform(-1, 1, 14), rng.uniform(-1, 1, 7)
        fd = (evaluate(x0 + h * dx, u0 + h * du) - evaluate(x0 - h * dx, u0 - h * du)) / (2 * h)
        evaluate(x0, u0)
        exact = directional(list(dx) + list(du))
        assert np.allclose(exact, fd, rtol=1e-6, atol=1e-6), np.max(np.abs(exact - fd))
    out = (real * 1)()
    status = raw.GetDirectionalDerivative(c, (uint * 1)(derivative_vrs[3]), 1, (uint * 1)(raw.vr["K"]), 1, (real * 1)(1.0), out)
    assert status == ERROR and "(K) is neither a continuous state nor a Real input" in raw.text()


def test_cablesims_event_rows_are_fmpys_record_events(cablesim, tmp_path):
    """`--event-rows` against fmpy's record_events (its default), on the example FMUs as model exchange: the
    bouncing ball's rows before and after each bounce at fmpy's bounce times (to CVODE's tolerance), and the
    staircase with an input that changes at 2.5 s row for row (time events on communication points, an input
    event)."""
    import subprocess
    ball = path("examples/BouncingBall")
    subprocess.run([cablesim, "run", ball, "--model-exchange", "*", "--stop", "2", "--step", "0.1", "--tolerance",
                    "1e-10", "--event-rows", "--csv", "ball.csv"], cwd=tmp_path, check=True, capture_output=True)
    ours = np.genfromtxt(tmp_path / "ball.csv", delimiter=",", names=True)
    theirs = simulate_fmu(ball, fmi_type="ModelExchange", relative_tolerance=1e-10, stop_time=2.0,
                          output_interval=0.1)

    def events(t):
        return [t[k] for k in range(1, len(t)) if t[k] == t[k - 1]]

    ours_at, theirs_at = events(ours["time"]), events(theirs["time"])
    assert len(ours_at) == len(theirs_at) == 4, (ours_at, theirs_at)
    assert np.allclose(ours_at, theirs_at, rtol=0, atol=1e-6), (ours_at, theirs_at)
    assert len(ours) == len(theirs) == 21 + 2 * 4

    with open(tmp_path / "offset.csv", "w") as f:
        f.write("time,offset\n0,0\n2.5,100\n")
    stair = path("examples/Stair")
    subprocess.run([cablesim, "run", stair, "--model-exchange", "*", "--stop", "4", "--step", "0.5", "--event-rows",
                    "--input", "offset.csv", "--csv", "stair.csv"], cwd=tmp_path, check=True, capture_output=True)
    ours = np.genfromtxt(tmp_path / "stair.csv", delimiter=",", names=True)
    from fmpy import read_csv
    theirs = simulate_fmu(stair, fmi_type="ModelExchange", stop_time=4.0, output_interval=0.5,
                          input=read_csv(str(tmp_path / "offset.csv")))
    assert ours["time"].tolist() == theirs["time"].tolist()
    assert ours["counter"].tolist() == theirs["counter"].tolist()
