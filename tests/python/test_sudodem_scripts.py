"""Scripts written the way SudoDEM users write them (``tests/python/sudodem_scripts``, our own
scripts in SudoDEM's style), each run unchanged under the ``sudodem``/``sudodem2d`` launcher with
``-x``; every script writes what it measured to a JSON file and the numbers are asserted here."""
import bz2
import json
import math
import sys
from pathlib import Path

import pytest

from conftest import run_subprocess

SCRIPTS = Path(__file__).resolve().parent / "sudodem_scripts"
BIN = Path(sys.executable).parent


def run_script(name, tmp_path, launcher="sudodem", results="results.json", timeout=300):
    exe = BIN / launcher
    assert exe.exists(), f"the {launcher} launcher is not installed next to {sys.executable}"
    r = run_subprocess([str(exe), "-x", str(SCRIPTS / name)], timeout=timeout, cwd=str(tmp_path))
    assert r.returncode == 0, f"{name} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return json.loads((tmp_path / results).read_text())


def test_sphere_drop_rests_at_the_static_overlap_and_restarts_from_its_own_checkpoint(tmp_path):
    res = run_script("sphere_drop.py", tmp_path)
    m = 2650 * 4 / 3 * math.pi  # radius 1, density 2650
    assert res["mass"] == pytest.approx(m, rel=1e-12)
    # kn = harmonic mean of the two Kn = 1e8; at rest the wall pushes m g: overlap m g / kn
    assert res["kn"] == pytest.approx(1e8, rel=1e-12)
    # (still ringing down by ~5e-6 of the overlap after 2 s of local damping 0.3)
    assert res["overlap"] == pytest.approx(m * 9.8 / 1e8, rel=2e-5)
    assert res["z"] == pytest.approx(1.0 - m * 9.8 / 1e8, abs=2e-8)
    assert res["fn"] == pytest.approx(m * 9.8, rel=2e-5)
    assert res["iter"] == 20000
    assert res["labels"] == [1000, 0.3]          # labels are script variables
    assert res["color"] == [0.9, 0.1, 0.1]
    assert res["n_records"] == 19                 # iterPeriod 1000: iterations 1000 ... 19000
    assert res["intrs"] == [[1, 0]]               # Body.intrs() gives Interaction objects
    # the file saved by the PyRunner at iteration 10000 restarts bit-identically
    assert res["loaded_iter"] == 10000
    assert res["z_after_restart"] == res["z_end"]


def test_poly_superellipsoid_layers_fill_the_box(tmp_path):
    res = run_script("psuper_layers.py", tmp_path)
    assert res["n"] == 36 and res["check_dead"] is True and res["erased"] == []
    hw = 0.12
    assert -hw < res["xmin"] and res["xmax"] < hw and -hw < res["ymin"] and res["ymax"] < hw
    assert res["zmin"] > 0.0
    assert res["vmax"] < 0.1
    # eps = (1, 1): eight ellipsoid octants, V = (pi/6)(rx+ + rx-)(ry+ + ry-)(rz+ + rz-)
    v = math.pi / 6 * 0.03 * 0.04 * 0.02
    assert res["volume"] == pytest.approx(v, rel=1e-12)
    assert res["masses"][0] == pytest.approx(2650 * v, rel=1e-12)
    assert res["colors_distinct"] == 36           # random colour per body, as in SudoDEM


def test_box_preparation_then_continuation_from_the_saved_assembly(tmp_path):
    prep = run_script("box_prep.py", tmp_path, results="results_prep.json")
    assert prep["deleted"] == [46, 47, 48]        # the three strays outside the box
    assert prep["n_superquadrics"] == 40
    assert prep["calm_dead"] is True
    assert prep["saved_at"] == [1999]
    assert prep["periods_seen"] == [2, 5]         # the PyRunner changed its own period
    assert prep["first_late"] == [1100]           # iterLast=1000, iterPeriod=100: first run at 1100
    assert prep["kinetic_after_quiet"] < 1e-20    # quiet_system_flag zeroes the velocities
    load = run_script("box_load.py", tmp_path, results="results_load.json")
    assert load["loaded_iter"] == 1999 and load["iter"] == 1999 + 4000
    assert load["newton_class"] == "NewtonIntegrator"
    assert load["changed"] > 0
    assert load["tan_pp"] == [0.5]                # raised in the contacts and (new ones) by the material
    assert load["tan_pw"] == [0.0]                # walls keep frictionAngle 0
    assert load["n"] == 40
    assert 0.0 < load["zmin"] and load["zmax"] < 0.1
    assert load["savedata_period"] == 2500


