"""`cablesim linearize` cross-checked with an independent tool: scipy's eigenvalues and eigenvectors (the frequency
response as a sum over the modes) of the A, B, C, D it writes, continuous and sampled, against the eigenvalues and the Bode data it reports; and its files
as a reader gets them (the names of rows and columns, the JSON's fields)."""

import csv
import json
import subprocess

import numpy as np
import pytest
import scipy.linalg

from conftest import FMU_DIR


def read_matrix(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    columns = rows[0][1:]
    names = [r[0] for r in rows[1:]]
    values = np.array([[float(x) for x in r[1:]] for r in rows[1:]]).reshape(len(names), len(columns))
    return values, names, columns


def linearize(cablesim, out, *args):
    result = subprocess.run([cablesim, "linearize", *args, "--out", str(out)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return result.stdout, json.loads((out / "linearization.json").read_text())


def reported_eigenvalues(summary):
    return np.array([complex(e["re"], e["im"]) for e in summary["eigenvalues"]])


def same_set(found, expected, rtol):
    found, expected = np.sort_complex(found), np.sort_complex(expected)
    assert len(found) == len(expected)
    scale = np.abs(expected).max()
    assert np.abs(found - expected).max() <= rtol * scale, (found, expected)


def modal_response(a, b, c, d, points):
    """c (pI - a)^-1 b + d at each point p, from scipy's eigendecomposition of a (a sum over the modes), not by
    solving at each point as cablesim does. (scipy.signal's freqresp goes through a transfer function's
    polynomials, which 17 states make meaningless.)"""
    eigenvalues, right = scipy.linalg.eig(a)
    left = np.linalg.inv(right)
    residues = (c @ right) * (left @ b)
    return np.array([np.sum(residues / (p - eigenvalues)) + d for p in points])


PAPER = ["--at", "10", "--inputs-of", "plant.Td", "--outputs", "plant.x,plant.y,plant.phi", "--bode", "plant.Td[2],plant.y"]


@pytest.mark.parametrize("sampled", [False, True], ids=["continuous", "sampled"])
def test_the_paper_loops_matrices_give_scipy_the_eigenvalues_and_frequency_response_cablesim_reports(cablesim, tmp_path, sampled):
    args = [str(FMU_DIR / "CableRobot.ssp"), *PAPER, *(["--sampled", "controller"] if sampled else [])]
    stdout, summary = linearize(cablesim, tmp_path, *args)
    a, states, columns = read_matrix(tmp_path / "A.csv")
    b, rows_b, inputs = read_matrix(tmp_path / "B.csv")
    c, outputs, columns_c = read_matrix(tmp_path / "C.csv")
    d, _, _ = read_matrix(tmp_path / "D.csv")
    assert states == columns == rows_b == columns_c == summary["states"] and len(states) == 17
    assert inputs == ["plant.Td[1]", "plant.Td[2]", "plant.Td[3]"] and outputs == ["plant.x", "plant.y", "plant.phi"]
    # The CSV and the JSON hold the same numbers, to the bit.
    assert np.array_equal(a, np.array(summary["A"])) and np.array_equal(d, np.array(summary["D"]))
    same_set(scipy.linalg.eigvals(a), reported_eigenvalues(summary), 1e-9)
    assert summary["loop"] == ("sampled" if sampled else "continuous") and summary["verdict"]["stable"]
    assert "verdict: stable" in stdout
    bode = np.loadtxt(tmp_path / "bode.csv", delimiter=",", skiprows=1)
    frequencies, magnitude, phase = bode[:, 0], bode[:, 1], bode[:, 3]
    w = 2 * np.pi * frequencies
    if sampled:
        assert summary["period"] == 1e-3
        points = np.exp(1j * w * summary["period"])
    else:
        points = 1j * w
    response = modal_response(a, b[:, 1], c[1, :], d[1, 1], points)
    assert np.allclose(magnitude, np.abs(response), rtol=1e-8, atol=0), np.abs(magnitude / np.abs(response) - 1).max()
    # The phase, unwrapped by each, differs by whole turns at most.
    turns = (phase - np.degrees(np.unwrap(np.angle(response)))) / 360
    assert np.allclose(turns, np.round(turns), atol=1e-8)
    for name in ("poles.png", "bode.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_rigid_law_is_unstable_and_the_composite_law_stable_in_the_linear_picture(cablesim, tmp_path):
    """The paper's point (section III), without a simulation: at the same operating point the rigid law alone has
    an eigenvalue in the right half plane, and the corrective term moves every one to the left."""
    ssp = str(FMU_DIR / "CableRobot.ssp")
    _, composite = linearize(cablesim, tmp_path / "composite", ssp, "--at", "1")
    _, rigid = linearize(cablesim, tmp_path / "rigid", ssp, "--at", "1", "--set", "controller.corrective=false")
    assert composite["verdict"]["stable"] and not rigid["verdict"]["stable"]
    assert rigid["verdict"]["abscissa"] > 1.0 > 0 > composite["verdict"]["abscissa"]
    # The whole paper loop from the FMUs' own derivatives, each within 1e-6 of its central differences.
    assert {c["name"]: c["method"] for c in composite["components"]} == {"plant": "exact", "controller": "exact"}
    assert all(c["agreement_with_central_differences"] < 1e-6 for c in composite["components"])
