"""Clumps from Python (``O.bodies.appendClumped``, ``O.bodies.clump``): the union's mass against
the closed-form lens of two equal spheres, the exact sum for separate members of mixed shapes, a
rod of three spheres dropped on a floor coming to rest on all three, a 2D clump of disks, the
coordination number with ``considerClumps``, VTK output, erasing, and bad input."""
import math

import pytest

import sudodem
from sudodem import O, utils
from sudodem import dim2


def _engines(gravity=(0, 0, -9.81), damping=0.3):
    return [sudodem.ForceResetter(),
            sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb(), sudodem.Bo1_Wall_Aabb(),
                                           sudodem.Bo1_Superquadrics_Aabb(), sudodem.Bo1_GJKParticle_Aabb()]),
            sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom(), sudodem.Ig2_Wall_Sphere_ScGeom()],
                                    [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                    [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
            sudodem.NewtonIntegrator(damping=damping, gravity=gravity)]


def test_two_overlapping_spheres_weigh_their_union():
    O.reset()
    r, d, rho = 0.01, 0.012, 2000.0
    mat = O.materials.append(sudodem.FrictMat(young=1e7, density=rho))
    cid, ids = O.bodies.appendClumped([utils.sphere((0, 0, 0), r, material=mat),
                                       utils.sphere((d, 0, 0), r, material=mat)], discretization=200)
    assert ids == [0, 1] and cid == 2
    c = O.bodies[cid]
    assert c.isClump and not c.isClumpMember and c.clumpId == cid and not c.isStandalone
    assert list(c.shape.members) == ids and isinstance(c.shape, sudodem.Clump)
    for i in ids:
        assert O.bodies[i].isClumpMember and O.bodies[i].clumpId == cid
    lens = math.pi * (4 * r + d) * (2 * r - d) ** 2 / 12
    v = 2 * 4 / 3 * math.pi * r ** 3 - lens
    assert c.state.mass == pytest.approx(rho * v, rel=5e-5)          # measured 2.6e-5
    assert list(c.state.pos) == pytest.approx([d / 2, 0, 0], abs=1e-12)   # symmetric
    # the default quadrature (60 lines): within its stated 1e-3
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e7, density=rho))
    cid, ids = O.bodies.appendClumped([utils.sphere((0, 0, 0), r, material=mat),
                                       utils.sphere((d, 0, 0), r, material=mat)])
    assert O.bodies[cid].state.mass == pytest.approx(rho * v, rel=1e-3)


def test_separate_members_of_mixed_shapes_sum_their_masses():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e7, density=1500))
    parts = [utils.sphere((0, 0, 0), 0.01, material=mat),
             sudodem.NewSuperquadrics2(0.012, 0.008, 0.006, 0.7, 1.3, mat, True),
             sudodem.GJKCuboid([0.006, 0.005, 0.004], 0.001, mat, True)]
    parts[1].state.pos = (0.04, 0, 0)
    parts[2].state.pos = (0, 0.04, 0.01)
    masses = [p.state.mass for p in parts]
    cid, ids = O.bodies.appendClumped(parts)
    c = O.bodies[cid]
    assert c.state.mass == pytest.approx(sum(masses), rel=1e-14)
    centre = [sum(m * O.bodies[i].state.pos[k] for m, i in zip(masses, ids)) / sum(masses) for k in range(3)]
    assert list(c.state.pos) == pytest.approx(centre, abs=1e-14)


def test_a_rod_of_three_spheres_comes_to_rest_on_the_floor():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, poisson=0.5, frictionAngle=0.5, density=1000))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    r = 0.01
    cid, ids = O.bodies.appendClumped([utils.sphere((k * 1.6 * r, 0, 0.05 + 0.004 * k), r, material=mat)
                                       for k in range(3)])
    O.engines = _engines()
    O.dt = 2e-5
    O.trackEnergy = True
    O.run(20000, True)
    for i in ids:
        assert O.bodies[i].state.pos[2] == pytest.approx(r, abs=3e-4)       # all three on the floor
    assert not any({i.id1, i.id2} <= set(ids) for i in O.interactions)       # no member-member contact
    assert utils.kineticEnergy() < 1e-9
    # the floor carries the clump's weight
    fz = sum(i.phys.normalForce[2] for i in O.interactions if i.isReal)
    assert abs(fz) == pytest.approx(O.bodies[cid].state.mass * 9.81, rel=2e-2)
    # the energy of a clump is counted once (its mass, not its members')
    e = dict(O.energy.items())
    assert e["kinTrans"] < 1e-9


