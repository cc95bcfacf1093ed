"""utils.getStress / fabricTensor / avgNumInteractions / getMeanCN / porosity on a simple-cubic
lattice squeezed between six walls (closed forms: see tests/measure.rs); then the normal/shear
split of the stress, per-body stresses, sumForces/sumTorques/forcesOnPlane, momenta, psd,
growParticles, O.interactions.toArrays, aabbWalls, voidRatio and the 2D utils, each against a
hand-computed value."""
import math

import pytest

from sudodem import *  # noqa: F401,F403
from sudodem import utils
import numpy as np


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


# ------------------------------------------------------------------ normal / shear stress

def _sliding_pair(steps=200, ks=2e4, v=1e-3, dt=1e-5, r=0.01, delta=1e-5, lid=False):
    """Sphere 0 fixed, sphere 1 resting on it (overlap delta) and sliding along x at v (its
    translations blocked): after `steps` steps the shear spring holds about ks v t. `lid`: a wall
    pressing on sphere 1 from above (overlap delta)."""
    O.reset()
    m = O.materials.append(RolFrictMat(Kn=1e5, Ks=ks, frictionAngle=0.5, density=1000))
    O.bodies.append(utils.sphere((0, 0, 0), r, fixed=True, material=m))
    O.bodies.append(utils.sphere((0, 0, 2 * r - delta), r, material=m))
    if lid:
        O.bodies.append(utils.wall(3 * r - 2 * delta, axis=2, sense=-1, material=m))
    st = O.bodies[1].state
    st.blockedDOFs = "xyzXYZ"
    st.vel = (v, 0, 0)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], [RollingResistanceLaw()]),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = dt
    O.run(steps, True)
    return ks * v * steps * dt * (2 * r - delta)


def test_normal_and_shear_stress_add_up_to_getStress_and_the_shear_part_vanishes_on_the_lattice():
    n, r, delta, L = _lattice()
    s = utils.getStress(L ** 3)
    sn, st = utils.normalShearStressTensors(volume=L ** 3)
    expect = -1e5 * delta * n ** 3 * (2 * r - delta) / L ** 3
    for a in range(3):
        assert sn[a, a] == pytest.approx(expect, rel=1e-9)
        for b in range(3):
            assert sn[a, b] + st[a, b] == pytest.approx(s[a, b], rel=1e-13, abs=1e-13 * abs(expect))
            assert abs(st[a, b]) < 1e-12 * abs(expect)          # frictionless, axis-aligned: no shear part
    # compressionPositive flips both signs; the default volume is getStress's (the particles' box).
    snp, _ = utils.normalShearStressTensors(compressionPositive=True, volume=L ** 3)
    assert snp[1, 1] == pytest.approx(-sn[1, 1], rel=1e-15)
    assert utils.normalShearStressTensors()[0][2, 2] == pytest.approx(utils.getStress()[2, 2], rel=1e-13)
    # Strong/weak split of sigma_N: every contact carries 1 N (kn delta).
    strong, weak, st2 = utils.normalShearStressTensors(splitNormalTensor=True, thresholdForce=2.0, volume=L ** 3)
    assert weak[0, 0] == pytest.approx(sn[0, 0], rel=1e-15) and strong[0, 0] == 0.0 and st2[0, 0] == st[0, 0]
    strong, weak, _ = utils.normalShearStressTensors(splitNormalTensor=True, thresholdForce=0.5, volume=L ** 3)
    assert strong[2, 2] == pytest.approx(sn[2, 2], rel=1e-15) and weak[2, 2] == 0.0


def test_a_sliding_contact_has_the_shear_stress_of_its_spring():
    expect = _sliding_pair()
    s = utils.getStress(1.0)
    sn, st = utils.normalShearStressTensors(volume=1.0)
    # Shear force -ks v t along x on the upper sphere, branch d along z: sigma_T,xz = ks v t d.
    assert st[0, 2] == pytest.approx(expect, rel=0.01)
    for a in range(3):
        for b in range(3):
            assert sn[a, b] + st[a, b] == pytest.approx(s[a, b], rel=1e-13, abs=1e-15)
    assert sn[2, 2] < 0 and abs(st[2, 2]) < 1e-3 * abs(sn[2, 2])
    # Not symmetric (sigma_xz >> sigma_zx): the body stresses keep getStress's index order.
    assert abs(s[0, 2]) > 100 * abs(s[2, 0])
    bs = utils.bodyStressTensors()
    vs = 4 / 3 * math.pi * 0.01 ** 3
    for a in range(3):
        for b in range(3):
            assert vs * (bs[0][a, b] + bs[1][a, b]) == pytest.approx(s[a, b], rel=1e-12, abs=1e-18)


