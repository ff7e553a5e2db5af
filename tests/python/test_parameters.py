"""Every parameter the README documents, set once through the FMU (fmpy's FMU2Slave), with the effect the README
and the paper give it, checked against an independent computation: equilibrium conditions at t = 0, the first
response of the dynamics over a step short enough that the cables' reaction is negligible (its size is stated
at each check), numpy's own kinematics and control law, and the solver options in the paper's closed loop."""

import math
import subprocess
import types

import numpy as np
import pytest

import closed_loop
import reference as ref
from closed_loop import Slave

MEASURED = ["x", "y", "phi", "vx", "vy", "omega"] + [f"{n}[{i}]" for n in ("L1", "L1dot", "L2", "L2dot", "q", "qdot", "tension") for i in range(1, 5)]
U = [f"u[{i}]" for i in range(1, 5)]
TD = [f"Td[{i}]" for i in range(1, 4)]


class Plant:
    """The plant FMU alone: parameters set before initialization, then held inputs and fixed steps."""

    def __init__(self, path, values=None):
        self.s = Slave(path, "plant")
        self.s.start(None)
        self.s.set_values(values)
        self.s.enter_initialization_mode()
        self.s.fmu.exitInitializationMode()
        self.t = 0.0

    def read(self):
        return dict(zip(MEASURED, self.s.get_real(self.s.refs(MEASURED))))

    def holding_torques(self, r):
        """u = -r t0, which holds the initial rest state (README: holding cable i at tension tau takes -r tau)."""
        t0 = np.array([self.read()[f"tension[{i}]"] for i in range(1, 5)])
        return -r * t0

    def step(self, h, u=None, td=(0.0, 0.0, 0.0), n=1):
        if u is not None:
            self.s.set_real(self.s.refs(U), list(u))
        self.s.set_real(self.s.refs(TD), list(td))
        for _ in range(n):
            self.s.do_step(self.t, h)
            self.t += h
        return self.read()

    def close(self):
        self.s.fmu.terminate()
        self.s.close()


@pytest.fixture
def plant(plant_fmu):
    made = []

    def make(values=None):
        p = Plant(plant_fmu, values)
        made.append(p)
        return p

    yield make
    for p in made:
        p.close()


def unit_vectors(pose, anchors=ref.ANCHORS, attach=ref.ATTACH):
    x, y, phi = pose
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    rb = np.asarray(attach) @ rot.T
    l = np.asarray(anchors) - np.array([x, y]) - rb
    return l / np.linalg.norm(l, axis=1)[:, None], rb


def tensions(out):
    return np.array([out[f"tension[{i}]"] for i in range(1, 5)])


# --- The plant: equilibrium facts at t = 0 ---------------------------------------------------------------------

def test_initial_pose_x0_y0_phi0_and_pretension(plant):
    pose = (0.1, -0.05, 0.08)
    out = plant({"x0": pose[0], "y0": pose[1], "phi0": pose[2], "pretension": 20.0}).read()
    assert (out["x"], out["y"], out["phi"]) == pose
    assert (out["vx"], out["vy"], out["omega"]) == (0.0, 0.0, 0.0)
    assert abs(tensions(out).min() - 20.0) < 1e-9


def test_mass_and_gravity_set_the_static_tensions(plant):
    # At rest the cables carry the weight: sum tau_i u_i = (0, m g) and no net moment about the centre of mass.
    for m, g in ((3.0, 9.0), (2.5, 0.0)):
        out = plant({"m": m, "g": g}).read()
        u, rb = unit_vectors((0.0, 0.0, 0.0))
        t = tensions(out)
        force = (t[:, None] * u).sum(axis=0)
        moment = np.sum(t * (rb[:, 0] * u[:, 1] - rb[:, 1] * u[:, 0]))
        assert np.allclose(force, [0.0, m * g], atol=1e-9), (m, g, force)
        assert abs(moment) < 1e-9


def moved_geometry():
    """Every one of the 16 geometry parameters moved by its own few centimetres: (anchors, attachments, values)."""
    offsets = 0.01 * np.arange(1, 17).reshape(4, 4) * np.where(np.arange(16).reshape(4, 4) % 3 == 0, -1, 1) / 4
    anchors, attach = ref.ANCHORS + offsets[:, :2], ref.ATTACH + offsets[:, 2:]
    values = {}
    for i in range(4):
        values.update({f"anchor[{i + 1}].x": anchors[i, 0], f"anchor[{i + 1}].y": anchors[i, 1],
                       f"attachment[{i + 1}].x": attach[i, 0], f"attachment[{i + 1}].y": attach[i, 1]})
    return anchors, attach, values