def test_vtk_draws_the_members(tmp_path):
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    O.bodies.appendClumped([utils.sphere((0, 0, 0), 0.01, material=mat), utils.sphere((0.015, 0, 0), 0.01, material=mat)])
    out = sudodem.vtk.export(str(tmp_path / "clump"))
    import vtk as pyvtk
    files = [f for f in (out if isinstance(out, (list, tuple)) else [out]) if str(f).endswith((".vtu", ".vtp"))]
    assert files


def test_coordination_with_and_without_clumps():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    r = 0.01
    cid, ids = O.bodies.appendClumped([utils.sphere((0, 0, 0), r, material=mat), utils.sphere((0, 0.015, 0), r, material=mat)])
    # a standalone sphere touching both members
    O.bodies.append(utils.sphere((0.017, 0.0075, 0), r, material=mat))
    O.engines = _engines(gravity=(0, 0, 0))
    O.dt = 1e-6
    O.step()
    real = [i for i in O.interactions if i.isReal]
    assert len(real) == 2
    assert utils.avgNumInteractions() == pytest.approx(4 / 3)               # 3 particles, 2 contacts
    assert utils.avgNumInteractions(considerClumps=True) == pytest.approx(1.0)   # 2 units, 1 pair


def test_2d_clump_of_disks_falls_and_rests():
    dim2.O.reset()
    O2 = dim2.O
    mat = O2.materials.append(dim2.FrictMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=1000))
    O2.bodies.append(dim2.utils.wall(0, axis=1, sense=1, material=mat))
    cid, ids = O2.bodies.appendClumped([dim2.utils.disk((0, 0.05), 0.01, material=mat),
                                        dim2.utils.disk((0.015, 0.052), 0.008, material=mat)])
    m = sum(O2.bodies[i].state.mass for i in ids)
    assert O2.bodies[cid].state.mass < m                                     # the overlap once
    O2.engines = [dim2.ForceResetter(), dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb(), dim2.Bo1_Wall_Aabb()]),
                  dim2.InteractionLoop([dim2.Ig2_Disk_Disk_ScGeom(), dim2.Ig2_Wall_Disk_ScGeom()],
                                       [dim2.Ip2_FrictMat_FrictMat_FrictPhys()], [dim2.Law2_ScGeom_FrictPhys_CundallStrack()]),
                  dim2.NewtonIntegrator(damping=0.3, gravity=(0, -9.81))]
    O2.dt = 2e-5
    O2.run(20000, True)
    assert O2.bodies[ids[0]].state.pos[1] == pytest.approx(0.01, abs=5e-4)
    assert O2.bodies[ids[1]].state.pos[1] == pytest.approx(0.008, abs=5e-4)


def test_erasing_and_bad_input():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    w = O.bodies.append(utils.wall(0, axis=2, material=mat))
    a = O.bodies.append(utils.sphere((0, 0, 0.1), 0.01, material=mat))
    b = O.bodies.append(utils.sphere((0, 0, 0.2), 0.01, material=mat))
    with pytest.raises(Exception, match="Wall"):
        O.bodies.clump([w, a])
    with pytest.raises(Exception, match="at least one"):
        O.bodies.clump([])
    with pytest.raises(Exception, match="twice"):
        O.bodies.clump([a, a])
    with pytest.raises(TypeError, match="list of bodies"):
        O.bodies.appendClumped(utils.sphere((0, 0, 0), 0.01))
    with pytest.raises(ValueError, match="discretization"):
        O.bodies.clump([a, b], discretization=-1)
    c = O.bodies.clump([a, b])
    with pytest.raises(Exception, match="already a member"):
        O.bodies.clump([a])
    with pytest.raises(Exception, match="member of clump"):
        O.bodies.erase(a)
    O.bodies.erase(c)
    assert len([x for x in O.bodies]) == 1                                   # the members went too


