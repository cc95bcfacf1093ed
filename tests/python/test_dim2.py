"""The 2D namespace ``sudodem.dim2``: disks, 2D walls, Vector2 positions, scalar angular
quantities; statics and an elastic collision checked against analytic results."""
import math

import numpy as np
import pytest

import sudodem
from sudodem.dim2 import *  # noqa: F401,F403  (what 2D scripts do)
from sudodem.dim2 import O, utils, disk, Vector2, RolFrictMat, FrictMat

G = 9.8


def _engines(damping, gravity=(0, -G)):
    return [
        ForceResetter(),  # noqa: F405
        InsertionSortCollider([Bo1_Disk_Aabb(), Bo1_Wall_Aabb()]),  # noqa: F405
        InteractionLoop(  # noqa: F405
            [Ig2_Wall_Disk_ScGeom(), Ig2_Disk_Disk_ScGeom()],  # noqa: F405
            [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],  # noqa: F405
            [RollingResistanceLaw(use_rolling_resistance=False)],  # noqa: F405
        ),
        NewtonIntegrator(damping=damping, gravity=gravity),  # noqa: F405
    ]


def test_namespace_is_2d():
    assert O.dim == 2
    assert O is not sudodem.O
    assert sudodem.O.dim == 3
    assert callable(disk) and callable(utils.disk) and callable(utils.wall)


def test_disk_body_values():
    mat = RolFrictMat(Kn=1e6, Ks=1e6, frictionAngle=0, density=2000)
    O.materials.append(mat)
    O.bodies.append(utils.disk((1.5, -2.0), 0.25, z_dim=0.5, material=mat))
    b = O.bodies[0]
    st = b.state
    assert isinstance(st.pos, Vector2)
    assert st.pos == Vector2(1.5, -2.0)
    assert (st.pos[0], st.pos[1], st.pos.x, st.pos.y) == (1.5, -2.0, 1.5, -2.0)
    assert isinstance(st.vel, Vector2)
    assert isinstance(st.angVel, float) and st.angVel == 0.0
    assert isinstance(st.ori, float) and st.ori == 0.0
    m = 2000 * math.pi * 0.25 ** 2 * 0.5
    assert st.mass == pytest.approx(m, rel=1e-14)
    assert st.inertia == pytest.approx(0.5 * m * 0.25 ** 2, rel=1e-14)  # solid disk
    assert b.shape.radius == 0.25
    st.angVel = 3.5
    st.vel = (1, 2)
    st.ori = 0.25
    assert (st.angVel, st.vel, st.ori) == (3.5, Vector2(1, 2), pytest.approx(0.25, abs=1e-15))
    with pytest.raises(ValueError):
        st.pos = (1, 2, 3)
    with pytest.raises(TypeError):
        st.angVel = (0, 0, 1)


def test_2d_wall_axis_range():
    with pytest.raises(ValueError, match="axis"):
        utils.wall(0, axis=2)
    w = utils.wall(0.5, axis=1, sense=1)
    O.bodies.append(w)
    assert O.bodies[0].shape.axis == 1 and O.bodies[0].shape.sense == 1
    assert O.bodies[0].state.pos == Vector2(0, 0.5)


def test_disk_rests_on_wall_with_static_overlap():
    kn, rho, r, zd = 1e6, 2650.0, 0.5, 0.1
    mat = RolFrictMat(Kn=kn, Ks=0.7 * kn, frictionAngle=0, density=rho)
    O.materials.append(mat)
    O.bodies.append(utils.disk((0, r + 0.2), r, z_dim=zd, material=mat))
    O.bodies.append(utils.wall(0, axis=1, sense=1, material=mat))
    O.engines = _engines(damping=0.3)
    O.dt = 1e-5
    O.run(200000, True)
    b = O.bodies[0]
    m = rho * math.pi * r ** 2 * zd
    assert b.state.mass == pytest.approx(m, rel=1e-14)
    overlap = r - b.state.pos[1]
    assert overlap == pytest.approx(m * G / kn, rel=1e-3)
    assert b.state.pos[0] == 0.0
    assert b.state.vel.norm() < 1e-4
    assert O.interactions.countReal() == 1
    i = next(iter(O.interactions))
    assert i.geom.penetrationDepth == pytest.approx(m * G / kn, rel=1e-3)
    assert isinstance(i.geom.normal, Vector2)
    assert tuple(i.geom.normal) == pytest.approx((0, 1), abs=1e-12)
    assert i.phys.normalForce.norm() == pytest.approx(m * G, rel=1e-3)


