"""``FlexCompressionEngine`` as a SudoDEM script drives it: a cylinder of spheres between two
``utils.wall`` plates inside a ``CylindricalWall`` membrane, consolidated (the run stops when the
goals are met), then sheared drained at a strain rate to ``target_strain``; the record file, the
read-only values, ``getStress``/``getBoxVolume``/``getParticleVolume``, ``fix_wall``, the defaults
and bad settings."""
import math

import pytest

from sudodem import (O, utils, RolFrictMat, FlexCompressionEngine, FEMdriver, ForceResetter, InsertionSortCollider,
                     InteractionLoop, NewtonIntegrator, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Bo1_TriElement_Aabb,
                     Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ig2_TriElement_Sphere_ScGeom,
                     Ip2_RolFrictMat_RolFrictMat_RolFrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, Sphere)
from sudodem._fem_utils import CylindricalWall

R, RS = 0.04, 0.006
D = 2 * RS * 1.02
H = 2 * RS + 5 * D + 2e-4


def build(tmp_path, **kw):
    mem = RolFrictMat(Kn=2e4, Ks=1e4, frictionAngle=0.0, density=2e5, label='mem')
    sand = RolFrictMat(Kn=2e4, Ks=1e4, frictionAngle=0.3, density=2600.0, label='sand')
    plate = RolFrictMat(Kn=2e4, Ks=1e4, frictionAngle=0.0, density=2600.0, label='plate')
    for m in (mem, sand, plate):
        O.materials.append(m)
    O.bodies.append(utils.wall(0.0, axis=2, sense=1, material=plate))
    O.bodies.append(utils.wall(H, axis=2, sense=-1, material=plate))
    O.bodies.append(CylindricalWall((0, 0, 0), R, H, 20, mem))
    k = int((R - RS) / D)
    for iz in range(6):
        for ix in range(-k, k + 1):
            for iy in range(-k, k + 1):
                x, y = ix * D + 1e-4 * iy, iy * D - 1e-4 * ix
                if math.hypot(x, y) < R - RS - 0.002:
                    O.bodies.append(utils.sphere((x, y, RS + iz * D), RS * (0.95 + 0.01 * ((ix + iy + iz) % 5)),
                                                 material=sand))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_TriElement_Aabb()], verletDist=-0.3),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(), Ig2_TriElement_Sphere_ScGeom()],
                        [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        FlexCompressionEngine(isFlexible=True, goalr=2e4, goalz=2e4, max_vel=0.5, unbf_tol=0.01, echo_interval=0,
                              savedata_interval=100, file=str(tmp_path / "rec.txt"), label='triax', **kw),
        FEMdriver(young=1e6, nu=0.3, thickness=1e-4, damping=0.3),
        NewtonIntegrator(damping=0.3),
    ]
    O.dt = 2e-5


def test_defaults_are_sudodems():
    e = FlexCompressionEngine()
    assert (e.goalr, e.goalz, e.isFlexible, e.z_servo, e.gain_alpha, e.max_vel) == (0, 0, False, True, 0.5, 1)
    assert (e.f_threshold, e.unbf_tol, e.iterate_num_max, e.target_strain) == (0.05, 0.5, 100, 0.15)
    assert (e.ramp_interval, e.ramp_chunks, e.echo_interval, e.savedata_interval, e.file) == (10000, 400, 10, 12,
                                                                                              "recordData")
    assert e.bottom_wall_activated and e.top_wall_activated and e.Confining
    # the rigid-cylinder settings are accepted (no effect with the membrane)
    FlexCompressionEngine(wall_radius=5.0, keepRigid=True, stressMask=7, wall_fix=True)


def test_consolidate_then_shear_drained(tmp_path):
    build(tmp_path)
    n = sum(1 for b in O.bodies if isinstance(b.shape, Sphere))
    O.run(40000, True)
    s = triax.getStress()  # noqa: F821 (label)
    assert O.iter < 40000 and O.iter % 100 == 1, "stopped right after a check"
    assert s[0] == pytest.approx(2e4, rel=0.05) and s[1] == s[0] and s[2] == pytest.approx(2e4, rel=0.05)
    assert triax.UnbalancedForce <= 0.01  # noqa: F821
    V = triax.getBoxVolume()  # noqa: F821
    vs = triax.getParticleVolume()  # noqa: F821
    assert vs == pytest.approx(sum(4 / 3 * math.pi * b.shape.radius ** 3 for b in O.bodies
                                   if isinstance(b.shape, Sphere)), rel=1e-12)
    assert 0 < vs < V < math.pi * R * R * H
    # (measured at the engine's step, before the plates' last move by v dt)
    gap = O.bodies[1].state.pos[2] - O.bodies[0].state.pos[2]
    dv = O.bodies[1].state.vel[2] - O.bodies[0].state.vel[2]
    assert triax.height == pytest.approx(gap - dv * O.dt, rel=1e-12)  # noqa: F821
    assert triax.radius == pytest.approx(math.sqrt(V / (math.pi * triax.height)), rel=1e-12)  # noqa: F821
    rows = [list(map(float, l.split())) for l in open(tmp_path / "rec.txt") if not l.startswith("#")]
    assert open(tmp_path / "rec.txt").readline().split()[1:] == \
        ["iter", "time", "ez", "er", "ev", "sr", "sz", "p", "q", "e", "Z", "unbalanced"]
    last = rows[-1]
    assert last[0] == O.iter - 1 and last[5] == pytest.approx(s[0], rel=1e-9)
    assert last[9] == pytest.approx(V / vs - 1, rel=1e-6)
    # hold the plates: nothing moves them
    triax.fix_wall()  # noqa: F821
    z = O.bodies[1].state.pos[2]
    O.run(50, True)
    assert O.bodies[1].state.pos[2] == z
    triax.free_wall()  # noqa: F821
    # drained shear at 0.5/s to 4 %
    triax.z_servo = False  # noqa: F821
    triax.goalz = 0.5  # noqa: F821
    triax.ramp_interval, triax.ramp_chunks, triax.target_strain = 1000, 10, 0.04  # noqa: F821
    O.run(100000, True)
    ez, er, ev = triax.strain  # noqa: F821
    s = triax.getStress()  # noqa: F821
    assert 0.04 <= ez < 0.0401
    assert s[0] == pytest.approx(2e4, rel=0.05) and s[2] > 1.2 * s[0]
    assert ev == pytest.approx(1 - (1 - ez) * (1 - er) ** 2, abs=2e-3)  # V ∝ h r²
    assert n == sum(1 for b in O.bodies if isinstance(b.shape, Sphere)
                    and O.bodies[0].state.pos[2] < b.state.pos[2] < O.bodies[1].state.pos[2])


def test_bad_settings_are_named(tmp_path):
    with pytest.raises(ValueError, match="goalr"):
        FlexCompressionEngine(goalr=-1)
    with pytest.raises(ValueError, match="gain_alpha"):
        FlexCompressionEngine(gain_alpha=2)
    with pytest.raises(ValueError, match="updateFrictionAngle"):
        FlexCompressionEngine(updateFrictionAngle=True)
    build(tmp_path)
    triax.isFlexible = False  # noqa: F821
    with pytest.raises(ValueError, match="isFlexible = False"):
        O.run(1, True)
    triax.isFlexible = True  # noqa: F821
    triax.z_servo, triax.goalz = False, 0.0  # noqa: F821
    with pytest.raises(ValueError, match="strain rate"):
        O.run(1, True)