def test_release_add_and_update():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    r = 0.01
    s = [O.bodies.append(utils.sphere((0.03 * k, 0, 0), r, material=mat)) for k in range(4)]
    m1 = O.bodies[s[0]].state.mass
    c = O.bodies.clump(s[:3])
    assert O.bodies[c].state.mass == pytest.approx(3 * m1, rel=1e-14)
    O.bodies.releaseFromClump(s[2], c)
    assert list(O.bodies[c].shape.members) == s[:2] and O.bodies[s[2]].isStandalone
    assert O.bodies[c].state.mass == pytest.approx(2 * m1, rel=1e-14)
    assert list(O.bodies[c].state.pos) == pytest.approx([0.015, 0, 0], abs=1e-14)
    # a standalone body and a whole clump join
    c2 = O.bodies.clump([s[3]])
    O.bodies.addToClump([s[2], c2], c)
    assert sorted(O.bodies[c].shape.members) == s and O.bodies[c].state.mass == pytest.approx(4 * m1, rel=1e-14)
    assert all(O.bodies[i].clumpId == c for i in s)
    with pytest.raises(Exception, match="already in clump"):
        O.bodies.addToClump([s[0]], c)
    # members grown: updateClumpProperties follows their new masses
    for i in s:
        O.bodies[i].state.mass = 2 * m1
    O.bodies.updateClumpProperties()
    assert O.bodies[c].state.mass == pytest.approx(8 * m1, rel=1e-14)
    # the last member released: the clump goes
    for i in s[:3]:
        O.bodies.releaseFromClump(i, c)
    O.bodies.releaseFromClump(s[3], c)
    assert all(O.bodies[i].isStandalone for i in s)
    with pytest.raises(Exception, match="not a clump"):
        O.bodies.releaseFromClump(s[0], c)


def test_checkpoint_of_a_falling_clump_restarts_identically(tmp_path):
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, frictionAngle=0.5, density=1000))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.bodies.appendClumped([utils.sphere((0, 0, 0.03), 0.01, material=mat), utils.sphere((0.012, 0, 0.035), 0.008, material=mat)])
    O.engines = _engines()
    O.dt = 2e-5
    O.run(2000, True)
    f = str(tmp_path / "c.sudodem")
    O.save(f)
    O.run(3000, True)
    straight = [tuple(b.state.pos) for b in O.bodies]
    O.load(f)
    assert O.bodies[3].isClump and O.bodies[1].clumpId == 3
    O.run(3000, True)
    assert [tuple(b.state.pos) for b in O.bodies] == straight


def test_replace_by_clumps_keeps_each_spheres_volume():
    O.reset()
    rho = 1000.0
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=rho))
    ids = [O.bodies.append(utils.sphere((0.05 * k, 0, 0), 0.01 + 0.001 * k, material=mat)) for k in range(10)]
    O.bodies[ids[3]].state.vel = (1.0, 0, 0)
    masses = {i: O.bodies[i].state.mass for i in ids}
    rod = utils.clumpTemplate(relRadii=[1, 1, 1], relPositions=[[-1, 0, 0], [0, 0, 0], [1, 0, 0]])
    pair = utils.clumpTemplate(relRadii=[1, 0.5], relPositions=[[0, 0, 0], [1, 0, 0]])
    made = O.bodies.replaceByClumps([rod, pair], [0.4, 0.3], seed=4)
    assert len(made) == 7 and [len(m) for _, m in made] == [3] * 4 + [2] * 3
    for (cid, members), sid in zip(made, ids):
        c = O.bodies[cid]
        assert c.isClump and all(O.bodies[m].clumpId == cid for m in members)
        # the clump weighs the sphere it replaced (the union's volume, within the quadrature's error)
        assert c.state.mass == pytest.approx(masses[sid], rel=2e-3)
        assert list(c.state.pos) == pytest.approx([0.05 * sid, 0, 0], abs=1e-4)
    assert O.bodies[made[3][0]].state.vel[0] == pytest.approx(1.0)      # the sphere's velocity kept
    left = [b for b in O.bodies if isinstance(b.shape, sudodem.Sphere) and b.isStandalone]
    assert len(left) == 3
    with pytest.raises(ValueError, match="amounts"):
        O.bodies.replaceByClumps([rod], [1.5])
    with pytest.raises(ValueError, match="relRadii"):
        utils.clumpTemplate(relRadii=[1], relPositions=[])