def test_anchor_and_attachment_points_set_the_cable_lengths(plant):
    anchors, attach, values = moved_geometry()
    pose = (0.05, 0.02, -0.1)
    values.update({"x0": pose[0], "y0": pose[1], "phi0": pose[2]})
    out = plant(values).read()
    lengths, _ = ref.kinematics(pose, anchors, attach)
    got = np.array([out[f"L1[{i}]"] for i in range(1, 5)])
    assert np.max(np.abs(got - lengths)) < 1e-12, (got, lengths)


# --- The plant: the first response of the dynamics -------------------------------------------------------------
# Over one step of h = 1e-4 s from rest the platform moves F h^2 / 2m ~ 2e-9 m, which changes the cable forces by
# K * 2e-9 ~ 2e-6 N: relative to the applied 1 N that is 2e-6, far below the 1e-4 asked.

H = 1e-4
FINE = {"solver": 1, "solver_step": 1e-6}


@pytest.mark.parametrize("axis, mass_name, mass", [(0, "m", 3.0), (1, "m", 3.0), (2, "Iz", 0.05)])
def test_mass_and_inertia_set_the_response_to_the_disturbance_td(plant, axis, mass_name, mass):
    # Eq. 10 has T_d on the left, beside G: a positive T_d accelerates the platform along -x (-y, -phi).
    p = plant({mass_name: mass, **FINE})
    u = p.holding_torques(ref.R)
    td = [0.0, 0.0, 0.0]
    td[axis] = 1.0
    out = p.step(H, u, td)
    rate = out[["vx", "vy", "omega"][axis]]
    assert abs(rate - (-H / mass)) < 1e-4 * H / mass, (rate, -H / mass)


def test_motor_inertia_and_pulley_radius(plant):
    # Eq. 11 at rest: I_m qdd = u + r tau, so a torque delta above the holding torque gives qdot = delta h / I_m;
    # and L2 = L0 + r q, so L2dot = r qdot.
    im, r, delta = 0.3, 0.05, 0.01
    p = plant({"Im": im, "r": r, **FINE})
    u = p.holding_torques(r)
    u[1] += delta
    out = p.step(H, u)
    assert abs(out["qdot[2]"] - delta * H / im) < 1e-4 * delta * H / im
    for i in (1, 3, 4):
        assert abs(out[f"qdot[{i}]"]) < 1e-6 * delta * H / im
    assert abs(out["L2dot[2]"] - r * out["qdot[2]"]) < 1e-15


def test_motor_damping_d(plant):
    # I_m qdd = delta - D qdot (the cable's reaction changes by r K r q ~ 1e-6 of delta over 10 ms).
    im, d, delta, t = 0.6, 6.0, 0.01, 0.01
    p = plant({"D": d, **FINE})
    u = p.holding_torques(ref.R)
    u[0] += delta
    out = p.step(1e-3, u, n=10)
    expected = delta / d * (1 - math.exp(-d * t / im))
    assert abs(out["qdot[1]"] - expected) < 1e-3 * expected, (out["qdot[1]"], expected)
    assert abs(expected - delta * t / im) > 0.04 * expected  # the damping is visible, not within tolerance


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_viscous_friction_fd(plant, axis):
    # M v' = -Td - Fd v: v(t) = -(Td / Fd) (1 - exp(-Fd t / M)). Over 1 ms the platform moves 2e-7 m: the cables'
    # reaction is K * 2e-7 = 2e-4 of the applied 1 N.
    mass = [ref.M, ref.M, 0.03][axis]
    fd = 250.0 * mass / ref.M  # time constant M / Fd = 10 ms
    p = plant({f"Fd[{axis + 1}]": fd, **FINE})
    td = [0.0, 0.0, 0.0]
    td[axis] = 1.0
    out = p.step(1e-4, p.holding_torques(ref.R), td, n=10)
    expected = -(1.0 / fd) * (1 - math.exp(-fd * 1e-3 / mass))
    rate = out[["vx", "vy", "omega"][axis]]
    assert abs(rate - expected) < 1e-3 * abs(expected), (rate, expected)
    assert abs(expected + 1e-3 / mass) > 0.04 * abs(expected)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_coulomb_friction_fs_and_its_smoothing_vs(plant, axis):
    # M v' = -Td - Fs tanh(v / vs), integrated here with RK4 at 1e-7 s over 1 ms (cables negligible as above).
    mass = [ref.M, ref.M, 0.03][axis]
    fs, vs, td_value = 0.5, 1e-4 * mass / ref.M, 1.0
    p = plant({f"Fs[{axis + 1}]": fs, f"vs[{axis + 1}]": vs, "solver": 1, "solver_step": 1e-7})
    td = [0.0, 0.0, 0.0]
    td[axis] = td_value
    out = p.step(1e-4, p.holding_torques(ref.R), td, n=10)

    def f(v):
        return (-td_value - fs * math.tanh(v / vs)) / mass

    v, h = 0.0, 1e-7
    for _ in range(10000):
        k1 = f(v); k2 = f(v + h / 2 * k1); k3 = f(v + h / 2 * k2); k4 = f(v + h * k3)
        v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    rate = out[["vx", "vy", "omega"][axis]]
    assert abs(rate - v) < 1e-3 * abs(v), (rate, v)
    assert abs(v + 1e-3 * td_value / mass) > 0.3 * abs(v)  # friction took a third or more of the speed


