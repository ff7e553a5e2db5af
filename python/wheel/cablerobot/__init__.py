"""The cablerobot project's FMUs and SSP systems, as the wheel carries them.

    cablerobot.fmu("plant")                  # CableRobotPlant.fmu (FMI 2.0; fmi=3 for the FMI 3.0 archive)
    cablerobot.fmu("ipanema1_controller")    # a shipped robot's FMU
    cablerobot.ssp("CableRobot")             # the paper's system; "CableRobotWithDrives", "ipanema1", ...

    cablerobot.spec("ipanema1_figures")      # a shipped robot's study spec, for cablesim.sweep

Each returns the path of the packaged file, for fmpy, cablesim or any FMI tool. `fmus()`, `ssps()` and `specs()`
list them.
"""

import difflib
import pathlib

__all__ = ["fmu", "ssp", "spec", "fmus", "ssps", "specs", "DATA"]

DATA = pathlib.Path(__file__).parent / "data"

# The paper's FMUs by the short names the README uses.
_SHORT = {"plant": "CableRobotPlant", "controller": "CableRobotController", "drives": "CableRobotDrives"}


def fmus(fmi=2):
    """The names of the packaged FMUs of FMI version `fmi` (2 or 3)."""
    folder = "fmi2" if fmi == 2 else "fmi3"
    return sorted(p.stem for p in (DATA / folder).glob("*.fmu"))


def ssps():
    """The names of the packaged SSP systems."""
    return sorted(p.stem for p in (DATA / "ssp").glob("*.ssp"))


def _missing(kind, name, known):
    near = difflib.get_close_matches(name, known, n=3)
    hint = f" (did you mean {', '.join(near)}?)" if near else ""
    return ValueError(f"no {kind} named {name!r}{hint}; the wheel has: {', '.join(known)}")


def fmu(name, fmi=2):
    """The path of the FMU `name` ("plant", "controller", "drives", or a full name such as "ipanema1_plant")."""
    if fmi not in (2, 3):
        raise ValueError(f"fmi={fmi!r}: 2 or 3")
    full = _SHORT.get(name, name)
    path = DATA / ("fmi2" if fmi == 2 else "fmi3") / f"{full}.fmu"
    if not path.is_file():
        raise _missing("FMU", name, list(_SHORT) + fmus(fmi))
    return str(path)


def ssp(name):
    """The path of the SSP system `name` ("CableRobot", "CableRobotWithDrives", or a robot's: "ipanema1")."""
    path = DATA / "ssp" / f"{name}.ssp"
    if not path.is_file():
        raise _missing("system", name, ssps())
    return str(path)


def specs():
    """The names of the packaged study specs (each robot's scenario, `<robot>`, and its two laws, `<robot>_figures`)."""
    return sorted(p.stem for p in (DATA / "ssp").glob("*.toml"))


def spec(name):
    """The path of the study spec `name`, beside the system it runs."""
    path = DATA / "ssp" / f"{name}.toml"
    if not path.is_file():
        raise _missing("spec", name, specs())
    return str(path)