def test_2d_clump_of_overlapping_superellipses_weighs_their_union():
    from sudodem.dim2._superellipse_utils import NewSuperellipse
    import numpy as np
    dim2.O.reset()
    O2 = dim2.O
    mat = O2.materials.append(dim2.SuperellipseMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=1000))
    a = NewSuperellipse(0.02, 0.01, 1.0, mat, rotate=False)
    b = NewSuperellipse(0.015, 0.012, 0.6, mat, rotate=False)
    a.state.pos, b.state.pos = (0.0, 0.0), (0.025, 0.004)
    rho_a = a.state.mass / (math.pi * 0.02 * 0.01)
    cid, ids = O2.bodies.appendClumped([a, b], discretization=400)
    # the union's area on a fine grid (numpy, independent of the clump code)
    x, y = np.meshgrid(np.linspace(-0.025, 0.045, 2801), np.linspace(-0.015, 0.02, 1401))
    h = (0.07 / 2800) * (0.035 / 1400)
    ins_a = (x / 0.02) ** 2 + (y / 0.01) ** 2 <= 1
    ins_b = np.abs((x - 0.025) / 0.015) ** (2 / 0.6) + np.abs((y - 0.004) / 0.012) ** (2 / 0.6) <= 1
    area = np.count_nonzero(ins_a | ins_b) * h
    assert O2.bodies[cid].state.mass == pytest.approx(rho_a * area, rel=2e-3)
    assert O2.bodies[cid].state.mass < a.state.mass + b.state.mass


def test_three_off_axis_spheres_against_a_voxel_integral():
    import numpy as np
    O.reset()
    rho = 1000.0
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=rho))
    cs = [(0.0, 0.0, 0.0), (0.011, 0.006, 0.003), (0.002, 0.012, -0.007)]
    rs = [0.01, 0.008, 0.007]
    cid, ids = O.bodies.appendClumped([utils.sphere(c, r, material=mat) for c, r in zip(cs, rs)], discretization=200)
    # numpy voxels (independent of the clump code): mass, centre, inertia tensor
    n = 200
    lo, hi = np.array([-0.011, -0.011, -0.015]), np.array([0.02, 0.021, 0.012])
    h = (hi - lo) / n
    g = [lo[k] + (np.arange(n) + 0.5) * h[k] for k in range(3)]
    X, Y, Z = np.meshgrid(*g, indexing="ij")
    inside = np.zeros(X.shape, bool)
    for c, r in zip(cs, rs):
        inside |= (X - c[0]) ** 2 + (Y - c[1]) ** 2 + (Z - c[2]) ** 2 <= r * r
    dv = rho * h.prod()
    m = inside.sum() * dv
    P = np.stack([X[inside], Y[inside], Z[inside]], axis=1)
    cen = P.mean(axis=0)
    D = P - cen
    J = D.T @ D * dv
    I = np.trace(J) * np.eye(3) - J
    st = O.bodies[cid].state
    assert st.mass == pytest.approx(m, rel=2e-3)
    assert list(st.pos) == pytest.approx(list(cen), abs=2e-5)
    q = st.ori
    R = np.array([[q.toRotationMatrix()[i, j] for j in range(3)] for i in range(3)])
    T = R @ np.diag(list(st.inertia)) @ R.T
    assert np.abs(T - I).max() < 5e-3 * np.abs(I).max()