def test_disks_head_on_elastic_collision_exchange_velocities():
    mat = RolFrictMat(Kn=1e6, Ks=1e6, frictionAngle=0, density=1000)
    O.materials.append(mat)
    O.bodies.append([utils.disk((0, 0), 0.5, material=mat), utils.disk((1.5, 0), 0.5, material=mat)])
    O.bodies[0].state.vel = (1.0, 0)
    O.engines = _engines(damping=0.0, gravity=(0, 0))
    O.dt = 1e-5
    ke0 = utils.kineticEnergy()
    O.run(200000, True)  # 2 s: contact at 0.5 s, lasts pi*sqrt(m/(2kn)) ~ 2 ms
    v0, v1 = O.bodies[0].state.vel, O.bodies[1].state.vel
    assert O.interactions.countReal() == 0
    assert abs(v0[0]) < 1e-3
    assert v1[0] == pytest.approx(1.0, abs=1e-3)
    assert abs(v0[1]) < 1e-12 and abs(v1[1]) < 1e-12
    assert O.bodies[0].state.angVel == 0.0 and O.bodies[1].state.angVel == 0.0
    assert utils.kineticEnergy() == pytest.approx(ke0, rel=1e-3)
    # momentum conserved exactly (pairwise equal and opposite forces)
    m = O.bodies[0].state.mass
    assert m * (v0[0] + v1[0]) == pytest.approx(m * 1.0, rel=1e-12)


def test_disk_disk_static_contact_force():
    mat = RolFrictMat(Kn=1e7, Ks=1e7, frictionAngle=0, density=1000)
    O.materials.append(mat)
    O.bodies.append([utils.disk((0, 0), 0.5, fixed=True, material=mat), utils.disk((0, 1.0), 0.5, material=mat)])
    O.engines = _engines(damping=0.4)
    O.dt = 1e-4
    O.run(30000, True)
    m = O.bodies[1].state.mass
    i = O.interactions[0, 1]
    assert i.geom.penetrationDepth == pytest.approx(m * G / 1e7, rel=1e-3)
    assert O.forces.f(1)[1] == pytest.approx(m * G, rel=1e-3)
    assert O.bodies[0].state.pos == Vector2(0, 0)


def test_2d_free_fall_and_bulk_arrays():
    O.bodies.append([disk((0, 0), 0.5), disk((3, 1), 0.25)])
    O.bodies[1].state.angVel = 2.0
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0, -10))]  # noqa: F405
    O.dt = 1e-3
    O.run(100, True)
    P = O.bodies.positions()
    assert P.shape == (2, 2)
    np.testing.assert_allclose(P[:, 1], [-10 * 1e-6 * 5050, 1 - 10 * 1e-6 * 5050], rtol=1e-12)
    assert O.bodies.velocities().shape == (2, 2)
    W = O.bodies.angularVelocities()
    assert W.shape == (2, 1) and W[1, 0] == 2.0
    assert O.bodies[1].state.ori == pytest.approx(2.0 * 0.1, rel=1e-12)
    assert O.forces.forceArray().shape == (2, 2)
    with pytest.raises(ValueError):
        O.bodies.setPositions(np.zeros((2, 3)))


def test_2d_blocked_dofs_and_torque():
    O.bodies.append(disk((0, 0), 0.5))
    st = O.bodies[0].state
    st.blockedDOFs = "y"
    O.forces.addT(0, 1.5, permanent=True)
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0, -10))]  # noqa: F405
    O.dt = 1e-2
    O.run(10, True)
    assert st.vel == Vector2(0, 0)
    assert st.angVel == pytest.approx(1.5 / st.inertia * 0.1, rel=1e-12)
    with pytest.raises(ValueError):
        st.blockedDOFs = "z"


def test_scenes_are_independent():
    O.bodies.append(disk((0, 0), 1))
    sudodem.O.bodies.append(sudodem.sphere((0, 0, 0), 1))
    sudodem.O.bodies.append(sudodem.sphere((5, 0, 0), 1))
    assert len(O.bodies) == 1 and len(sudodem.O.bodies) == 2
    O.reset()
    assert len(sudodem.O.bodies) == 2
