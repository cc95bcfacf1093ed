"""Smoke run of the membrane-impact example (Fig. 8) at a small size: it finishes, writes its
summary, VTK series and plot; the membrane sags under its own weight first, the column's base
reaches it at the free-fall time √(2h/g), and the membrane then deflects further."""
import json
import math
import pathlib
import sys

import pytest

from conftest import run_subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent


def test_membrane_impact_example(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "impact"
    r = run_subprocess([str(BIN / "sudodem"), "-x", str(ROOT / "examples" / "membrane_impact.py"), str(out), "20",
                        "8000"], timeout=600, cwd=str(tmp_path), env={"PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr[-2000:]
    s = json.loads((out / "summary.json").read_text())
    assert s["particles"] == 20 and s["nodes"] == 625 and s["triangles"] == 1152
    # sag of the 0.3 m square drum of 1 kg/m² under gravity against Hencky's w0 = 0.662 a
    # (q a / E t)^(1/3) of the circular membrane inscribed in it (radius a = 0.15, ν = 0.25): the
    # square, with more area beyond the circle, sags a little more (measured 1.09 ×)
    q = 1000 * 1e-3 * 9.81
    hencky = 0.662 * 0.15 * (q * 0.15 / (1e6 * 1e-3)) ** (1 / 3)
    assert 1.0 < s["sag_under_own_weight_m"] / hencky < 1.25, (s["sag_under_own_weight_m"], hencky)
    assert s["time_of_max_deflection_s"] > s["first_impact_expected_s"] == pytest.approx(math.sqrt(0.1 / 9.81))
    assert s["max_deflection_m"] > s["sag_under_own_weight_m"]
    assert (out / "deflection.png").exists() and list((out / "vtk").glob("*membranes*.vtu"))


@pytest.mark.parametrize("mode", ["perpendicular", "vertical"])
def test_landslide_example(tmp_path, mode):
    """The landslide (Section 7.5, reduced): the rocks settle, slide and reach the barrier, which
    deflects downstream; its bottom and side edges stay fixed."""
    pytest.importorskip("matplotlib")
    out = tmp_path / mode
    r = run_subprocess([str(BIN / "sudodem"), "-x", str(ROOT / "examples" / "landslide.py"), mode, str(out), "60",
                        "9000"], timeout=600, cwd=str(tmp_path), env={"PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr[-2000:]
    s = json.loads((out / "summary.json").read_text())
    assert s["rocks"] == 60 and s["barrier_triangles"] == 300 and s["barrier_nodes"] == 176
    assert s["max_barrier_deflection_m"] > 0.02 and s["front_x_m"] > 3.5   # the slide reached the barrier at x = 4
    assert s["rocks_retained"] + s["rocks_passed"] == 60
    assert (out / "barrier.png").exists() and list((out / "vtk").glob("*membranes*.vtu"))
