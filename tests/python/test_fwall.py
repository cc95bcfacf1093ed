"""Finite 2D walls (SudoDEM2D's ``utils.fwall``): geometry of the view, a disk resting on one and
rolling off its end, and a flat superellipse block sliding down an inclined one with
a = g (sin θ − μ cos θ)."""
import math

import pytest

from sudodem import dim2
from sudodem import _superellipse_utils as se

O = dim2.O


def _engines(damping=0.0):
    return [dim2.ForceResetter(),
            dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb(), dim2.Bo1_Superellipse_Aabb(), dim2.Bo1_Fwall_Aabb()]),
            dim2.InteractionLoop([dim2.Ig2_Fwall_Disk_ScGeom(), dim2.Ig2_Fwall_Superellipse_SuperellipseGeom(),
                                  dim2.Ig2_Disk_Disk_ScGeom(), dim2.Ig2_Superellipse_Superellipse_SuperellipseGeom()],
                                 [dim2.Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys(),
                                  dim2.Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [dim2.SuperellipseLaw()]),
            dim2.NewtonIntegrator(damping=damping, gravity=(0, -9.81))]


def test_fwall_view_and_bad_input():
    O.reset()
    w = dim2.utils.fwall((0, 0), (2, 1))
    assert list(w.shape.vertex1) == [0, 0] and list(w.shape.vertex2) == [2, 1]
    n = w.shape.normal
    assert n[0] == pytest.approx(-1 / math.sqrt(5)) and n[1] == pytest.approx(2 / math.sqrt(5))
    assert list(w.state.pos) == [1, 0.5] and not w.dynamic
    with pytest.raises(ValueError, match="vertex2.*must differ from vertex1"):
        dim2.utils.fwall((1, 1), (1, 1))
    with pytest.raises(ValueError, match="vertex1.*must be finite"):
        dim2.utils.fwall((float("nan"), 0), (1, 1))


def test_disk_rests_on_a_finite_wall_and_falls_past_its_end():
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(Kn=1e6, Ks=5e5, frictionAngle=0.3, density=1000, betan=0.5, label="m"))
    O.bodies.append(dim2.utils.fwall((-1, 0), (1, 0), material=m))
    r = 0.1
    a = O.bodies.append(dim2.disk((0.3, r), r, material=m))        # above the segment: rests
    b = O.bodies.append(dim2.disk((1.5, r), r, material=m))        # beyond its end: falls
    O.engines = _engines(damping=0.3)
    O.dt = 1e-4
    O.run(20000, True)
    mass = O.bodies[a].state.mass
    assert O.bodies[a].state.pos[1] == pytest.approx(r - mass * 9.81 / 1e6, abs=1e-6)
    assert O.bodies[b].state.pos[1] < -1.0
    # the same from below the wall: the segment is two-sided
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(Kn=1e6, Ks=5e5, frictionAngle=0.3, density=1000, label="m"))
    O.bodies.append(dim2.utils.fwall((-1, 0), (1, 0), material=m))
    c = O.bodies.append(dim2.disk((0.0, -r * 0.99), r, material=m))
    O.engines = _engines()
    O.dt = 1e-5
    O.step()
    i = O.interactions.withBody(c)[0]
    assert list(i.geom.normal) == pytest.approx([0, -1]) and i.geom.penetrationDepth == pytest.approx(0.01 * r)


@pytest.mark.parametrize("mu", [0.0, 0.2])
def test_block_slides_down_an_inclined_finite_wall(mu):
    """A disk that cannot rotate (blockedDOFs 'Z': a sliding block) on a wall inclined by θ:
    a = g (sin θ − μ cos θ); then a flat superellipse, frictionless, slides at g sin θ."""
    th = math.radians(20)
    t = (math.cos(th), -math.sin(th))
    nrm = (math.sin(th), math.cos(th))
    expected = 9.81 * (math.sin(th) - mu * math.cos(th))
    for kind in ("disk", "superellipse"):
        if kind == "superellipse" and mu > 0:
            continue  # a flat side touches at one point: friction makes it rock (see README)
        O.reset()
        m = O.materials.append(dim2.SuperellipseMat(Kn=1e7, Ks=1e7, frictionAngle=math.atan(mu), density=1000,
                                                    betan=0.5, label="m"))
        O.bodies.append(dim2.utils.fwall((0, 0), (10 * math.cos(th), -10 * math.sin(th)), material=m))
        if kind == "disk":
            r = 0.1
            b = dim2.disk((0, 0), r, material=m)
            b.state.blockedDOFs = "Z"
        else:
            r = 0.1
            b = se.NewSuperellipse_rot(0.2, r, 0.3, m, -th)
        s0 = 0.5
        b.state.pos = (s0 * t[0] + (r - 1e-4) * nrm[0], s0 * t[1] + (r - 1e-4) * nrm[1])
        i = O.bodies.append(b)
        O.engines = _engines()
        O.dt = 2e-5
        O.run(5000, True)  # 0.1 s: the normal overlap settles
        p0, t0 = O.bodies[i].state.pos, O.time
        v0 = O.bodies[i].state.vel[0] * t[0] + O.bodies[i].state.vel[1] * t[1]
        O.run(25000, True)  # 0.5 s of sliding
        p1, t1 = O.bodies[i].state.pos, O.time
        d = (p1[0] - p0[0]) * t[0] + (p1[1] - p0[1]) * t[1]
        dt = t1 - t0
        a = 2 * (d - v0 * dt) / dt ** 2
        assert a == pytest.approx(expected, rel=0.01), (kind, a, expected)
        if kind == "superellipse":
            assert abs(O.bodies[i].state.ori + th) < 0.05  # slides flat (rocks a little on its one contact point)


def test_checkpoint_of_a_2d_superellipse_scene_restores_the_run(tmp_path):
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(Kn=1e6, Ks=5e5, frictionAngle=0.5, density=2000, betan=0.3, label="m"))
    O.bodies.append(dim2.utils.fwall((-1, 0), (1, -0.2), material=m))
    for k in range(4):
        b = se.NewPolySuperellipse_rot(0.6, [0.05, 0.03, 0.03, 0.02], m, -0.0997)  # along the slope
        x = -0.5 + 0.3 * k
        b.state.pos = (x, -0.1 * (x + 1) + 0.03)  # the lowest point about 6 mm above the wall
        O.bodies.append(b)
    O.engines = _engines(damping=0.1)
    O.dt = 2e-5
    O.run(3000, True)
    f = str(tmp_path / "se.sudodem")
    O.save(f)
    O.run(2000, True)
    ref = [(tuple(b.state.pos), b.state.ori, b.state.angVel) for b in O.bodies]
    assert O.interactions.countReal() >= 1
    O.load(f)
    O.run(2000, True)
    assert [(tuple(b.state.pos), b.state.ori, b.state.angVel) for b in O.bodies] == ref
    assert type(O.bodies[0].shape).__name__ == "Fwall" and type(O.bodies[1].shape).__name__ == "Superellipse"
