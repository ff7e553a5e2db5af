"""Concurrency as users meet it: 64 closed-loop plant-controller pairs stepped from 8 threads through one loaded
library per FMU, each bit-identical to the same pair run alone, as co-simulation and as model exchange (a master's
own explicit Euler over both FMUs' states); and one FMU library loaded by two masters in one process (this
project's ctypes harness and fmpy), their instances interleaved, each as if alone."""

import ctypes
import threading

from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

import pytest

from fmi_raw import MODEL_EXCHANGE, OK, RawFMU

MEASUREMENTS = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L{k}dot[{i}]" for k in (1, 2) for i in range(1, 5)]
TORQUES = [f"u[{i}]" for i in range(1, 5)]
STEPS = 150


def closed_loop(plant, controller, kp):
    """One pair, the paper's loop for STEPS ms with proportional gain kp: its final pose and torques."""
    p = plant.ready()
    c = controller.ready(KP=kp)
    for k in range(STEPS):
        status, measured = plant.get_real(p, MEASUREMENTS)
        assert status == OK
        assert controller.set_real(c, MEASUREMENTS, measured) == OK
        status, u = controller.get_real(c, TORQUES)
        assert status == OK
        assert plant.set_real(p, TORQUES, u) == OK
        assert plant.DoStep(p, k * 1e-3, 1e-3, 1) == OK
        assert controller.DoStep(c, k * 1e-3, 1e-3, 1) == OK
    result = plant.get_real(p, ["x", "y", "phi", "q[1]", "tension[2]"])[1] + controller.get_real(c, TORQUES)[1]
    plant.FreeInstance(p)
    controller.FreeInstance(c)
    return result


def me_ready(raw, **parameters):
    """A model-exchange instance initialized with the Real `parameters`, in continuous-time mode at t = 0."""
    c = raw.instantiate(kind=MODEL_EXCHANGE)
    assert c and raw.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
    for name, value in parameters.items():
        assert raw.set_real(c, [name], [value]) == OK
    assert raw.EnterInitializationMode(c) == OK and raw.ExitInitializationMode(c) == OK
    assert raw.new_discrete_states(c)[0] == OK and raw.EnterContinuousTimeMode(c) == OK
    return c


def me_closed_loop(plant, controller, kp, h=1e-5):
    """One pair as model exchange, integrated by explicit Euler for STEPS steps of h: its final states and torques."""
    p, c = me_ready(plant), me_ready(controller, KP=kp)
    n = {raw: len(raw.md.derivatives) for raw in (plant, controller)}
    for k in range(STEPS):
        for raw, inst in ((plant, p), (controller, c)):
            assert raw.SetTime(inst, k * h) == OK
        status, measured = plant.get_real(p, MEASUREMENTS)
        assert status == OK and controller.set_real(c, MEASUREMENTS, measured) == OK
        status, u = controller.get_real(c, TORQUES)
        assert status == OK and plant.set_real(p, TORQUES, u) == OK
        for raw, inst in ((plant, p), (controller, c)):
            status, x = raw.array("GetContinuousStates", inst, n[raw])
            status, dx = raw.array("GetDerivatives", inst, n[raw])
            assert status == OK and raw.set_states(inst, [a + h * b for a, b in zip(x, dx)]) == OK
    result = plant.array("GetContinuousStates", p, n[plant])[1] + controller.get_real(c, TORQUES)[1]
    plant.FreeInstance(p)
    controller.FreeInstance(c)
    return result


@pytest.mark.parametrize("interface", ["CS", "ME"])
def test_64_pairs_from_8_threads_are_each_bit_identical_to_a_serial_run(plant_fmu, controller_fmu, tmp_path, interface):
    plant, controller = RawFMU(plant_fmu, tmp_path / "plant"), RawFMU(controller_fmu, tmp_path / "controller")
    loop = closed_loop if interface == "CS" else me_closed_loop
    gains = [200.0 + 2.0 * k for k in range(64)]
    serial = [loop(plant, controller, kp) for kp in gains]
    threaded = [None] * len(gains)

    def worker(first):
        for k in range(first, len(gains), 8):
            threaded[k] = loop(plant, controller, gains[k])

    threads = [threading.Thread(target=worker, args=(w,)) for w in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert threaded == serial
    assert len({tuple(r) for r in serial}) == 64, "every gain gives its own result"


def fmpy_slave(md, directory, name):
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(directory), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s


def test_one_library_loaded_by_two_masters_in_one_process(plant_fmu, tmp_path):
    raw = RawFMU(plant_fmu, tmp_path / "plant")
    md = read_model_description(plant_fmu)
    vr = [raw.vr[n] for n in TORQUES]
    observed = [raw.vr[n] for n in ("x", "y", "phi", "q[3]")]
    torques_a, torques_b = [-0.3, -0.9, -0.3, -0.9], [-0.5, -0.6, -0.7, -0.8]

    def alone_fmpy():
        s = fmpy_slave(md, raw.directory, "alone")
        s.setReal(vr, torques_b)
        for k in range(100):
            s.doStep(k * 1e-3, 1e-3)
        out = s.getReal(observed)
        s.terminate()
        s.freeInstance()
        return out

    def alone_raw():
        c = raw.ready()
        raw.set_real(c, TORQUES, torques_a)
        for k in range(100):
            assert raw.DoStep(c, k * 1e-3, 1e-3, 1) == OK
        out = raw.get_real(c, ["x", "y", "phi", "q[3]"])[1]
        raw.FreeInstance(c)
        return out

    expected_raw, expected_fmpy = alone_raw(), alone_fmpy()
    # Both masters hold the same library: the same file, so the loader hands out one copy.
    s = fmpy_slave(md, raw.directory, "fmpy")
    assert ctypes.cast(s.dll.fmi2DoStep, ctypes.c_void_p).value == ctypes.cast(raw.lib.fmi2DoStep, ctypes.c_void_p).value
    c = raw.ready()
    raw.set_real(c, TORQUES, torques_a)
    s.setReal(vr, torques_b)
    for k in range(100):
        assert raw.DoStep(c, k * 1e-3, 1e-3, 1) == OK
        s.doStep(k * 1e-3, 1e-3)
    assert raw.get_real(c, ["x", "y", "phi", "q[3]"])[1] == expected_raw
    assert s.getReal(observed) == expected_fmpy
    assert expected_raw != expected_fmpy
    s.terminate()
    s.freeInstance()
    raw.FreeInstance(c)
