"""A ctypes harness over an FMU's binary that records every log message, for the state-machine and error
tests: every call returns its raw fmi2Status instead of raising.

fmpy's logger proxy (which formats the variadic message natively) forwards to the Python logger registered
last, so a test that reads the log of two harnesses creates the one it reads last."""

import ctypes
import pathlib
import zipfile
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p

from fmpy import read_model_description
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2EventInfo
from fmpy.logging import addLoggerProxy

OK, WARNING, DISCARD, ERROR, FATAL = range(5)

# fmpy's logger proxy keeps a process-wide pointer to the Python logger registered last, and any FMU
# logging later in this process (through fmpy's default callbacks too) is sent there: a harness's
# callback must outlive the harness, or that call lands in freed memory.
_REGISTERED_LOGGERS = []
CO_SIMULATION, MODEL_EXCHANGE = 1, 0


class RawFMU:
    def __init__(self, fmu_path, directory):
        self.md = read_model_description(fmu_path)
        ident = self.md.coSimulation.modelIdentifier
        with zipfile.ZipFile(fmu_path) as z:
            z.extractall(directory)
        self.directory = pathlib.Path(directory)
        self.lib = ctypes.CDLL(str(self.directory / "binaries" / "linux64" / f"{ident}.so"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages = []
        self.environments = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        _REGISTERED_LOGGERS.append(self._logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.componentEnvironment = c_void_p(0xC0FFEE)
        addLoggerProxy(byref(self.callbacks))
        for name, restype, argtypes in [
            ("fmi2GetTypesPlatform", c_char_p, []),
            ("fmi2GetVersion", c_char_p, []),
            ("fmi2Instantiate", c_void_p, [c_char_p, c_int, c_char_p, c_char_p, POINTER(fmi2CallbackFunctions), c_int, c_int]),
            ("fmi2FreeInstance", None, [c_void_p]),
            ("fmi2SetupExperiment", c_int, [c_void_p, c_int, c_double, c_double, c_int, c_double]),
            ("fmi2EnterInitializationMode", c_int, [c_void_p]),
            ("fmi2ExitInitializationMode", c_int, [c_void_p]),
            ("fmi2Terminate", c_int, [c_void_p]),
            ("fmi2Reset", c_int, [c_void_p]),
            ("fmi2DoStep", c_int, [c_void_p, c_double, c_double, c_int]),
            ("fmi2CancelStep", c_int, [c_void_p]),
            ("fmi2GetReal", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]),
            ("fmi2SetReal", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]),
            ("fmi2GetInteger", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)]),
            ("fmi2SetInteger", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)]),
            ("fmi2GetBoolean", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)]),
            ("fmi2SetBoolean", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)]),
            ("fmi2GetString", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_char_p)]),
            ("fmi2SetString", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_char_p)]),
            ("fmi2SetDebugLogging", c_int, [c_void_p, c_int, c_size_t, POINTER(c_char_p)]),
            ("fmi2GetFMUstate", c_int, [c_void_p, POINTER(c_void_p)]),
            ("fmi2SetFMUstate", c_int, [c_void_p, c_void_p]),
            ("fmi2FreeFMUstate", c_int, [c_void_p, POINTER(c_void_p)]),
            ("fmi2SerializedFMUstateSize", c_int, [c_void_p, c_void_p, POINTER(c_size_t)]),
            ("fmi2SerializeFMUstate", c_int, [c_void_p, c_void_p, ctypes.c_char_p, c_size_t]),
            ("fmi2DeSerializeFMUstate", c_int, [c_void_p, ctypes.c_char_p, c_size_t, POINTER(c_void_p)]),
            ("fmi2GetRealStatus", c_int, [c_void_p, c_int, POINTER(c_double)]),
            ("fmi2GetBooleanStatus", c_int, [c_void_p, c_int, POINTER(c_int)]),
            ("fmi2GetStatus", c_int, [c_void_p, c_int, POINTER(c_int)]),
            ("fmi2GetIntegerStatus", c_int, [c_void_p, c_int, POINTER(c_int)]),
            ("fmi2GetStringStatus", c_int, [c_void_p, c_int, POINTER(c_char_p)]),
            ("fmi2SetRealInputDerivatives", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int), POINTER(c_double)]),
            ("fmi2GetRealOutputDerivatives", c_int, [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int), POINTER(c_double)]),
            ("fmi2GetDirectionalDerivative", c_int, [c_void_p, c_void_p, c_size_t, c_void_p, c_size_t, c_void_p, c_void_p]),
            ("fmi2EnterEventMode", c_int, [c_void_p]),
            ("fmi2NewDiscreteStates", c_int, [c_void_p, POINTER(fmi2EventInfo)]),
            ("fmi2EnterContinuousTimeMode", c_int, [c_void_p]),
            ("fmi2CompletedIntegratorStep", c_int, [c_void_p, c_int, POINTER(c_int), POINTER(c_int)]),
            ("fmi2SetTime", c_int, [c_void_p, c_double]),
            ("fmi2SetContinuousStates", c_int, [c_void_p, POINTER(c_double), c_size_t]),
            ("fmi2GetDerivatives", c_int, [c_void_p, POINTER(c_double), c_size_t]),
            ("fmi2GetEventIndicators", c_int, [c_void_p, POINTER(c_double), c_size_t]),
            ("fmi2GetContinuousStates", c_int, [c_void_p, POINTER(c_double), c_size_t]),
            ("fmi2GetNominalsOfContinuousStates", c_int, [c_void_p, POINTER(c_double), c_size_t]),
        ]:
            f = getattr(self.lib, name)
            f.restype, f.argtypes = restype, argtypes
            setattr(self, name[4:], f)

    def _log(self, env, instance_name, status, category, message):
        self.environments.append(env)
        self.messages.append((instance_name.decode(), status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m[3] for m in self.messages)

    def instantiate(self, name=b"inst", guid=None, kind=CO_SIMULATION, resources=None, logging_on=0):
        guid = self.md.guid.encode() if guid is None else guid
        if resources is None:
            resources = (self.directory / "resources").as_uri().encode()
        return self.Instantiate(name, kind, guid, resources, byref(self.callbacks), 0, logging_on)

    def ready(self, stop=None, integers=None, **parameters):
        """Instantiated, parameters set (Reals by keyword, Integers in `integers`), initialized: in step-complete
        state at t = 0."""
        c = self.instantiate()
        assert c
        assert self.SetupExperiment(c, 0, 0.0, 0.0, stop is not None, stop or 0.0) == OK
        for name, value in parameters.items():
            assert self.set_real(c, [name], [value]) == OK
        for name, value in (integers or {}).items():
            assert self.SetInteger(c, self.refs([name]), 1, (c_int * 1)(value)) == OK
        assert self.EnterInitializationMode(c) == OK
        assert self.ExitInitializationMode(c) == OK
        return c

    def refs(self, names):
        return (c_uint * len(names))(*[self.vr[n] for n in names])

    def get_real(self, c, names):
        out = (c_double * len(names))()
        status = self.GetReal(c, self.refs(names), len(names), out)
        return status, list(out)

    def set_real(self, c, names, values):
        return self.SetReal(c, self.refs(names), len(names), (c_double * len(values))(*values))

    def array(self, function, c, n):
        """(status, values) of one of the model-exchange getters of arrays (GetDerivatives, ...)."""
        out = (c_double * n)()
        status = getattr(self, function)(c, out, n)
        return status, list(out)

    def set_states(self, c, x):
        return self.SetContinuousStates(c, (c_double * len(x))(*x), len(x))

    def new_discrete_states(self, c):
        """(status, fmi2EventInfo) of one event iteration."""
        info = fmi2EventInfo()
        return self.NewDiscreteStates(c, byref(info)), info
