"""Smoke runs of the periodic examples at small sizes: they finish, write their records and plots,
and give physically sensible numbers (the full-size figures are in the README)."""
import json
import pathlib
import sys

import pytest

from conftest import run_subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent


def _run(launcher, script, out, *args):
    r = run_subprocess([str(BIN / launcher), "-x", str(ROOT / "examples" / script), str(out), *map(str, args)],
                       timeout=600, cwd=str(out.parent))
    assert r.returncode == 0, f"{script} failed:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
    return json.loads((out / "summary.json").read_text())


def test_periodic_simple_shear_and_biaxial_2d(tmp_path):
    pytest.importorskip("matplotlib")
    s = _run("sudodem2d", "periodic_simple_shear_2d.py", tmp_path / "shear", 200, 0.3, 5e-3)
    assert 0.78 < s["phi_consolidated"] < 0.88
    assert 0.1 < s["macroscopic_friction_mean"] < 0.6
    assert (tmp_path / "shear" / "shear.png").exists() and (tmp_path / "shear" / "shear.txt").exists()
    b = _run("sudodem2d", "periodic_simple_shear_2d.py", tmp_path / "biax", 200, 0.03, 5e-3, "biax")
    assert 0.2 < b["peak_q_over_p"] < 0.8 and b["lateral_stress_max_error"] < 0.1
    assert (tmp_path / "biax" / "biax.png").exists()


def test_periodic_triaxial_3d(tmp_path):
    pytest.importorskip("matplotlib")
    s = _run("sudodem", "periodic_triaxial.py", tmp_path / "triax", 150, 0.03)
    assert 0.58 < s["phi_consolidated"] < 0.66
    assert 0.3 < s["peak_q_over_p"] < 2.0 and s["lateral_stress_max_error"] < 0.1
    assert (tmp_path / "triax" / "triax.png").exists()
