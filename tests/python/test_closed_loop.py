"""The paper's results from the two FMUs composed in Python at h = 1 ms (Figs. 2, 3 and 4)."""

import numpy as np

import closed_loop


def test_rigid_law_alone_diverges_before_10_s(plant_fmu, controller_fmu):
    times, rows, _ = closed_loop.run(plant_fmu, controller_fmu, stop=10.0, corrective=False)
    errors = np.abs(rows[:, 7:10])
    over = np.nonzero(errors.max(axis=1) > 0.1)[0]
    assert over.size > 0, f"max |e| only {errors.max()}"
    assert times[over[0]] < 10.0


def test_composite_law_tracks_the_paper_reference_with_cables_taut(plant_fmu, controller_fmu):
    times, rows, diverged = closed_loop.run(plant_fmu, controller_fmu, stop=20.0, corrective=True)
    assert not diverged and times[-1] == 20.0
    settled = rows[times >= 5.0]
    ex, ey, ephi = (np.max(np.abs(settled[:, k])) for k in (7, 8, 9))
    assert ex <= 2e-3, ex
    assert ey <= 5e-3, ey
    assert ephi <= 5e-3, ephi
    assert rows[:, 3:7].min() > 1.0, rows[:, 3:7].min()


def test_switching_the_corrective_term_off_mid_run_destabilises_a_settled_robot(plant_fmu, controller_fmu):
    times, rows, diverged = closed_loop.run(plant_fmu, controller_fmu, stop=15.0, corrective_off_at=5.0)
    errors = np.abs(rows[:, 7:10]).max(axis=1)
    assert errors[(times > 4.0) & (times <= 5.0)].max() < 5e-3, "tracking before the switch"
    assert errors.max() > 0.1, f"after the switch the fast subsystem must diverge (max |e| {errors.max()})"
