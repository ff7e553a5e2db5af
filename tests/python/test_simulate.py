"""Each FMU alone in fmpy.simulate_fmu."""

import numpy as np
from fmpy import simulate_fmu

import reference as ref


def test_plant_holds_equilibrium_under_holding_torques(plant_fmu):
    t0 = ref.static_tensions(np.zeros(3))
    assert abs(t0.min() - 10.0) < 1e-9
    torques = -ref.R * t0
    # Held torques as a constant input signal.
    signals = np.array([(0.0, *torques), (2.0, *torques)],
                       dtype=[("time", float)] + [(f"u[{i}]", float) for i in range(1, 5)])
    result = simulate_fmu(plant_fmu, stop_time=2.0, output_interval=0.01, input=signals,
                          output=["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)], validate=True)
    assert result["time"][-1] == 2.0
    for axis in ("x", "y", "phi"):
        assert np.max(np.abs(result[axis])) < 1e-9, axis
    for i in range(1, 5):
        assert np.max(np.abs(result[f"tension[{i}]"] - t0[i - 1])) < 1e-6


def test_motors_unwind_as_eq_11_says_without_torque(plant_fmu):
    # At rest with u = 0, eq. 11 gives I_m qdd = r tau: each motor starts to accelerate at r t0_i / I_m.
    t0 = ref.static_tensions(np.zeros(3))
    result = simulate_fmu(plant_fmu, stop_time=0.01, output_interval=0.01, output=[f"qdot[{i}]" for i in range(1, 5)])
    for i in range(1, 5):
        expected = ref.R * t0[i - 1] / 0.6 * 0.01
        assert abs(result[f"qdot[{i}]"][-1] - expected) < 1e-3 * expected, i


def test_controller_torques_match_an_independent_computation(controller_fmu):
    pose, rate = np.array([0.03, -0.02, 0.05]), np.array([0.1, -0.2, 0.3])
    l1dot, l2dot = np.array([0.01, -0.02, 0.03, 0.0]), np.array([0.0, 0.01, 0.0, -0.02])
    start = {"x": pose[0], "y": pose[1], "phi": pose[2], "vx": rate[0], "vy": rate[1], "omega": rate[2]}
    start.update({f"L1dot[{i + 1}]": l1dot[i] for i in range(4)})
    start.update({f"L2dot[{i + 1}]": l2dot[i] for i in range(4)})
    result = simulate_fmu(controller_fmu, stop_time=0.01, output_interval=0.001, start_values=start,
                          output=[f"u[{i}]" for i in range(1, 5)] + ["lambda"])
    # At t = 0 the integral is zero: u(0) from the inputs and the paper reference alone.
    xd = ref.paper_reference(0.0)
    vd = np.array([0.0, 0.0, 0.2 * 0.1 * np.pi])
    u, lam = ref.controller_torques(pose, rate, l1dot, l2dot, xd, vd)
    got = np.array([result[f"u[{i}]"][0] for i in range(1, 5)])
    assert np.max(np.abs(got - u)) < 1e-9, (got, u)
    assert abs(result["lambda"][0] - lam) < 1e-9
    # Later samples include I = sum h e with inputs held: compare at t = 0.01 (10 steps of 1 ms).
    t = result["time"][-1]
    integral = sum(1e-3 * (ref.paper_reference(k * 1e-3) - pose) for k in range(10))
    xd = ref.paper_reference(t)
    vd = np.array([0.0, -2 * np.exp(-t) + 2 * np.exp(-t / 1.2), 0.02 * np.pi * np.cos(0.1 * np.pi * t)])
    u, _ = ref.controller_torques(pose, rate, l1dot, l2dot, xd, vd, integral)
    got = np.array([result[f"u[{i}]"][-1] for i in range(1, 5)])
    assert np.max(np.abs(got - u)) < 1e-9, (got, u)
