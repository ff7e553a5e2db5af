"""The two FMUs in OSP's libcosim (libcosimpy), a master this project did not write: its connections are
Jacobi with a one-step delay (the controller sees the plant of the previous step), and the paper's
thresholds still hold."""

import math

from fmpy import read_model_description
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NS = 1_000_000_000


def test_closed_loop_in_libcosim(plant_fmu, controller_fmu):
    log_output_level(CosimLogLevel.WARNING)
    vp = {v.name: v.valueReference for v in read_model_description(plant_fmu).modelVariables}
    vc = {v.name: v.valueReference for v in read_model_description(controller_fmu).modelVariables}
    ex = CosimExecution.from_step_size(step_size=NS // 1000)
    p = ex.add_local_slave(CosimLocalSlave(fmu_path=plant_fmu, instance_name="plant"))
    c = ex.add_local_slave(CosimLocalSlave(fmu_path=controller_fmu, instance_name="controller"))
    measurements = ["x", "y", "phi", "vx", "vy", "omega"] + [f"L{k}dot[{i}]" for k in (1, 2) for i in range(1, 5)]
    for n in measurements:
        assert ex.connect_real_variables(p, vp[n], c, vc[n]) == 0, n
    for i in range(1, 5):
        assert ex.connect_real_variables(c, vc[f"u[{i}]"], p, vp[f"u[{i}]"]) == 0
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    errors = [vc["e_x"], vc["e_y"], vc["e_phi"]]
    tensions = [vp[f"tension[{i}]"] for i in range(1, 5)]
    worst, min_tension = [0.0, 0.0, 0.0], float("inf")
    for k in range(1, 201):  # sample every 0.1 s up to 20 s
        assert ex.simulate_until(target_time=k * NS // 10), ex.status()
        e = observer.last_real_values(c, errors)
        min_tension = min(min_tension, *observer.last_real_values(p, tensions))
        if k >= 50:
            worst = [max(w, abs(v)) for w, v in zip(worst, e)]
    assert worst[0] <= 2e-3 and worst[1] <= 5e-3 and worst[2] <= 5e-3, worst
    assert min_tension > 1.0, min_tension


def test_the_shipped_system_opens_in_libcosim(cable_robot_ssp):
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path=cable_robot_ssp, step_size=NS // 1000)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    slaves = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(slaves) == {"plant", "controller"}
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(slaves["plant"])}
    assert ex.simulate_until(target_time=5 * NS), ex.status()
    y, anchor = observer.last_real_values(slaves["plant"], [refs["y"], refs["anchor[1].x"]])
    assert anchor == -1.12, "the shared geometry parameter set is applied"
    y_ref = 0.4 + 2 * math.exp(-5) - 2.4 * math.exp(-5 / 1.2)
    assert abs(y - y_ref) < 0.01, (y, y_ref)