def test_unbalanced_force_of_a_clump_resting_under_gravity_engine():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, poisson=0.5, frictionAngle=0.5, density=1000))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.bodies.appendClumped([utils.sphere((0, 0, 0.011), 0.01, material=mat), utils.sphere((0.015, 0, 0.011), 0.01, material=mat)])
    O.engines = _engines(gravity=(0, 0, 0), damping=0.5) + [sudodem.GravityEngine(gravity=(0, 0, -9.81))]
    O.engines = O.engines[:3] + [O.engines[4], O.engines[3]]
    O.dt = 2e-5
    O.run(20000, True)
    assert utils.unbalancedForce() < 0.02


def test_update_keeps_what_the_user_set_on_the_clump():
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    cid, ids = O.bodies.appendClumped([utils.sphere((0, 0, 0), 0.01, material=mat), utils.sphere((0.015, 0, 0), 0.01, material=mat)])
    c = O.bodies[cid]
    c.dynamic = False
    c.state.blockedDOFs = "xyZ"
    O.bodies.updateClumpProperties()
    c = O.bodies[cid]
    assert c.dynamic is False and c.state.blockedDOFs == "xyZ"
    extra = O.bodies.append(utils.sphere((0.05, 0, 0), 0.01, material=mat))
    with pytest.raises(Exception, match="twice"):
        O.bodies.addToClump([extra, extra], cid)
    with pytest.raises(Exception, match="already in clump"):
        O.bodies.addToClump([ids[0]], cid)
    assert list(O.bodies[cid].shape.members) == ids and all(O.bodies[i].clumpId == cid for i in ids)
    with pytest.raises(ValueError, match="ids"):
        O.bodies.addToClump([-3], cid)


def test_pov_export_draws_the_members(tmp_path):
    O.reset()
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    O.bodies.appendClumped([utils.sphere((0, 0, 0), 0.01, material=mat), utils.sphere((0.015, 0, 0), 0.01, material=mat)])
    f = tmp_path / "c.pov"
    assert sudodem.pov.export(str(f)) == 2                                   # the two members
    assert f.read_text().count("sphere {") == 2
    c = O.bodies[2].shape
    c.color = (1, 0, 0)
    assert tuple(c.color) == (1, 0, 0) and c.wire in (True, False)


def test_clumps_in_a_periodic_cell_are_compressed_to_a_stress():
    import builtins
    import numpy as np
    O.reset()
    rng = np.random.default_rng(9)
    side = 0.03
    O.periodic = True
    O.cell.setBox(side, side, side)
    mat = O.materials.append(sudodem.FrictMat(young=2e8, poisson=0.5, frictionAngle=0.3, density=2650))
    r = 1e-3
    for k in range(120):
        c = rng.uniform(0, side, 3)
        a = rng.normal(size=3)
        a *= 1.2e-3 / np.linalg.norm(a)
        O.bodies.appendClumped([utils.sphere(tuple(c - a / 2), r, material=mat), utils.sphere(tuple(c + a / 2), 0.8 * r, material=mat)])
    done = []
    builtins._clump_iso = lambda: done.append((O.iter, iso.sigma, utils.getStress(O.cell.volume)))
    iso = sudodem.PeriIsoCompressor(stresses=[-1e5], maxUnbalanced=2e-2, maxStrainRate=20, doneHook="_clump_iso()")
    O.engines = _engines(gravity=(0, 0, 0)) + [iso]
    O.dt = 1e-6
    for _ in range(60):
        O.run(2000, True)
        if done:
            break
    assert done and done[0][1] == pytest.approx(-1e5, rel=2e-3)
    real = [i for i in O.interactions if i.isReal]
    assert any(any(i.cellDist) for i in real)
    assert not any(O.bodies[i.id1].clumpId == O.bodies[i.id2].clumpId for i in real)
    # the Love–Weber stress (branch vectors from the clumps' centres, through the faces) is the
    # controller's when the hook ran
    s = done[0][2]
    assert (s[0, 0] + s[1, 1] + s[2, 2]) / 3 == pytest.approx(done[0][1], rel=1e-9)
