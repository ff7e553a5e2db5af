"""A hand-written co-simulation loop over fmpy's FMU2Slave, independent of cablesim's code, for the schedule
tests: it reads an SSP system itself (components, their parameter sets, OSP step hints, connections) and steps
it with one of the schedules the masters use, written out from their definitions:

- "gauss-seidel": components in order; just before a component steps, its due inputs are set from their
  sources' current outputs.
- "jacobi": at each point every due connection is propagated, as many passes as there are components (so
  direct feedthrough settles), then every due component steps.
- "sampled": at each point every due source is read, then every target is set (libcosim, fmpy.simulate_ssp).

Multi-rate as libcosim: component i steps at base points k with k % d_i == 0 for d_i * base_step; a connection
is due where k % lcm(d_source, d_target) == 0. `exchange_at_start=False` and `accumulate_time=True` give
fmpy.simulate_ssp's loop (inputs left at 0 for the first step; time advanced by repeated addition)."""

import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def _local(tag):
    return tag.rsplit("}", 1)[-1]


def _children(element, name):
    return [c for c in element if _local(c.tag) == name]


class System:
    def __init__(self, ssp, tmp_path, steps=None, values=None):
        """`steps`: {component: seconds} overriding the OSP hints; `values`: {component: {variable: value}}."""
        root = tmp_path / "ssp"
        with zipfile.ZipFile(ssp) as z:
            z.extractall(root)
        ssd = ET.parse(root / "SystemStructure.ssd").getroot()
        self.base_step = None
        for e in ssd.iter():
            if _local(e.tag) == "FixedStepAlgorithm":
                self.base_step = float(e.get("baseStepSize"))
        system = _children(ssd, "System")[0]
        self.components = []
        for c in _children(_children(system, "Elements")[0], "Component"):
            parameters = {}
            for b in c.iter():
                if _local(b.tag) == "ParameterBinding" and b.get("source"):
                    for p in ET.parse(root / b.get("source")).getroot().iter():
                        if _local(p.tag) == "Parameter":
                            parameters[p.get("name")] = float(list(p)[0].get("value"))
            hint = [float(h.get("value")) for h in c.iter() if _local(h.tag) == "StepSizeHint"]
            step = (steps or {}).get(c.get("name"), hint[0] if hint else None)
            parameters.update((values or {}).get(c.get("name"), {}))
            path = str(root / c.get("source"))
            md = read_model_description(path)
            self.components.append({
                "name": c.get("name"), "md": md, "path": path, "parameters": parameters,
                "decimation": 1 if step is None else round(step / self.base_step),
                "vr": {v.name: v for v in md.modelVariables},
            })
        index = {c["name"]: i for i, c in enumerate(self.components)}
        self.connections = []
        for c in _children(_children(system, "Connections")[0], "Connection"):
            src, dst = index[c.get("startElement")], index[c.get("endElement")]
            d = (self.components[src]["decimation"], self.components[dst]["decimation"])
            self.connections.append((src, self.components[src]["vr"][c.get("startConnector")].valueReference,
                                     dst, self.components[dst]["vr"][c.get("endConnector")].valueReference, math.lcm(*d)))

    def columns(self):
        """Every output of every component, in cablesim's order and naming (`component.variable`)."""
        return [(i, v) for i, c in enumerate(self.components) for v in c["md"].modelVariables
                if v.causality == "output" and v.type in ("Real", "Boolean", "Integer")]

    def run(self, stop, schedule, exchange_at_start=True, accumulate_time=False):
        """One row per base point 0..stop (time, then every column of `columns()`)."""
        slaves = []
        for c in self.components:
            s = FMU2Slave(guid=c["md"].guid, unzipDirectory=extract(c["path"]),
                          modelIdentifier=c["md"].coSimulation.modelIdentifier, instanceName=c["name"])
            s.instantiate()
            s.setupExperiment(startTime=0.0, stopTime=stop)
            for name, value in c["parameters"].items():
                v = c["vr"][name]
                if v.type == "Boolean":
                    s.setBoolean([v.valueReference], [bool(value)])
                elif v.type == "Integer":
                    s.setInteger([v.valueReference], [int(value)])
                else:
                    s.setReal([v.valueReference], [value])
            slaves.append(s)
        n = len(slaves)

        def propagate(dst, k):
            for src, svr, d, dvr, period in self.connections:
                if d == dst and k % period == 0:
                    slaves[d].setReal([dvr], slaves[src].getReal([svr]))

        def propagate_all(k):
            for _ in range(n):
                for dst in range(n):
                    propagate(dst, k)

        for s in slaves:
            s.enterInitializationMode()
        if exchange_at_start:
            propagate_all(0)
        for s in slaves:
            s.exitInitializationMode()
        columns = self.columns()
        h = self.base_step
        total = round(stop / h)
        rows, t = [], 0.0
        for k in range(total + 1):
            if not accumulate_time:
                t = k * h
            if schedule == "jacobi":
                propagate_all(k)
            rows.append([t] + [float(slaves[i].getReal([v.valueReference])[0] if v.type == "Real" else
                                     slaves[i].getBoolean([v.valueReference])[0]) for i, v in columns])
            if k == total:
                break
            if schedule == "sampled" and (exchange_at_start or k > 0):
                due = [(c, slaves[c[0]].getReal([c[1]])[0]) for c in self.connections if k % c[4] == 0]
                for (src, svr, d, dvr, period), value in due:
                    slaves[d].setReal([dvr], [value])
            for i, c in enumerate(self.components):
                d = c["decimation"]
                if k % d:
                    continue
                if schedule == "gauss-seidel":
                    propagate(i, k)
                slaves[i].doStep(currentCommunicationPoint=t, communicationStepSize=h if d == 1 else d * h)
            if accumulate_time:
                t += h
        for s in slaves:
            s.terminate()
            s.freeInstance()
        return np.array(rows)


def run_system(ssp, tmp_path, stop, schedule, **options):
    """System(ssp, tmp_path, **options).run(stop, schedule): the form a child process can be asked for."""
    return System(ssp, tmp_path, **options).run(stop, schedule)