def test_environment_of_scripts(tmp_path):
    (tmp_path / "sudodem_style.xml.bz2").write_bytes(bz2.compress(b'<?xml version="1.0"?><boost_serialization/>'))
    res = run_script("environment.py", tmp_path)
    assert res["modules"] == [math.pi, "float", "numpy", "doctest", "sudodem.geom", "sudodem", "sudodem.utils"]
    assert res["from_math"] == [math.pi, 2.0]
    assert res["colors_distinct"] == 5 and res["colors_in_unit_cube"] is True
    assert res["sphere_color"] == [0.2, 0.4, 0.6]
    assert res["wire"] == [True, True, False]
    assert res["qt"] == [12, 0]
    assert "has no attribute 'dvi'" in res["qt_typo"]
    assert res["shape_dict_keys"] == ["color", "eps1", "eps2", "rx", "ry", "rz", "wire"]
    assert res["mat_after_update"] == [2e5, pytest.approx(math.atan(0.4), rel=1e-15)]
    assert res["body_dict_has"] == ["dynamic", "id", "mask", "shape", "state"]
    assert res["clump"] == [False, False, -1, True]
    assert res["labeled"] == [True, "PyRunner"]
    it, t = res["stopped_at_time"]
    assert t >= 0.01 and t - 1e-5 < 0.01 and it == round(t / 1e-5)   # the first step reaching stopAtTime
    assert res["real"] == 4
    assert res["intr"][0] is True and res["intr"][1] == [0.0, 0.0, 1.0]
    assert res["intr"][2] == pytest.approx(0.4, rel=1e-12)   # the material after updateAttrs
    assert res["intr_set"] == 0.7
    assert res["after_setContactFriction"] == [pytest.approx(0.2, rel=1e-12)]
    assert res["after_calm"] == 0.0
    assert res["lsTmp"] == ["a", "b"]
    assert res["after_resetTime"] == [0, 0.0]
    assert res["after_load"] == it
    assert res["missing"]["FlexCompressionEngine"] is None  # the membrane triaxial exists now
    assert res["missing"]["hertz"] is None  # SuperquadricsMat2 exists now
    assert res["missing"]["peri3d"] is None  # and Peri3dController
    assert res["missing"]["appendClumped"] is None  # and clumps
    assert res["missing"]["fem"] is None  # and the membranes' module
    assert res["isinstance_missing"] is False
    assert "gravity has 2 components: the 3D scene needs 3" in res["gravity_2_in_3d"]
    assert "cannot read SudoDEM's or YADE's saved scenes" in res["foreign_load"]


def test_2d_disks_settle_and_the_script_checkpoints_itself(tmp_path):
    res = run_script("disks_2d.py", tmp_path, launcher="sudodem2d")
    assert res["dim"] == 2 and res["n"] == 40
    # saved from the PyRunner during step k (O.iter = k), O.pause() ends that step: O.iter = k + 1
    (k,) = res["stopped_at"]
    assert res["loaded_iter"] == k and res["iter"] == k + 1
    r = res["r"]
    assert res["mass"] == pytest.approx(2650 * math.pi * r * r, rel=1e-12)   # z_dim = 1
    assert res["ymin"] > 0.9 * r
    assert res["tan_phi"] == [pytest.approx(0.2, rel=1e-12)]
    assert res["mat_angle"] == pytest.approx(math.atan(0.2), rel=1e-12)
    assert res["vel0"] == [0.0, 0.0]
    assert res["matrix_trace"] == 2.0


