"""The closed loop composed in Python from two fmpy FMU2Slave instances at a fixed step, in either of
cablesim's two schedules:
- "jacobi": at t_k the controller reads the plant's outputs, its torques go to the plant, then both step
  (the core library's sampling: u(t_k) from the plant at t_k, then I += h e(t_k));
- "gauss-seidel": the plant steps with the controller's current torques, then the controller reads the
  plant at t_k+1 and steps."""

import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

PLANT_TO_CONTROLLER = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L1dot[{i}]" for i in range(1, 5)] + [f"L2dot[{i}]" for i in range(1, 5)]
TORQUES = [f"u[{i}]" for i in range(1, 5)]
RECORDED_PLANT = ["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)]
RECORDED_CONTROLLER = ["e_x", "e_y", "e_phi", "lambda"] + TORQUES


class Slave:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)

    def refs(self, names):
        return [self.vr[n] for n in names]

    def set_values(self, values):
        """Sets start values and parameters by name, each through the setter of its declared type."""
        types = {v.name: v.type for v in self.md.modelVariables}
        for name, value in (values or {}).items():
            setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger, "Boolean": self.fmu.setBoolean,
                      "String": self.fmu.setString}[types[name]]
            setter([self.vr[name]], [value])

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(plant_path, controller_path, stop=20.0, step=1e-3, corrective=True, runaway=1.0, schedule="jacobi",
        corrective_off_at=None, plant_values=None, controller_values=None):
    """Returns (times, rows, diverged) with one row per sampling instant:
    x, y, phi, tension[1..4], e_x, e_y, e_phi, lambda, u[1..4]. `plant_values` and `controller_values` set
    parameters by name before initialization."""
    plant, ctrl = Slave(plant_path, "plant"), Slave(controller_path, "controller")
    try:
        for s in (plant, ctrl):
            s.fmu.instantiate()
            s.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        ctrl.fmu.setBoolean(ctrl.refs(["corrective"]), [corrective])
        plant.set_values(plant_values)
        ctrl.set_values(controller_values)
        for s in (plant, ctrl):
            s.fmu.enterInitializationMode()
        p_out, c_in = plant.refs(PLANT_TO_CONTROLLER), ctrl.refs(PLANT_TO_CONTROLLER)
        u_out, u_in = ctrl.refs(TORQUES), plant.refs(TORQUES)
        rec_p, rec_c = plant.refs(RECORDED_PLANT), ctrl.refs(RECORDED_CONTROLLER)

        def measure():
            ctrl.fmu.setReal(c_in, plant.fmu.getReal(p_out))

        def actuate():
            plant.fmu.setReal(u_in, ctrl.fmu.getReal(u_out))

        measure()
        actuate()
        for s in (plant, ctrl):
            s.fmu.exitInitializationMode()
        n = int(round(stop / step))
        times, rows = [], []
        diverged = False
        for k in range(n + 1):
            t = k * step
            if corrective_off_at is not None and abs(t - corrective_off_at) < step / 2:
                ctrl.fmu.setBoolean(ctrl.refs(["corrective"]), [False])  # a tunable parameter
            if schedule == "jacobi":
                measure()
                actuate()
            row = plant.fmu.getReal(rec_p) + ctrl.fmu.getReal(rec_c)
            times.append(t)
            rows.append(row)
            if max(abs(v) for v in row[7:10]) > runaway:
                diverged = True
                break
            if k == n:
                break
            if schedule == "gauss-seidel":
                actuate()
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            if schedule == "gauss-seidel":
                measure()
            ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        for s in (plant, ctrl):
            s.fmu.terminate()
        return np.array(times), np.array(rows), diverged
    finally:
        plant.close()
        ctrl.close()