# ------------------------------------------------------------------ body stresses

def test_body_stresses_sum_to_the_love_weber_stress_and_match_the_closed_form():
    n, r, delta, L = _lattice()
    bs = utils.bodyStressTensors()
    assert len(bs) == len(O.bodies) == 6 + n ** 3
    s = utils.getStress(L ** 3)
    vs = 4 / 3 * math.pi * r ** 3
    for a in range(3):
        for b in range(3):
            total = sum(vs * t[a, b] for t in bs[6:]) / L ** 3
            assert total == pytest.approx(s[a, b], rel=1e-12, abs=1e-12 * abs(s[0, 0]))
    assert all(t[a, b] == 0.0 for t in bs[:6] for a in range(3) for b in range(3))   # walls
    # Each sphere: two contacts per axis of kn delta, at r - delta/2 from its centre.
    expect = -2 * 1e5 * delta * (r - delta / 2) / vs
    for t in bs[6:]:
        assert [t[a, a] for a in range(3)] == pytest.approx([expect] * 3, rel=1e-9)


# ------------------------------------------------------------------ resultants

def test_sum_forces_and_torques_on_walls_and_forces_across_planes():
    n, r, delta, L = _lattice()
    sp = 2 * r - delta
    top = 5                                   # walls: min x, max x, min y, max y, min z, max z
    f = utils.sumForces([top], (0, 0, 1))
    assert f == pytest.approx(n * n * 1e5 * delta, rel=1e-9)
    assert utils.sumForces([4], (0, 0, -2)) == pytest.approx(f, rel=1e-9)      # direction normalised
    assert abs(utils.sumForces([4, 5], (0, 0, 1))) < 1e-9
    # stress x area, up to the volume's edge factor 1 + delta/L
    assert -utils.getStress(L ** 3)[2, 2] * L ** 2 == pytest.approx(f, rel=2 * delta / L)
    # moment about the x axis through the origin: sum of y_c * kn delta
    m = utils.sumTorques([top], (1, 0, 0), (0, 0, 0))
    assert m == pytest.approx(1e5 * delta * n * sp * n * (n - 1) / 2, rel=1e-9)
    assert abs(utils.sumTorques([top], (2, 0, 0), (0, (n - 1) * sp / 2, 0))) < 1e-9 * m
    # across the plane between the first two layers: n^2 contacts pushing the upper side up
    fp = utils.forcesOnPlane((0, 0, 0.5 * sp), (0, 0, 1))
    assert tuple(fp) == pytest.approx((0, 0, n * n * 1e5 * delta), rel=1e-9, abs=1e-12)
    assert tuple(utils.forcesOnCoordPlane(0.5 * sp, 2)) == tuple(fp)
    assert tuple(utils.forcesOnPlane((0, 0.5 * sp, 0), (0, -1, 0))) == pytest.approx((0, -n * n * 1e5 * delta, 0),
                                                                                        rel=1e-9, abs=1e-12)
    with pytest.raises(ValueError, match="normal"):
        utils.forcesOnPlane((0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError, match=r"ids\[1\]"):
        utils.sumForces([top, 999], (0, 0, 1))
    with pytest.raises(ValueError, match="direction"):
        utils.sumForces([top], (0, 0, 0))
    with pytest.raises(ValueError, match="axis"):
        utils.sumTorques([top], (0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError, match="axis"):
        utils.forcesOnCoordPlane(0.0, 3)


def test_momentum_and_angular_momentum_of_a_moving_spinning_body():
    O.bodies.append(utils.sphere((1, 2, 3), 0.1))
    st = O.bodies[0].state
    st.mass = 2.0
    st.vel = (0.5, 0, -1)
    st.inertia = (1, 2, 3)
    st.ori = Quaternion((0, 0, 1), math.pi / 2)   # principal x along world y
    st.angVel = (1, 0, 0)                          # about the principal -y axis: I w = 2, back along world x
    assert tuple(utils.momentum()) == pytest.approx((1, 0, -2), abs=1e-15)
    # (1,2,3) x (1,0,-2) = (-4,5,-2), plus the spin (2,0,0)
    assert tuple(utils.angularMomentum()) == pytest.approx((-2, 5, -2), abs=1e-14)
    # about (1,1,1): (0,1,2) x (1,0,-2) = (-2,2,-1), plus the spin
    assert tuple(utils.angularMomentum((1, 1, 1))) == pytest.approx((0, 2, -1), abs=1e-14)


def test_momenta_are_conserved_in_a_free_collision():
    m = O.materials.append(RolFrictMat(Kn=1e4, Ks=5e3, frictionAngle=0.4, density=1000))
    O.bodies.append(utils.sphere((0, 0, 0), 0.01, material=m))
    O.bodies.append(utils.sphere((0.03, 0.008, 0.002), 0.012, material=m))
    O.bodies[0].state.vel, O.bodies[0].state.angVel = (0.2, 0.01, 0), (0, 3, -5)
    O.bodies[1].state.vel, O.bodies[1].state.angVel = (-0.3, 0, 0.02), (10, 0, 2)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                                 [RollingResistanceLaw()]),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-5
    o = (0.1, -0.2, 0.3)
    p0, l0 = utils.momentum(), utils.angularMomentum(o)
    touched = False
    for _ in range(40):
        O.run(100, True)
        touched |= O.interactions.countReal() > 0
        assert (utils.momentum() - p0).norm() <= 1e-12 * p0.norm()
        assert (utils.angularMomentum(o) - l0).norm() <= 1e-12 * l0.norm()
    assert touched and O.interactions.countReal() == 0
    assert (O.bodies[0].state.vel - Vector3(0.2, 0.01, 0)).norm() > 0.1          # they did collide


# ------------------------------------------------------------------ psd

def test_psd_of_a_three_size_mixture():
    m = O.materials.append(FrictMat(density=2000))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=m))       # walls do not count
    x = 0
    for d, count in ((1.0, 4), (2.0, 2), (3.0, 1)):
        for _ in range(count):
            O.bodies.append(utils.sphere((x, 0, 10), d / 2, material=m))
            x += 5
    sizes, proc, cum = utils.psd(bins=4)
    assert sizes == [1.0, 1.5, 2.0, 2.5, 3.0]
    # mass fractions: 4*1, 2*8, 1*27 of 47
    assert proc == pytest.approx([0, 4 / 47, 0, 16 / 47, 27 / 47], abs=1e-15)
    assert cum == pytest.approx([0, 4 / 47, 4 / 47, 20 / 47, 1], abs=1e-15)
    sizes, proc, cum = utils.psd(bins=2, mass=False)
    assert (sizes, proc) == ([1.0, 2.0, 3.0], pytest.approx([0, 4 / 7, 3 / 7], abs=1e-15))
    O.bodies[len(O.bodies) - 1].mask = 2
    assert utils.psd(bins=1, mass=False, mask=2) == ([3.0, 3.0], [0.0, 1.0], [0.0, 1.0])
    assert utils.psd(mask=4) == ([], [], [])
    with pytest.raises(ValueError, match="bins"):
        utils.psd(bins=0)


