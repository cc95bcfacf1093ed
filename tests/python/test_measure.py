"""utils.getStress / fabricTensor / avgNumInteractions / getMeanCN / porosity on a simple-cubic
lattice squeezed between six walls (closed forms: see tests/measure.rs)."""
import math

import pytest

from sudodem import *  # noqa: F401,F403
from sudodem import utils


def _lattice(n=3, r=0.01, delta=1e-5):
    O.reset()
    m = O.materials.append(RolFrictMat(Kn=1e5, Ks=1e5, frictionAngle=0.5, density=1000))
    sp = 2 * r - delta
    L = (n - 1) * sp + 2 * (r - delta)
    for axis in range(3):
        O.bodies.append(utils.wall(-(r - delta), axis=axis, sense=1, material=m))
        O.bodies.append(utils.wall(L - (r - delta), axis=axis, sense=-1, material=m))
    for i in range(n):
        for j in range(n):
            for k in range(n):
                O.bodies.append(utils.sphere((i * sp, j * sp, k * sp), r, material=m))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], [RollingResistanceLaw()]),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-7
    O.step()
    return n, r, delta, L


def test_stress_is_the_closed_form_with_compression_negative():
    n, r, delta, L = _lattice()
    s = utils.getStress(L ** 3)
    expect = -1e5 * delta * n ** 3 * (2 * r - delta) / L ** 3
    for a in range(3):
        assert s[a, a] == pytest.approx(expect, rel=1e-9)
        for b in range(3):
            if a != b:
                assert abs(s[a, b]) < 1e-9 * abs(expect)
    # Default volume: the particles' box.
    assert utils.getStress()[2, 2] == pytest.approx(expect * (L / (L + 2 * delta)) ** 3, rel=1e-9)


def test_fabric_coordination_porosity():
    n, r, delta, L = _lattice()
    f = utils.fabricTensor()
    for a in range(3):
        for b in range(3):
            assert f[a, b] == pytest.approx(1 / 3 if a == b else 0.0, abs=1e-12)
    strong, weak = utils.fabricTensor(splitTensor=True)
    assert weak[0, 0] + strong[0, 0] == pytest.approx(1 / 3, abs=1e-12)
    assert utils.avgNumInteractions() == pytest.approx(6 * (n - 1) / n, abs=1e-12)
    assert utils.getMeanCN() == utils.avgNumInteractions()
    assert utils.avgNumInteractions(skipFree=True) == pytest.approx(6 * (n - 1) / n, abs=1e-12)
    v = n ** 3 * 4 / 3 * math.pi * r ** 3
    assert utils.porosity(L ** 3) == pytest.approx(1 - v / L ** 3, abs=1e-12)


def test_bad_input_names_the_argument():
    _lattice()
    with pytest.raises(ValueError, match="cutoff"):
        utils.avgNumInteractions(cutoff=0.7)
    with pytest.raises(ValueError, match="volume"):
        utils.getStress(float("inf"))
    with pytest.raises(TypeError, match="volume"):
        utils.porosity("big")


def test_empty_scene():
    O.reset()
    assert utils.avgNumInteractions() == 0.0
    assert math.isnan(utils.porosity())
    assert utils.getStress()[0, 0] == 0.0