def test_stiffness_k_and_unilateral_cables(plant):
    # tau = K (L1 - L2), clipped at zero for a unilateral cable, not for the paper's bilateral spring.
    for unilateral in (True, False):
        p = plant({"K": 2000.0, "unilateral": unilateral})
        u = p.holding_torques(ref.R)
        u[0] = 10.0  # pays out cable 1 until it is slack
        lowest = np.inf
        for _ in range(500):
            out = p.step(1e-3, u)
            stretch = out["L1[1]"] - out["L2[1]"]
            expected = 2000.0 * stretch if not unilateral else max(2000.0 * stretch, 0.0)
            assert abs(out["tension[1]"] - expected) < 1e-9
            lowest = min(lowest, out["tension[1]"])
        assert (lowest == 0.0) if unilateral else (lowest < -1.0), (unilateral, lowest)


def free_run(plant, values, stop=0.2):
    """u = 0 from rest with stiff cables (K = 1e5 N/m: the platform's mode near 200 rad/s, fast against 10 ms)."""
    p = plant({"K": 1e5, **values})
    out = p.step(1e-2, [0.0] * 4, n=int(round(stop / 1e-2)))
    return np.array([out["x"], out["y"], out["phi"], out["q[1]"], out["q[3]"]])


def test_solver_solver_step_and_the_dormand_prince_tolerances(plant):
    converged = free_run(plant, {"solver": 2, "rtol": 1e-12, "atol": 1e-14})
    runs = {name: free_run(plant, values) for name, values in {
        "rk4 1e-2": {"solver": 1, "solver_step": 1e-2}, "rk4 1e-3": {"solver": 1, "solver_step": 1e-3},
        "rk4 1e-3, rtol ignored": {"solver": 1, "solver_step": 1e-3, "rtol": 1e-2},
        "dp loose": {"solver": 2, "rtol": 1e-4, "atol": 1e-6}, "dp tight": {"solver": 2, "rtol": 1e-8, "atol": 1e-10},
        "dp tight, solver_step ignored": {"solver": 2, "rtol": 1e-8, "atol": 1e-10, "solver_step": 1e-2},
        "dp loose atol": {"solver": 2, "rtol": 1e-8, "atol": 1e-3},
    }.items()}
    error = {name: np.max(np.abs(run - converged)) for name, run in runs.items()}
    assert error["rk4 1e-3"] < error["rk4 1e-2"] / 100, error  # fourth order: 10x the steps, far less error
    assert error["dp tight"] < error["dp loose"] / 100, error
    assert error["dp tight"] < error["dp loose atol"] / 10, error
    assert error["dp tight"] < 1e-6, error
    # solver selects the integrator: RK4 ignores the tolerances, Dormand-Prince ignores solver_step.
    assert np.array_equal(runs["rk4 1e-3"], runs["rk4 1e-3, rtol ignored"])
    assert np.array_equal(runs["dp tight"], runs["dp tight, solver_step ignored"])
    assert not np.array_equal(runs["rk4 1e-3"], runs["dp tight"])


# --- The plant's two solvers in the paper's closed loop ----------------------------------------------------------

# Both are within 1e-10 of the converged composite loop (README, solver table: Dormand-Prince at its default
# rtol 1e-11 to 4e-13, RK4 at 0.1 ms to 6e-14); 1e-8 is the accuracy the default was chosen for.
DP_AGREEMENT = 1e-8