# ------------------------------------------------------------------ growing

def test_grow_particles_doubles_radius_mass_8_inertia_32_and_the_collider_sees_it():
    m = O.materials.append(RolFrictMat(Kn=1e5, Ks=1e5, frictionAngle=0.5, density=1000))
    O.bodies.append(utils.sphere((0, 0, 0), 0.01, material=m))
    O.bodies.append(utils.sphere((0.03, 0, 0), 0.01, material=m))
    O.bodies.append(utils.sphere((1, 0, 0), 0.01, fixed=True, material=m))
    O.bodies.append(utils.wall(-1, axis=2, sense=1, material=m))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], [RollingResistanceLaw()]),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-6
    O.step()
    assert O.interactions.countReal() == 0
    m0, i0 = O.bodies[0].state.mass, O.bodies[0].state.inertia[0]
    assert utils.growParticles(2.0) == 2                                  # the fixed one and the wall stay
    b = O.bodies[0]
    assert b.shape.radius == 0.02 and O.bodies[2].shape.radius == 0.01
    assert b.state.mass == pytest.approx(8 * m0, rel=1e-14)
    assert b.state.inertia[0] == pytest.approx(32 * i0, rel=1e-14)
    O.step()                                                              # now they overlap by 0.01
    assert O.interactions.countReal() == 1
    assert O.interactions[0, 1].geom.penetrationDepth == pytest.approx(0.01, rel=1e-3)
    utils.growParticles(0.5, updateMass=False, dynamicOnly=False)
    assert O.bodies[2].shape.radius == 0.005 and b.state.mass == pytest.approx(8 * m0, rel=1e-14)
    utils.growParticle(1, 3.0)
    assert O.bodies[1].shape.radius == pytest.approx(0.03, rel=1e-15)
    # The body's own density: shrunk without its mass (8 m0 in a sphere of radius 0.01), it now
    # weighs 8 times its material's density; grown by 3, 27 times that.
    assert O.bodies[1].state.mass == pytest.approx(8 * 27 * m0, rel=1e-14)
    with pytest.raises(ValueError, match="multiplier"):
        utils.growParticles(-1.0)
    with pytest.raises(ValueError, match="multiplier"):
        utils.growParticle(0, 0.0)
    with pytest.raises(ValueError, match="bodyID"):
        utils.growParticle(99, 2.0)
    with pytest.raises(ValueError, match="bodyID"):
        utils.growParticle(-1, 2.0)
    with pytest.raises(ValueError, match="Wall cannot be scaled"):
        utils.growParticle(3, 2.0)
    with pytest.raises(TypeError, match="multiplier"):
        utils.growParticles("big")


