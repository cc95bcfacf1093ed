"""O.save / O.load / O.saveTmp / O.loadTmp: a run saved at step k, loaded and run to step n is
bit-identical to the straight run to n (spheres, superellipsoids, poly-superellipsoids, GJK
particles, with PyRunner commands and labels); bad files raise clear errors and leave the scene."""
import logging
import math

import pytest

import sudodem
from sudodem import (
    O, utils, NewPolySuperellipsoid, NewSuperquadrics2, GJKCuboid, GJKPolyhedron, GJKCylinder, PolySuperellipsoidMat,
    ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner, Bo1_Sphere_Aabb,
    Bo1_Wall_Aabb, Bo1_PolySuperellipsoid_Aabb, Bo1_Superquadrics_Aabb, Bo1_GJKParticle_Aabb,
    Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom,
    Ig2_Wall_Superquadrics_SuperquadricsGeom, Ig2_Wall_GJKParticle_GJKParticleGeom,
    Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom, Ig2_Superquadrics_Superquadrics_SuperquadricsGeom,
    Ig2_GJKParticle_GJKParticle_GJKParticleGeom, Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys,
    PolySuperellipsoidLaw,
)
from sudodem import _superquadrics_utils as squ

counter = {"n": 0}


def build():
    O.reset()
    squ.setSeed(4)
    m = PolySuperellipsoidMat(label="m", Kn=1e5, Ks=7e4, frictionAngle=0.4, density=2650, betan=0.2, betas=0.2)
    O.materials.append(m)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=m))
    for a, p in [(0, -0.3), (0, 0.3), (1, -0.3), (1, 0.3)]:
        O.bodies.append(utils.wall(p, axis=a, sense=1 if p < 0 else -1, material=m))
    makers = [
        lambda: utils.sphere((0, 0, 0), 0.04, material=m),
        lambda: NewSuperquadrics2(0.05, 0.04, 0.03, 0.6, 1.3, m, True),
        lambda: NewPolySuperellipsoid([0.8, 1.2], [0.05, 0.03, 0.04, 0.045, 0.03, 0.04], m, True, False),
        lambda: GJKCuboid([0.03, 0.04, 0.035], 0.003, m, True),
        lambda: GJKPolyhedron([], [0.05] * 3, 0.003, m, True),
        lambda: GJKCylinder(0.03, 0.06, 0.003, m, True),
    ]
    for k in range(24):
        b = makers[k % len(makers)]()
        b.state.pos = (-0.2 + 0.13 * (k % 4), -0.2 + 0.13 * ((k // 4) % 4), 0.08 + 0.11 * (k // 16) + 0.02 * (k % 3))
        b.state.vel = (0.3 * ((k % 3) - 1), 0.2 * ((k % 2) - 0.5), -0.5)
        O.bodies.append(b)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_PolySuperellipsoid_Aabb(), Bo1_Superquadrics_Aabb(),
                               Bo1_GJKParticle_Aabb()], verletDist=0.01, label="collider"),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(),
                         Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom(), Ig2_Wall_Superquadrics_SuperquadricsGeom(),
                         Ig2_Wall_GJKParticle_GJKParticleGeom(), Ig2_GJKParticle_GJKParticle_GJKParticleGeom(),
                         Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(),
                         Ig2_Superquadrics_Superquadrics_SuperquadricsGeom()],
                        [Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys()],
                        [PolySuperellipsoidLaw()]),
        NewtonIntegrator(damping=0.1, gravity=(0, 0, -9.81), label="newton"),
        PyRunner(command="counter['n'] += 1", iterPeriod=100, label="tick"),
    ]
    O.dt = 5e-5


def snapshot():
    return [(tuple(b.state.pos), tuple(b.state.vel), tuple(b.state.angVel), tuple(b.state.ori)) for b in O.bodies]


def test_save_load_continue_is_bit_identical(tmp_path):
    build()
    O.run(3000, True)
    real = sum(1 for i in O.interactions if i.isReal)
    assert real >= 8
    f = tmp_path / "k.sudodem"
    O.save(str(f))
    r_before = squ._rng.random()  # the generator moves on after the save
    ticks_at_save = counter["n"]
    O.run(2000, True)
    straight = snapshot()
    ticks_straight = counter["n"] - ticks_at_save
    # Load into a scene that was changed meanwhile.
    O.reset()
    O.bodies.append(utils.sphere((0, 0, 5), 1.0))
    O.load(str(f))
    assert O.iter == 3000
    assert squ._rng.random() == r_before  # the random generator state came back
    assert isinstance(O.engines[-1], PyRunner) and O.engines[-1].label == "tick"
    assert O.engines[3].damping == pytest.approx(0.1)
    assert len(O.materials) == 1 and O.materials[0].label == "m"
    assert O.bodies[6].material.label == "m"
    counter["n"] = 0
    O.run(2000, True)
    assert counter["n"] == ticks_straight  # the PyRunner's command string survived
    assert snapshot() == straight  # bit-identical (floats compared exactly)


def test_save_tmp_and_load_tmp():
    build()
    O.run(500, True)
    O.saveTmp("a")
    O.run(700, True)
    ref = snapshot()
    O.loadTmp("a")
    assert O.iter == 500
    O.run(700, True)
    assert snapshot() == ref
    with pytest.raises(KeyError, match="saveTmp"):
        O.loadTmp("never-saved")


def test_bad_files_raise_and_leave_the_scene(tmp_path):
    build()
    O.run(100, True)
    f = tmp_path / "k.sudodem"
    O.save(str(f))
    data = f.read_bytes()
    n_bodies, it = len(O.bodies), O.iter
    for name, bad, match in [
        ("truncated", data[: len(data) // 2], "corrupted or truncated"),
        ("flipped", data[:-50] + bytes([data[-50] ^ 1]) + data[-49:], "checksum"),
        ("newer", data[:8] + (99).to_bytes(4, "little") + data[12:], "newer sudodem"),
        ("garbage", b"not a checkpoint" * 4, "not a sudodem checkpoint"),
    ]:
        g = tmp_path / name
        g.write_bytes(bad)
        with pytest.raises(ValueError, match=match):
            O.load(str(g))
        assert len(O.bodies) == n_bodies and O.iter == it  # untouched
    with pytest.raises(OSError):
        O.load(str(tmp_path / "missing"))
    # A 3D checkpoint is not a 2D scene.
    with pytest.raises(ValueError, match="3D scene"):
        sudodem.dim2.O.load(str(f))


def test_callable_pyrunner_is_reported_by_name(tmp_path, caplog):
    build()

    def my_hook():
        pass
    O.engines = O.engines + [PyRunner(command=my_hook, iterPeriod=10)]
    with caplog.at_level(logging.WARNING, logger="sudodem"):
        O.save(str(tmp_path / "c.sudodem"))
    assert "my_hook" in caplog.text
