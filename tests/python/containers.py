"""Container FMUs around our two FMUs, built by third-party tools: fmpy's container_fmu (whose runtime is
fmpy's own Rust binary) and fmu-manipulation-toolbox's fmucontainer (a C runtime). Both hold the closed loop
plant <-> controller and expose the platform pose and the cable tensions."""

import copy
import pathlib
import shutil
import subprocess
import sys
import tempfile

from fmpy import read_model_description
from fmpy.container_fmu import Configuration
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Connection
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

MEASUREMENTS = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L1dot[{i}]" for i in range(1, 5)] + [f"L2dot[{i}]" for i in range(1, 5)]
TORQUES = [f"u[{i}]" for i in range(1, 5)]
EXPOSED = ["x", "y", "phi"] + [f"tension[{i}]" for i in range(1, 5)]


def fmpy_container(plant_path, controller_path, filename, step=0.001):
    """An FMI 2.0 container built with fmpy.container_fmu; its outputs are named plant_<variable>."""
    md_p, md_c = read_model_description(plant_path), read_model_description(controller_path)
    plant = Component(name="plant", filename=pathlib.Path(plant_path), modelDescription=md_p)
    controller = Component(name="controller", filename=pathlib.Path(controller_path), modelDescription=md_c)
    vp = {v.name: v for v in md_p.modelVariables}
    vc = {v.name: v for v in md_c.modelVariables}

    def float64(v):
        # The container runtime names types as FMI 3.0 does.
        w = copy.copy(v)
        w.type = "Float64"
        return w

    connections = [
        Connection(plant, [float64(vp[n]) for n in MEASUREMENTS], controller, [float64(vc[n]) for n in MEASUREMENTS]),
        Connection(controller, [float64(vc[n]) for n in TORQUES], plant, [float64(vp[n]) for n in TORQUES]),
    ]
    # The runtime reserves value reference 0 for the independent variable, so `time` comes first.
    time = ModelVariable(name="time", type="Real", causality="independent", variability="continuous")
    outputs, mappings = [], {}
    for name in EXPOSED:
        v = ModelVariable(name=f"plant_{name}", type="Real", causality="output", variability="continuous")
        outputs.append(v)
        mappings[v] = [(plant, vp[name])]
    md = ModelDescription(
        fmiVersion="2.0",
        modelName="CableRobotContainer",
        instantiationToken="{6a3c6a2e-0000-4000-8000-00000000c0de}",
        coSimulation=CoSimulation(modelIdentifier="container_fmu", canHandleVariableCommunicationStepSize=True,
                                  fixedInternalStepSize=step),
        defaultExperiment=DefaultExperiment(startTime="0", stopTime="20", stepSize="0.001"),
        modelVariables=[time] + outputs,
        outputs=[Unknown(index=i + 2, variable=v) for i, v in enumerate(outputs)],
        initialUnknowns=[Unknown(index=i + 2, variable=v) for i, v in enumerate(outputs)],
    )
    config = Configuration(parallelDoStep=False, modelDescription=md, components=[plant, controller],
                           connections=connections, variableMappings=mappings)
    work = pathlib.Path(tempfile.mkdtemp())
    try:
        create_container_fmu(config, work, pathlib.Path(filename))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return str(filename)


def fmucontainer(plant_path, controller_path, directory, step=0.001, sequential=True):
    """A container built with fmu-manipulation-toolbox's fmucontainer; same-named ports are linked."""
    directory = pathlib.Path(directory)
    for p in (plant_path, controller_path):
        shutil.copy(p, directory)
    lines = ["rule;from_fmu;from_port;to_fmu;to_port",
             "FMU;CableRobotPlant.fmu;;;", "FMU;CableRobotController.fmu;;;"]
    lines += [f"OUTPUT;CableRobotPlant.fmu;{n};;plant_{n}" for n in EXPOSED]
    (directory / "cablerobot.csv").write_text("\n".join(lines) + "\n")
    cmd = [str(pathlib.Path(sys.executable).parent / "fmucontainer"), "-container", f"cablerobot.csv:{step}",
           "-fmu-directory", str(directory)] + (["-sequential"] if sequential else [])
    result = subprocess.run(cmd, capture_output=True, text=True)
    fmu = directory / "cablerobot.fmu"
    if result.returncode != 0 or not fmu.exists():
        raise RuntimeError(f"fmucontainer failed:\n{result.stdout}\n{result.stderr}")
    return str(fmu)