def test_grow_non_spherical_particles():
    mat = PolySuperellipsoidMat(density=2000)
    O.materials.append(mat)
    p = NewPolySuperellipsoid([0.6, 1.3], [0.03, 0.01, 0.02, 0.015, 0.025, 0.005], mat, True, False)
    p.state.pos = (0, 0, 0)
    O.bodies.append(p)
    g = GJKCuboid([0.01, 0.02, 0.03], 0.002, GJKParticleMat(density=2000))
    g.state.pos = (1, 0, 0)
    O.bodies.append(g)
    before = [(b.state.mass, tuple(b.state.inertia), tuple(b.state.pos), b.shape.getVolume()) for b in O.bodies]
    utils.growParticles(1.5)
    for b, (m, i, x, v) in zip(O.bodies, before):
        assert b.state.mass == pytest.approx(m * 1.5 ** 3, rel=1e-12)
        assert tuple(b.state.inertia) == pytest.approx([c * 1.5 ** 5 for c in i], rel=1e-10)
        assert tuple(b.state.pos) == pytest.approx(x, abs=1e-15)
        assert b.shape.getVolume() == pytest.approx(v * 1.5 ** 3, rel=1e-12)
    assert O.bodies[0].shape.rxyz == pytest.approx([0.045, 0.015, 0.03, 0.0225, 0.0375, 0.0075], rel=1e-15)
    assert O.bodies[1].shape.m_margin == pytest.approx(0.003, rel=1e-15)
    assert tuple(O.bodies[1].shape.extent) == pytest.approx((0.015, 0.03, 0.045), rel=1e-15)


# ------------------------------------------------------------------ contact arrays, walls, void ratio

def test_to_arrays_matches_iterating_the_interactions():
    _sliding_pair(steps=50, lid=True)
    a = O.interactions.toArrays()
    assert set(a) == {"id1", "id2", "contactPoint", "normal", "penetrationDepth", "normalForce", "shearForce",
                      "force", "branch"}
    inters = list(O.interactions)
    assert len(a["id1"]) == len(inters) == O.interactions.countReal() == 2   # the pair and the lid
    assert a["id1"].dtype == np.int64 and a["normal"].shape == (len(inters), 3)
    for k, i in enumerate(inters):
        assert (a["id1"][k], a["id2"][k]) == (i.id1, i.id2)
        assert tuple(a["normal"][k]) == tuple(i.geom.normal)
        assert tuple(a["contactPoint"][k]) == tuple(i.geom.contactPoint)
        assert a["penetrationDepth"][k] == i.geom.penetrationDepth
        assert tuple(a["normalForce"][k]) == tuple(i.phys.normalForce)
        assert tuple(a["shearForce"][k]) == tuple(i.phys.shearForce)
        f = i.phys.normalForce + i.phys.normalViscous + i.phys.shearForce + i.phys.shearViscous
        assert tuple(a["force"][k]) == pytest.approx(tuple(f), rel=1e-15, abs=1e-18)
        x1, x2 = O.bodies[i.id1].state.pos, O.bodies[i.id2].state.pos
        assert tuple(a["branch"][k]) == tuple(x2 - x1)
    assert np.linalg.norm(a["shearForce"], axis=1).max() > 0          # the sliding contact
    O.interactions.clear()
    e = O.interactions.toArrays()
    assert e["id1"].shape == (0,) and e["branch"].shape == (0, 3)