def test_2d_launcher_maps_sudodem_to_the_2d_package(tmp_path):
    script = tmp_path / "s.py"
    script.write_text(
        "import json\n"
        "from sudodem import utils\n"
        "import sudodem.qt\n"
        "out = {'utils': utils.__name__, 'sudodem': sudodem.__name__, 'div': sudodem.qt.Gl1_Wall.div}\n"
        "from sudodem._superellipse_utils import *\n"
        "b = NewSuperellipse(0.75, 0.5, 1.0, O.materials.append(SuperellipseMat()))\n"
        "out['superellipse'] = [type(b.shape).__name__, b.shape.getArea(), b.state.mass]\n"
        "pt = PeriTriaxController(dynCell=True, z_dim=0.075, goal=(-1e5, -1e5), stressMask=3)\n"
        "out['peri'] = [list(pt.goal)[:2], pt.stressMask, pt.z_dim]\n"
        "try:\n"
        "    O.engines = [NewtonIntegrator(gravity=(0, 0, -9.81))]\n"
        "except ValueError as e:\n"
        "    out['gravity'] = str(e)\n"
        "json.dump(out, open('results.json', 'w'))\n")
    exe = BIN / "sudodem2d"
    assert exe.exists()
    r = run_subprocess([str(exe), "-x", str(script)], cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    out = json.loads((tmp_path / "results.json").read_text())
    assert out["utils"] == "sudodem.dim2.utils" and out["sudodem"] == "sudodem.dim2" and out["div"] == 20
    assert out["superellipse"][0] == "Superellipse"
    assert out["superellipse"][1] == pytest.approx(math.pi * 0.75 * 0.5, rel=1e-12)
    assert out["superellipse"][2] == pytest.approx(1000 * math.pi * 0.75 * 0.5, rel=1e-12)
    assert out["peri"] == [[-1e5, -1e5], 3, 0.075]   # SudoDEM2D's 2D controller
    assert "the 2D scene needs 2" in out["gravity"]


def test_minus_x_waits_for_a_finite_background_run(tmp_path):
    script = tmp_path / "bg.py"
    script.write_text(
        "O.bodies.append(sphere((0, 0, 0), 0.1))\n"
        "O.engines = [ForceResetter(), NewtonIntegrator(gravity=(0, 0, -1)),\n"
        "             PyRunner(command='open(\"it.txt\", \"w\").write(str(O.iter))', iterPeriod=500)]\n"
        "O.dt = 1e-4\n"
        "O.run(5000)\n")
    r = run_subprocess([str(BIN / "sudodem"), "-x", str(script)], cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    # iterations 0 ... 4999 ran (the PyRunner last fired at 4500), not a run cut short at exit
    assert (tmp_path / "it.txt").read_text() == "4500"


def test_star_import_in_plain_python_is_clean():
    # `from sudodem import *` gives the classes, O, utils and the minieigen types, but not the
    # modules that only scripts run by the launcher find (math, random, numpy, doctest).
    ns = {}
    exec("from sudodem import *", ns)
    for name in ("O", "utils", "sphere", "NewtonIntegrator", "Matrix3", "Vector6", "qt", "CompressionEngine"):
        assert name in ns, name
    for name in ("math", "random", "numpy", "doctest", "atan", "pi"):
        assert name not in ns, name


def test_triaxial_consolidation_then_undrained_and_drained_shear_from_the_saved_specimen(tmp_path):
    con = run_script("triax_consol.py", tmp_path, results="results_consol.json")
    # the servo reached the goals and the engine stopped the run there
    for s in con["stress"]:
        assert s == pytest.approx(1e5, rel=0.01)
    assert con["unbalanced"] <= 0.01
    assert con["calm_dead"] is True
    # quasi-static: Love-Weber over the box (compression negative) = the wall stresses, within 2 %
    for lw, s in zip(con["love_weber"], con["stress"]):
        assert -lw == pytest.approx(s, rel=0.02)
    # the record's last line is the stopping step: iteration, stresses, void ratio
    last = con["last_record"]
    assert last[0] == con["iter"] - 1
    assert last[6:9] == pytest.approx(con["stress"], rel=1e-9)
    assert last[11] == pytest.approx(con["void_ratio"], rel=1e-8)
    assert (tmp_path / "final_con.xml.bz2").exists()
    sh = run_script("triax_shear.py", tmp_path, results="results_shear.json")
    for mode in ("2", "1"):
        r = sh[mode]
        assert r["class"] == "CompressionEngine" and r["loaded_iter"] == con["iter"]
        assert r["tan"] == [0.5]                       # friction raised in the contacts
        ez = (r["size0"][2] - r["size"][2]) / r["size0"][2]
        assert 0.04 <= ez < 0.04 + 1e-4                # stopped at target_strain
        # axial speed rate*h0 after a 10-step ramp at half rate: steps = 0.04 / (2 * 2e-6) + 5
        assert r["iter"] - r["loaded_iter"] == pytest.approx(0.04 / (2.0 * 2e-6) + 5, abs=2)
        assert r["stress"][2] > 1.5e5                  # sheared
        assert r["work"] > 0
    v0 = math.prod(sh["2"]["size0"])
    assert math.prod(sh["2"]["size"]) == pytest.approx(v0, rel=1e-12)   # undrained: constant volume
    assert max(abs(row[5]) for row in sh["2"]["rows"]) < 1e-12
    for s in sh["1"]["stress"][:2]:                    # drained: lateral stress held
        assert s == pytest.approx(1e5, rel=0.02)


def test_2d_ellipse_layers_in_sudodem2d_style(tmp_path):
    res = run_script("ellipse_layers.py", tmp_path, launcher="sudodem2d")
    assert res["n"] == 60 and res["dead"] is True  # the runner killed itself at 60 bodies
    assert res["area"] == pytest.approx(math.pi * 0.3 * 0.2, rel=1e-12)
    assert res["mass"] == pytest.approx(2650 * math.pi * 0.3 * 0.2, rel=1e-12)
    assert res["finite"] and res["inside"]
    # resting on the floor: no ellipse deeper than its semi-minor axis minus a small overlap
    assert res["ymin"] > 0.19 and res["contacts"] > 60 and res["vmax"] < 0.05


def test_2d_periodic_consolidation_and_biaxial_shear_of_disks(tmp_path):
    res = run_script("peri_consol_disks.py", tmp_path, launcher="sudodem2d")
    c = res["consol"]
    # doneHook ran when both stresses were within relStressTol = 1e-3 of -100 kPa, unbalanced < 1e-3
    for s in c["stress"]:
        assert s == pytest.approx(-1e5, rel=1e-3)
    assert c["unbalanced"] <= 1e-3 and c["iter"] > 1000
    assert c["trsf_before"] < 0.7                      # the gas was compressed
    assert res["n_engines"] == 4                       # O.engines[:4] assigned inside the hook
    # Love–Weber stress of the cell (branch vectors through the faces) = the controller's
    assert res["love_weber"][0] == pytest.approx(c["stress"][0], rel=1e-9)
    assert res["love_weber"][1] == pytest.approx(c["stress"][1], rel=1e-9)
    assert res["cross"] > 10 and res["contacts"] > 500
    assert 0.80 < res["phi"] < 0.88                    # frictionless polydisperse disks: near RCP
    assert res["loaded_trsf"] == 1.0                   # trsf reset before the save
    for k, (ex, ey, sx, sy) in enumerate(res["shear"]):
        # true strain at 0.05/s (the rate set at a step deforms the cell from the next one)
        assert ey == pytest.approx(-0.05 * 5e-5 * (1000 * (k + 1) - 1), abs=1e-9)
        assert sx == pytest.approx(-1e5, rel=0.02)     # lateral stress held
    sy = [r[3] for r in res["shear"]]
    assert all(b < a for a, b in zip(sy, sy[1:])) and sy[-1] < -2e5   # axial load grows
    assert res["shear"][-1][0] > 0                     # the packing expands laterally
