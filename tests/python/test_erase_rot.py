"""O.bodies.erase and State.rot."""
import math

import pytest
from sudodem import *


def _scene():
    mat = O.materials.append(RolFrictMat(Kn=1e6, Ks=1e6, frictionAngle=0.0, density=1000))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    a = O.bodies.append(sphere((0, 0, 0.0099), 0.01, material=mat))
    b = O.bodies.append(sphere((0.05, 0, 0.0099), 0.01, material=mat))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                                 [RollingResistanceLaw(use_rolling_resistance=False)]),
                 NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 1e-5
    return a, b


def test_erased_body_leaves_its_contacts_and_stays_put():
    a, b = _scene()
    O.run(10, True)
    assert len(O.interactions.withBody(a)) == 1
    z_before = O.bodies[b].state.pos[2]
    O.bodies.erase(a)
    assert len(O.interactions.withBody(a)) == 0
    with pytest.raises(IndexError, match="erased"):
        O.bodies[a]
    assert [x.id for x in O.bodies] == [0, b]
    O.run(100, True)
    # the other sphere still rests on the wall (pushed up by its overlap, not falling through)
    assert O.bodies[b].state.pos[2] > z_before - 1e-4
    assert len(O.interactions.withBody(a)) == 0
    with pytest.raises(ValueError, match="already erased"):
        O.bodies.erase(a)
    with pytest.raises(ValueError):
        O.bodies.erase(99)


def test_rot_is_the_rotation_vector_from_the_reference_orientation():
    O.materials.append(FrictMat(density=1000))
    i = O.bodies.append(sphere((0, 0, 0), 1.0))
    O.bodies[i].state.angVel = (0, 0, 2.0)
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0)]
    O.dt = 1e-3
    O.run(500, True)
    r = O.bodies[i].state.rot()
    assert r[2] == pytest.approx(1.0, rel=1e-9)  # 2 rad/s for 0.5 s
    assert abs(r[0]) < 1e-12 and abs(r[1]) < 1e-12
    ax, ang = O.bodies[i].state.ori.toAxisAngle()
    assert ang == pytest.approx(1.0, rel=1e-9)
