"""Smoke run of the clump example at a small size: both kinds finish, write their summary, VTK
series and plot, and the clump rod weighs the union of its three spheres (each lens once)."""
import json
import math
import pathlib
import sys

import pytest

from conftest import run_subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent


@pytest.mark.parametrize("kind", ["clump", "cylinder"])
def test_clump_rods_example(tmp_path, kind):
    pytest.importorskip("matplotlib")
    out = tmp_path / kind
    r = run_subprocess([str(BIN / "sudodem"), "-x", str(ROOT / "examples" / "clump_rods.py"), kind, str(out), "60", "4000"],
                       timeout=600, cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr[-2000:]
    s = json.loads((out / "summary.json").read_text())
    R, rho = 2.5e-3, 2650.0
    if kind == "clump":
        d = 1.25 * R
        lens = math.pi * (4 * R + d) * (2 * R - d) ** 2 / 12
        v = 3 * 4 / 3 * math.pi * R ** 3 - 2 * lens
    else:
        v = math.pi * R ** 2 * 4.5 * R
    assert s["rod_mass"] == pytest.approx(rho * v, rel=2e-3 if kind == "clump" else 2e-2)
    assert 0.0 < s["packing_fraction_lower_half"] < 0.7 and s["contacts"] > 0
    assert (out / "profile.png").exists() and list((out / "vtk").glob("*.pvd"))
