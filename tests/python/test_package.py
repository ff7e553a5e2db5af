"""The packaged FMUs: fmpy finds no problem, all 44 FMI 2.0 functions (co-simulation and model exchange) and the 75 of
FMI 3.0 (the same binary is the FMI 3.0 FMU's) are exported, the binary needs nothing beyond the C library, and the
archive has the layout the standard requires."""

import pathlib
import re
import subprocess
import tempfile
import zipfile

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import ROBOTS, robot_fmu

FUNCTIONS = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString SetReal
SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize SerializeFMUstate
DeSerializeFMUstate GetDirectionalDerivative SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep
GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus GetStringStatus
EnterEventMode NewDiscreteStates EnterContinuousTimeMode CompletedIntegratorStep SetTime SetContinuousStates
GetDerivatives GetEventIndicators GetContinuousStates GetNominalsOfContinuousStates""".split()


# The project's FMUs, and every shipped robot's (built from its robot file).
@pytest.fixture(params=["plant_fmu", "controller_fmu", "drives_fmu"]
                + [f"{r}_{p}" for r in ROBOTS for p in ("plant", "controller", "drives")])
def fmu(request):
    if request.param.endswith("_fmu"):
        return request.getfixturevalue(request.param)
    return robot_fmu(*request.param.rsplit("_", 1))


def test_fmpy_validation_finds_no_problem(fmu):
    assert validate_fmu(fmu) == []


def test_archive_layout(fmu):
    md = read_model_description(fmu)
    ident = md.coSimulation.modelIdentifier
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        assert "modelDescription.xml" in names
        assert f"binaries/linux64/{ident}.so" in names
        assert "documentation/index.html" in names
        for info in z.infolist():
            assert "\\" not in info.filename
            assert info.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED)
            assert info.file_size < 2**32  # no zip64
        html = z.read("documentation/index.html").decode()
        assert ident in html and "Khosravi" in html and "u[1]" in html


def _binary(fmu, tmp_path):
    ident = read_model_description(fmu).coSimulation.modelIdentifier
    with zipfile.ZipFile(fmu) as z:
        return z.extract(f"binaries/linux64/{ident}.so", tmp_path)


# The 75 functions fmpy's fmi3Functions.h declares.
FUNCTIONS3 = set(re.findall(r"FMI3_Export\s+fmi3\w+TYPE\s+(fmi3\w+)\s*;",
                            (pathlib.Path(fmpy.__file__).parent / "c-code" / "fmi3Functions.h").read_text()))


def test_all_44_fmi2_and_75_fmi3_functions_exported_and_nothing_else(fmu, tmp_path):
    so = _binary(fmu, tmp_path)
    out = subprocess.run(["nm", "-D", "--defined-only", so], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
    assert len(FUNCTIONS3) == 75
    assert exported == {f"fmi2{f}" for f in FUNCTIONS} | FUNCTIONS3


def test_binary_needs_only_the_c_library(fmu, tmp_path):
    so = _binary(fmu, tmp_path)
    out = subprocess.run(["ldd", so], capture_output=True, text=True, check=True).stdout
    libs = {line.split()[0] for line in out.splitlines() if line.strip()}
    allowed = {"linux-vdso.so.1", "libc.so.6", "libm.so.6", "/lib64/ld-linux-x86-64.so.2"}
    assert libs <= allowed, f"unexpected dynamic dependencies: {libs - allowed}"


def test_default_experiment_and_capabilities(fmu):
    md = read_model_description(fmu)
    de = md.defaultExperiment
    ident = md.coSimulation.modelIdentifier
    # The drives' electrical time constant asks for a finer step than the mechanics; a robot file gives its own.
    step = 1e-4 if ident == "CableRobotDrives" or ident.endswith("_drives") else 1e-3
    stop = ROBOTS.get(ident.rsplit("_", 1)[0], 20.0)
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, stop, step)
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert md.variableNamingConvention == "structured"
    me = md.modelExchange
    assert me.modelIdentifier == cs.modelIdentifier and me.canGetAndSetFMUstate and me.canSerializeFMUstate
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs
    # Initial unknowns: the outputs, then the states that are not outputs and every derivative (all calculated).
    derivatives = [u.variable for u in md.derivatives]
    local_states = [d.derivative for d in derivatives if d.derivative.causality == "local"]
    expected = [v for v in md.modelVariables if v in outputs or v in derivatives or v in local_states]
    assert [u.variable for u in md.initialUnknowns] == expected


def test_fmu_manipulation_toolbox_checker_finds_no_problem(fmu):
    import pathlib
    import sys
    tool = pathlib.Path(sys.executable).parent / "fmutool"
    out = subprocess.run([str(tool), "-input", fmu, "-check"], capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode == 0, text
    assert "compliant with FMI-2.0" in text and "No semantic error" in text, text