def test_dormand_prince_and_rk4_agree_on_the_paper_loop_through_fmpy(plant_fmu, controller_fmu):
    times_dp, dp, diverged = closed_loop.run(plant_fmu, controller_fmu, plant_values={"solver": 2})
    times, rk4, _ = closed_loop.run(plant_fmu, controller_fmu, plant_values={"solver": 1})
    assert not diverged and np.array_equal(times, times_dp)
    _, default, _ = closed_loop.run(plant_fmu, controller_fmu)
    assert np.array_equal(default, dp), "Dormand-Prince is the default"
    assert np.max(np.abs(dp[:, :3] - rk4[:, :3])) < DP_AGREEMENT
    assert not np.array_equal(dp, rk4)  # a different integrator really ran


def test_both_solvers_run_the_paper_system_in_cablesim_and_in_fmpy_ssp(cablesim, cable_robot_ssp, tmp_path):
    outputs = "plant.x,plant.y,plant.phi,controller.e_x,controller.e_y,controller.e_phi"
    runs = {}
    for solver in (1, 2):
        csv = tmp_path / f"solver{solver}.csv"
        result = subprocess.run([cablesim, "run", cable_robot_ssp, "--set", f"plant.solver={solver}", "--outputs", outputs,
                                 "--csv", str(csv)], capture_output=True, text=True, cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        runs[solver] = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert runs[1].shape == runs[2].shape and runs[1][-1, 0] == 20.0
    assert np.max(np.abs(runs[2][:, 1:4] - runs[1][:, 1:4])) < DP_AGREEMENT
    settled = runs[2][runs[2][:, 0] >= 5.0]
    assert np.all(np.max(np.abs(settled[:, 4:7]), axis=0) < [2e-3, 5e-3, 5e-3]), np.max(np.abs(settled[:, 4:7]), axis=0)

    from fmpy.ssp.simulation import simulate_ssp
    parameters = types.SimpleNamespace(parameters=[types.SimpleNamespace(name="plant.solver", value=1)])
    ssp_runs = [simulate_ssp(cable_robot_ssp, stop_time=2.0, step_size=1e-3, parameter_set=p) for p in (None, parameters)]
    for name in ("plant.x", "plant.y", "plant.phi"):
        assert np.max(np.abs(ssp_runs[1][name] - ssp_runs[0][name])) < DP_AGREEMENT


# --- The controller ---------------------------------------------------------------------------------------------

# Near the paper's reference at t = 0 (it turns at 0.02 pi rad/s), so that the commanded tensions fit the default
# bounds: w / r makes every 0.1 N of PID output about 3 N of tension.
POSE, RATE = np.array([0.001, -0.0005, 0.001]), np.array([0.001, -0.001, 0.02 * np.pi + 0.002])
L1DOT, L2DOT = np.array([0.01, -0.02, 0.03, 0.0]), np.array([0.0, 0.01, 0.0, -0.02])
INPUTS = {"x": POSE[0], "y": POSE[1], "phi": POSE[2], "vx": RATE[0], "vy": RATE[1], "omega": RATE[2],
          **{f"L1dot[{i + 1}]": L1DOT[i] for i in range(4)}, **{f"L2dot[{i + 1}]": L2DOT[i] for i in range(4)}}
CONTROLLER_OUT = U + ["lambda", "e_x", "e_y", "e_phi", "x_ref", "y_ref", "phi_ref"]


def controller_outputs(controller_fmu, values, inputs=INPUTS, steps=0):
    """The controller's outputs after `steps` steps of 1 ms with the inputs held (at t = 0 for steps = 0)."""
    s = Slave(controller_fmu, "controller")
    try:
        s.start(None)
        s.set_values(values)
        s.set_values(inputs)
        s.enter_initialization_mode()
        s.fmu.exitInitializationMode()
        for k in range(steps):
            s.do_step(k * 1e-3, 1e-3)
        out = dict(zip(CONTROLLER_OUT, s.get_real(s.refs(CONTROLLER_OUT))))
        out["tensions_feasible"] = s.fmu.getBoolean(s.refs(["tensions_feasible"])[0])[0]
        s.fmu.terminate()
        return out
    finally:
        s.close()


def paper_reference_rate(t):
    return np.array([0.0, -2 * np.exp(-t) + 2 * np.exp(-t / 1.2), 0.02 * np.pi * np.cos(0.1 * np.pi * t)])


def expected_torques(steps=0, **options):
    t = steps * 1e-3
    integral = sum((1e-3 * (ref.paper_reference(k * 1e-3) - POSE) for k in range(steps)), np.zeros(3))
    return ref.controller_torques(POSE, RATE, L1DOT, L2DOT, ref.paper_reference(t), paper_reference_rate(t), integral, **options)


@pytest.mark.parametrize("values, options", [
    ({"KP": 400.0}, {"kp": 400.0}),
    ({"KV": 10.0}, {"kv": 10.0}),
    ({"Kd": 100.0}, {"kd": 100.0}),
    ({"corrective": False}, {"corrective": False}),
    ({"r": 0.05}, {"r": 0.05}),
    ({"tmin": 5.0}, {"tmin": 5.0}),
    ({"distribution": "centre"}, {"rule": "centre", "tmax": 100.0}),
    ({"distribution": "centre", "tmax": 60.0, "tmin": 2.0}, {"rule": "centre", "tmax": 60.0, "tmin": 2.0}),
])
def test_controller_parameters_change_the_torques_as_eqs_3_4_and_12_say(controller_fmu, values, options):
    got = controller_outputs(controller_fmu, values)
    u, lam = expected_torques(**options)
    default_u, _ = expected_torques()
    assert np.max(np.abs(np.array([got[n] for n in U]) - u)) < 1e-9, (got, u)
    assert abs(got["lambda"] - lam) < 1e-9
    assert np.max(np.abs(u - default_u)) > 1e-3, "the parameter must make a difference here"


def test_integral_gain_ki(controller_fmu):
    got = controller_outputs(controller_fmu, {"KI": 80.0}, steps=10)
    u, _ = expected_torques(steps=10, ki=80.0)
    assert np.max(np.abs(np.array([got[n] for n in U]) - u)) < 1e-9


def test_controller_geometry(controller_fmu):
    anchors, attach, values = moved_geometry()
    got = controller_outputs(controller_fmu, values)
    u, lam = expected_torques(anchors=anchors, attach=attach)
    assert np.max(np.abs(np.array([got[n] for n in U]) - u)) < 1e-9
    assert abs(got["lambda"] - lam) < 1e-9
    assert np.max(np.abs(u - expected_torques()[0])) > 1e-3


def test_external_reference(controller_fmu):
    xd, vd = np.array([0.1, 0.2, -0.05]), np.array([0.01, 0.0, 0.02])
    inputs = {**INPUTS, "xd": xd[0], "yd": xd[1], "phid": xd[2], "vxd": vd[0], "vyd": vd[1], "omegad": vd[2]}
    got = controller_outputs(controller_fmu, {"reference": 2}, inputs)
    u, _ = ref.controller_torques(POSE, RATE, L1DOT, L2DOT, xd, vd)
    assert np.max(np.abs(np.array([got[n] for n in U]) - u)) < 1e-9
    assert [got["x_ref"], got["y_ref"], got["phi_ref"]] == xd.tolist()
    assert np.allclose([got["e_x"], got["e_y"], got["e_phi"]], xd - POSE, atol=1e-15)


def test_tmax_flags_commands_above_it(controller_fmu):
    # The commanded tensions spread by about 23 N: within [1, 100] N, not within [1, 20] N, where min-lift keeps
    # tmin and says the bounds are not met.
    assert controller_outputs(controller_fmu, {})["tensions_feasible"]
    got = controller_outputs(controller_fmu, {"tmax": 20.0})
    assert not got["tensions_feasible"]
    u, _ = expected_torques()
    assert np.max(np.abs(np.array([got[n] for n in U]) - u)) < 1e-9


# --- centre with the defaults, and a centre too wide to mean anything -------------------------------------------

def test_centre_with_the_default_bounds_meets_the_paper_thresholds(plant_fmu, controller_fmu):
    times, rows, diverged = closed_loop.run(plant_fmu, controller_fmu, controller_values={"distribution": "centre"})
    assert not diverged and times[-1] == 20.0
    settled = rows[times >= 5.0]
    assert np.all(np.max(np.abs(settled[:, 7:10]), axis=0) < [2e-3, 5e-3, 5e-3]), np.max(np.abs(settled[:, 7:10]), axis=0)
    assert rows[:, 3:7].min() > 1.0


def test_centre_refuses_a_tmax_too_high_to_mean_anything(cablesim, cable_robot_ssp, tmp_path):
    result = subprocess.run([cablesim, "run", cable_robot_ssp, "--stop", "0.1", "--set", "controller.distribution=centre",
                             "--set", "controller.tmax=1e6", "--csv", str(tmp_path / "r.csv")], capture_output=True, text=True)
    assert result.returncode != 0
    assert "tmax" in result.stderr and "centre" in result.stderr, result.stderr
    assert not (tmp_path / "r.csv").exists()
