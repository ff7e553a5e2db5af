"""A component this project does not build with its export layer, in the loop: the sensors as a pythonfmu FMU
(examples/sensors/Sensors.py) between the plant and the controller of the drives system. It runs in cablesim
and in fmpy with the same schedule, and its encoders, noise and delay do what they say."""

import importlib.util
import math
import pathlib
import subprocess

import numpy as np
import pytest

from apart import call_apart, simulate_apart

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("make_system", ROOT / "examples" / "sensors" / "make_system.py")
make_system = importlib.util.module_from_spec(spec)
spec.loader.exec_module(make_system)


@pytest.fixture(scope="module")
def built(tmp_path_factory, with_drives_ssp):
    out = tmp_path_factory.mktemp("sensors")
    ssp = make_system.build(out, with_drives_ssp)
    fmu = make_system.build_fmu(out / "fmu")
    lib = pathlib.Path(make_system.libpython())
    if not lib.exists():
        pytest.fail(f"this Python has no shared libpython ({lib}); pythonfmu FMUs need one")
    return {"ssp": ssp, "fmu": str(fmu), "libpython": str(lib)}


def sensor_run(fmu, inputs, stop=0.02, step=1e-3, **start_values):
    """The sensor FMU alone in fmpy, its inputs given as {name: function of time}."""
    t = np.arange(0.0, stop + step / 2, step)
    signal = np.array([tuple([x] + [f(x) for f in inputs.values()]) for x in t], dtype=[("time", float)] + [(n, float) for n in inputs])
    return simulate_apart(fmu, stop_time=stop, step_size=step, output_interval=step, start_values=start_values, input=signal)


def test_encoders_quantize_the_angle_and_difference_it_over_the_step(built):
    counts, r, rate = 4096, 0.035, 0.37
    result = sensor_run(built["fmu"], {"q[1]": lambda t: rate * t}, stop=0.2, counts=counts)
    quantum = 2 * math.pi / counts
    t, rates = result["time"], result["L2dot_m[1]"]
    # Summed over the steps, the measured rate gives back the quantized angle: whole counts, within a count and
    # the sampling lag of the true angle.
    angle = np.cumsum(rates * 1e-3 / r)
    counted = angle / quantum
    assert np.all(np.abs(counted - np.round(counted)) < 1e-9)
    assert np.all(np.abs(angle - rate * t) <= quantum + 2 * rate * 1e-3)
    assert set(np.round(rates / (r * quantum / 1e-3))) == {0.0, 1.0}, "this slow turn makes 0 or 1 count a step"


def test_delay_shifts_every_measurement_by_whole_steps_and_noise_follows_its_seed(built):
    inputs = {"x": lambda t: 0.1 * t, "L1[2]": lambda t: 1.0 + 0.05 * t}
    plain = sensor_run(built["fmu"], inputs)
    late = sensor_run(built["fmu"], inputs, delay=0.003)
    assert np.all(late["x_m"][4:] == plain["x_m"][1:-3]) and np.all(late["x_m"][:4] == 0.0)
    assert np.all(late["L1dot_m[2]"][4:] == plain["L1dot_m[2]"][1:-3])
    noisy = [sensor_run(built["fmu"], inputs, pose_noise=1e-3, seed=s)["x_m"] for s in (7, 7, 8)]
    assert np.all(noisy[0] == noisy[1]) and np.any(noisy[0] != noisy[2])
    assert 2e-4 < np.std(noisy[0][1:] - plain["x_m"][1:]) < 5e-3


def test_a_delay_that_is_not_whole_steps_is_refused_with_the_reason(cablesim, built, tmp_path):
    out = subprocess.run([cablesim, "run", built["fmu"], "--step", "1e-3", "--stop", "0.01", "--set", "delay=0.0015", "--csv", str(tmp_path / "s.csv"),
                          "--preload", built["libpython"], "--log"], capture_output=True, text=True)
    # pythonfmu logs only with logging on (--log), and answers a refused step with discard and "terminated": with
    # the error it logged, cablesim takes that for the failed step it is, not for a request to end.
    assert "Error (logStatusError): delay = 0.0015 s is not a whole number of steps of 0.001 s" in out.stderr, out.stderr
    assert "Sensors discarded the step from t = 0" in out.stderr and out.returncode == 1, out.stderr


def test_the_sensor_system_runs_in_cablesim_and_in_fmpy_with_the_same_schedule(cablesim, built, tmp_path):
    stop = 0.3
    values = {"sensors": {"counts": 16384, "delay": 0.002, "pose_noise": 1e-4, "seed": 3}}
    # The hand-written loop loads the pythonfmu sensors in its own process (see apart.py).
    expected = call_apart("schedules", "run_system", built["ssp"], tmp_path, stop, "gauss-seidel", values=values)
    csv = tmp_path / "sensors.csv"
    sets = [a for k, v in values["sensors"].items() for a in ("--set", f"sensors.{k}={v}")]
    out = subprocess.run([cablesim, "run", str(built["ssp"]), "--stop", str(stop), "--csv", str(csv), "--preload", built["libpython"], *sets],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert rows.shape == expected.shape and rows.shape[1] > 80
    assert np.max(np.abs(rows - expected)) <= 1e-12
    header = open(csv).readline().strip().split(",")
    measured, true = header.index('"sensors.L2dot_m[1]"'), header.index('"plant.L2dot[1]"')
    assert np.any(rows[:, measured] != rows[:, true]), "the controller sees the encoder's rate, not the plant's"


def test_the_composite_law_holds_with_the_default_sensors(cablesim, built, tmp_path):
    csv = tmp_path / "run.csv"
    out = subprocess.run([cablesim, "run", str(built["ssp"]), "--csv", str(csv), "--preload", built["libpython"],
                          "--outputs", "controller.e_x,controller.e_y,controller.e_phi", "--output-interval", "10"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    worst = np.max(np.abs(rows[rows[:, 0] >= 5.0, 1:]), axis=0)
    assert np.all(worst < [2e-3, 5e-3, 5e-3]), worst
