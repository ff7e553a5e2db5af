"""fmpy run in a child process, for FMUs this project did not build whose binaries may break the process that
loaded them when it exits: pythonfmu's (cppfmu-based) binaries are known to crash their host at exit after
fmpy has run them (viproma/cppfmu#3), and a pytest process that had run several of them in-process was once seen
to abort with glibc's "corrupted double-linked list" after every test had passed. The child saves fmpy's result
and leaves with os._exit, so no exit handler of a third-party binary runs in it or in pytest; an error in the
run itself still fails the test with fmpy's traceback."""

import pathlib
import pickle
import subprocess
import sys
import tempfile

CHILD = """
import importlib, os, pickle, sys, traceback
sys.path.insert(0, sys.argv[3])
with open(sys.argv[1], "rb") as f:
    module, function, args, kwargs = pickle.load(f)
try:
    result = getattr(importlib.import_module(module), function)(*args, **kwargs)
    code = 0
except Exception:
    result = traceback.format_exc()
    code = 3
with open(sys.argv[2], "wb") as f:
    pickle.dump(result, f)
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)
"""


HERE = pathlib.Path(__file__).parent


def call_apart(module, function, *args, **kwargs):
    """module.function(*args, **kwargs) (a module of fmpy or of these tests), run in a child Python; its result."""
    with tempfile.TemporaryDirectory() as folder:
        arguments, result = pathlib.Path(folder) / "arguments.pickle", pathlib.Path(folder) / "result.pickle"
        with open(arguments, "wb") as f:
            pickle.dump((module, function, args, kwargs), f)
        child = subprocess.run([sys.executable, "-c", CHILD, str(arguments), str(result), str(HERE)],
                               capture_output=True, text=True)
        if not result.exists():
            raise AssertionError(f"fmpy's child process ended with {child.returncode} and no result:\n{child.stderr}")
        with open(result, "rb") as f:
            value = pickle.load(f)
        if child.returncode != 0:
            raise AssertionError(f"{module}.{function} failed in the child process:\n{value}\n{child.stderr}")
        return value


def simulate_apart(fmu, **kwargs):
    """fmpy.simulate_fmu(fmu, **kwargs) in a child Python: its result (a numpy structured array)."""
    return call_apart("fmpy", "simulate_fmu", str(fmu), **kwargs)