def test_aabb_walls_wrap_the_particles():
    O.bodies.append(utils.sphere((0, 0, 0), 0.1))
    O.bodies.append(utils.sphere((1, 2, 3), 0.2))
    walls = utils.aabbWalls()
    assert len(walls) == 6
    lo, hi = (-0.1, -0.1, -0.1), (1.2, 2.2, 3.2)
    for k, w in enumerate(walls):
        axis, side = divmod(k, 2)
        assert (w.shape.axis, w.shape.sense) == (axis, 1 if side == 0 else -1)
        assert w.state.pos[axis] == pytest.approx((lo if side == 0 else hi)[axis], abs=1e-15)
    ids = O.bodies.append(utils.aabbWalls(((-1, -1, -1), (1, 1, 1)), thickness=0.1, color=(1, 0, 0)))
    assert [O.bodies[i].state.pos[k // 2] for k, i in enumerate(ids)] == [-1, 1, -1, 1, -1, 1]
    with pytest.raises(ValueError, match="thickness"):
        utils.aabbWalls(thickness=-1)
    with pytest.raises(ValueError, match="extrema"):
        utils.aabbWalls(((0, 0, 0), (0, 1, 1)))
    O.reset()
    with pytest.raises(ValueError, match="extrema"):
        utils.aabbWalls()


def test_void_ratio_is_porosity_over_solidity():
    n, r, delta, L = _lattice()
    p = utils.porosity(L ** 3)
    assert utils.voidRatio(L ** 3) == pytest.approx(p / (1 - p), rel=1e-13)
    vp = n ** 3 * 4 / 3 * math.pi * r ** 3
    assert utils.voidRatio(L ** 3) == pytest.approx((L ** 3 - vp) / vp, rel=1e-13)
    O.reset()
    assert math.isnan(utils.voidRatio())


# ------------------------------------------------------------------ 2D

def test_2d_stress_void_ratio_volume_and_contact_fabric_of_a_square_lattice():
    from sudodem import dim2
    from sudodem.dim2 import utils as u2
    O2 = dim2.O
    n, r, delta, z = 3, 0.01, 1e-5, 0.5
    m = O2.materials.append(dim2.RolFrictMat(Kn=1e5, Ks=1e5, frictionAngle=0.5, density=1000))
    sp = 2 * r - delta
    L = (n - 1) * sp + 2 * (r - delta)
    for axis in range(2):
        O2.bodies.append(u2.wall(-(r - delta), axis=axis, sense=1, material=m))
        O2.bodies.append(u2.wall(L - (r - delta), axis=axis, sense=-1, material=m))
    for i in range(n):
        for j in range(n):
            O2.bodies.append(u2.disk((i * sp, j * sp), r, z_dim=z, material=m))
    O2.engines = [dim2.ForceResetter(), dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb(), dim2.Bo1_Wall_Aabb()]),
                  dim2.InteractionLoop([dim2.Ig2_Disk_Disk_ScGeom(), dim2.Ig2_Wall_Disk_ScGeom()],
                                       [dim2.Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], [dim2.RollingResistanceLaw()]),
                  dim2.NewtonIntegrator(damping=0.0, gravity=(0, 0))]
    O2.dt = 1e-7
    O2.step()
    assert O2.interactions.countReal() == 2 * n * (n - 1) + 4 * n
    # Sum of f l per axis: kn delta n^2 sp (as in 3D), over the area L^2 and the thickness z.
    s = u2.getStress2D(z_dim=z, area=L * L)
    expect = -1e5 * delta * n * n * sp / (L * L * z)
    assert (s[0, 0], s[1, 1]) == pytest.approx((expect, expect), rel=1e-9)
    assert abs(s[0, 1]) < 1e-9 * abs(expect)
    assert u2.getStress2D()[0, 0] == pytest.approx(expect * z * (L / (L + 2 * delta)) ** 2, rel=1e-9)
    ap = n * n * math.pi * r * r
    assert u2.getParticleVolume2D() == pytest.approx(ap, rel=1e-14)
    assert u2.getVoidRatio2D(L * L) == pytest.approx((L * L - ap) / ap, rel=1e-13)
    assert u2.getVoidRatio2D() == pytest.approx((1 - ap) / ap, rel=1e-13)      # SudoDEM2D's default cellArea=1
    f = u2.getFabricTensorCN2D()
    assert (f[0, 0], f[1, 1], f[0, 1]) == pytest.approx((0.5, 0.5, 0.0), abs=1e-12)
    assert u2.getFabricTensorPO2D() == Matrix2()  # disks have no long axis
    with pytest.raises(ValueError, match="z_dim"):
        u2.getStress2D(z_dim=0)
