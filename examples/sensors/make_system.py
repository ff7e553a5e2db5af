"""Builds Sensors.fmu (pythonfmu) and CableRobotWithSensors.ssp: CableRobotWithDrives.ssp with the sensors
between the plant and the controller, stepped first, at the controller's 1 ms.

    .venv/bin/python examples/sensors/make_system.py [--out target/fmu] [--drives target/fmu/CableRobotWithDrives.ssp]

cablesim runs the system like any other, with the Python library the FMU embeds loaded first:
    target/release/cablesim run target/fmu/CableRobotWithSensors.ssp --preload "$(.venv/bin/python examples/sensors/make_system.py --libpython)"
"""

import argparse
import os
import pathlib
import subprocess
import sys
import sysconfig
import tempfile
import xml.etree.ElementTree as ET
import zipfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
MEASURED = ["x", "y", "phi", "vx", "vy", "omega"]
CABLES = range(1, 5)


def libpython():
    """The shared Python library a pythonfmu FMU needs in the process that loads it."""
    return str(pathlib.Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY"))


def build_fmu(out_dir):
    tool = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(tool), "build", "-f", str(HERE / "Sensors.py"), "-d", str(out_dir)], check=True, capture_output=True)
    return pathlib.Path(out_dir) / "Sensors.fmu"


def _q(prefix, tag):
    return f"{{{NS[prefix]}}}{tag}"


def _connector(parent, name, kind):
    c = ET.SubElement(parent, _q("ssd", "Connector"), name=name, kind=kind)
    ET.SubElement(c, _q("ssc", "Real"))


def build(out_dir, drives_ssp):
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    with tempfile.TemporaryDirectory() as tmp:
        fmu = build_fmu(tmp)
        with zipfile.ZipFile(drives_ssp) as z:
            entries = {n: z.read(n) for n in z.namelist()}
        root = ET.fromstring(entries["SystemStructure.ssd"])
        root.set("name", "CableRobotWithSensors")
        system = root.find("ssd:System", NS)
        system.set("name", "CableRobotWithSensors")
        system.set("description", "The drives system with encoders, a noisy pose tracker and a measurement delay (a pythonfmu FMU) between the plant and the controller")
        elements = system.find("ssd:Elements", NS)
        sensors = ET.Element(_q("ssd", "Component"), name="sensors", type="application/x-fmu-sharedlibrary", source="resources/Sensors.fmu")
        connectors = ET.SubElement(sensors, _q("ssd", "Connectors"))
        inputs = MEASURED + [f"q[{i}]" for i in CABLES] + [f"L1[{i}]" for i in CABLES]
        outputs = [f"{n}_m" for n in MEASURED] + [f"L1dot_m[{i}]" for i in CABLES] + [f"L2dot_m[{i}]" for i in CABLES]
        for n in inputs:
            _connector(connectors, n, "input")
        for n in outputs:
            _connector(connectors, n, "output")
        annotation = ET.SubElement(ET.SubElement(sensors, _q("ssd", "Annotations")), _q("ssc", "Annotation"), type="com.opensimulationplatform")
        ET.SubElement(annotation, _q("osp", "StepSizeHint"), value="0.001")
        elements.insert(0, sensors)
        plant = next(c for c in elements.findall("ssd:Component", NS) if c.get("name") == "plant")
        plant_connectors = plant.find("ssd:Connectors", NS)
        for n in [f"q[{i}]" for i in CABLES] + [f"L1[{i}]" for i in CABLES]:
            _connector(plant_connectors, n, "output")
        connections = system.find("ssd:Connections", NS)
        for c in list(connections):
            if c.get("startElement") == "plant" and c.get("endElement") == "controller":
                connections.remove(c)
        def connect(a, av, b, bv):
            ET.SubElement(connections, _q("ssd", "Connection"), startElement=a, startConnector=av, endElement=b, endConnector=bv)
        for n in inputs:
            connect("plant", n, "sensors", n)
        for n in MEASURED:
            connect("sensors", f"{n}_m", "controller", n)
        for i in CABLES:
            connect("sensors", f"L1dot_m[{i}]", "controller", f"L1dot[{i}]")
            connect("sensors", f"L2dot_m[{i}]", "controller", f"L2dot[{i}]")
        entries["SystemStructure.ssd"] = b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root)
        entries["resources/Sensors.fmu"] = fmu.read_bytes()
        ssp = out_dir / "CableRobotWithSensors.ssp"
        with zipfile.ZipFile(ssp, "w") as z:
            for name, data in entries.items():
                z.writestr(name, data, compress_type=zipfile.ZIP_STORED if name.endswith(".fmu") else zipfile.ZIP_DEFLATED)
    return ssp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    # Where cargo builds: CARGO_TARGET_DIR when set (a relative one is the workspace's).
    fmu = ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "fmu"
    parser.add_argument("--out", default=str(fmu))
    parser.add_argument("--drives", default=str(fmu / "CableRobotWithDrives.ssp"))
    parser.add_argument("--libpython", action="store_true", help="print the library to preload and exit")
    args = parser.parse_args()
    if args.libpython:
        print(libpython())
        return
    print(f"wrote {build(args.out, args.drives)}")


if __name__ == "__main__":
    main()
