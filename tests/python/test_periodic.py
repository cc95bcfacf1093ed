"""Periodic cells from Python (``O.periodic``, ``O.cell``): the cell's attributes and strain
measures against numpy, wrapping, ``Interaction.cellDist``, a disk crossing the boundary of a 2D
cell, affine deformation of a 3D lattice under ``velGrad``, and bad input."""
import math

import numpy as np
import pytest

import sudodem
from sudodem import O, utils, sphere
from sudodem import dim2
from sudodem.minieigen import Matrix3, Vector3, Matrix2, Vector2


def _expm(a):
    """exp(a) by scaling and squaring of a 30-term Taylor series (|a| small here)."""
    k = 6
    b = a / 2 ** k
    e, t = np.eye(len(a)), np.eye(len(a))
    for n in range(1, 30):
        t = t @ b / n
        e = e + t
    for _ in range(k):
        e = e @ e
    return e


def _np(m, n):
    return np.array([[m[i, j] for j in range(n)] for i in range(n)])


def test_cell_attributes_and_strain_measures():
    O.reset()
    assert O.periodic is False
    O.periodic = True
    assert O.periodic is True
    O.cell.setBox(1.0, 2.0, 3.0)
    assert _np(O.cell.hSize, 3) == pytest.approx(np.diag([1.0, 2.0, 3.0]))
    assert list(O.cell.refSize) == [1, 2, 3] and O.cell.volume == pytest.approx(6.0)
    O.cell.setBox(Vector3(2, 2, 2))
    F = np.array([[1.1, 0.2, 0.0], [0.05, 0.9, 0.1], [0.0, -0.1, 1.2]])
    O.cell.trsf = Matrix3(*F.ravel())
    assert _np(O.cell.getDefGrad(), 3) == pytest.approx(F, abs=1e-15)
    I = np.eye(3)
    assert _np(O.cell.getSmallStrain(), 3) == pytest.approx(0.5 * (F + F.T) - I, abs=1e-15)
    assert _np(O.cell.getLagrangianStrain(), 3) == pytest.approx(0.5 * (F.T @ F - I), abs=1e-15)
    Fi = np.linalg.inv(F)
    assert _np(O.cell.getEulerianAlmansiStrain(), 3) == pytest.approx(0.5 * (I - Fi.T @ Fi), abs=1e-14)
    assert _np(O.cell.getRCauchyGreenDef(), 3) == pytest.approx(F.T @ F, abs=1e-15)
    assert _np(O.cell.getLCauchyGreenDef(), 3) == pytest.approx(F @ F.T, abs=1e-15)
    R, U = (_np(m, 3) for m in O.cell.getPolarDecOfDefGrad())
    assert R @ U == pytest.approx(F, abs=1e-13) and R.T @ R == pytest.approx(I, abs=1e-13)
    assert U == pytest.approx(U.T, abs=1e-14) and np.all(np.linalg.eigvalsh(U) > 0) and np.linalg.det(R) > 0
    V = _np(O.cell.getLeftStretch(), 3)
    assert V @ _np(O.cell.getRotation(), 3) == pytest.approx(F, abs=1e-13)
    assert _np(O.cell.getRightStretch(), 3) == pytest.approx(U, abs=1e-14)
    assert _np(O.cell.hSize0, 3) == pytest.approx(np.linalg.inv(F) @ (2 * I), abs=1e-14)
    O.cell.trsf = Matrix3.Identity
    assert _np(O.cell.trsf, 3) == pytest.approx(I)
    # a sheared cell: wrapPt lands inside, shear/unshear are inverse
    O.cell.hSize = Matrix3(2, 0.5, 0, 0, 1, 0, 0, 0, 1)
    w = O.cell.wrapPt((5.3, -0.4, 2.5))
    u = np.linalg.solve(_np(O.cell.hSize, 3), np.array(list(w)))
    assert np.all(u >= 0) and np.all(u < 1)
    p = O.cell.unshearPt(O.cell.shearPt((0.3, 0.7, 0.1)))
    assert list(p) == pytest.approx([0.3, 0.7, 0.1], abs=1e-15)
    assert list(O.cell.size) == pytest.approx([2.0, math.hypot(0.5, 1.0), 1.0])


def test_cell_bad_input():
    O.reset()
    with pytest.raises(ValueError, match="size"):
        O.cell.setBox(1.0, -2.0, 3.0)
    with pytest.raises(ValueError, match="3 components"):
        O.cell.setBox(1.0, 2.0)
    with pytest.raises(ValueError, match="hSize"):
        O.cell.hSize = Matrix3(1, 0, 0, 0, 0, 0, 0, 0, 1)
    with pytest.raises(ValueError, match="velGrad"):
        O.cell.velGrad = Matrix3(float("nan"), 0, 0, 0, 0, 0, 0, 0, 0)
    with pytest.raises(ValueError, match="homoDeform"):
        O.cell.homoDeform = 7
    with pytest.raises(AttributeError):
        O.cell.hsize = Matrix3.Identity
    with pytest.raises(ValueError, match="3x3"):
        O.cell.velGrad = Matrix2.Zero


def _disk_engines():
    return [dim2.ForceResetter(), dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb()], verletDist=0.01),
            dim2.InteractionLoop([dim2.Ig2_Disk_Disk_ScGeom()], [dim2.Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [dim2.Law2_ScGeom_FrictPhys_CundallStrack()]),
            dim2.NewtonIntegrator(damping=0.0, gravity=(0, 0))]


def test_2d_disk_crosses_the_boundary_and_pushes_through_it():
    dim2.O.reset()
    O2 = dim2.O
    O2.periodic = True
    O2.cell.setBox((1.0, 0.5))
    assert _np(O2.cell.hSize, 2) == pytest.approx(np.diag([1.0, 0.5]))
    assert isinstance(O2.cell.hSize, Matrix2) and isinstance(O2.cell.refSize, Vector2)
    m = O2.materials.append(dim2.FrictMat(label="m", Kn=1e5, Ks=1e5, frictionAngle=0.3, density=1000))
    a = O2.bodies.append(dim2.utils.disk((0.8, 0.25), 0.05, material=m))
    b = O2.bodies.append(dim2.utils.disk((0.2, 0.26), 0.05, material=m))
    O2.bodies[a].state.vel = Vector2(1.0, 0.0)
    O2.engines = _disk_engines()
    O2.dt = 1e-4
    O2.run(3500, True)
    assert O2.bodies[a].state.pos[0] > 1.0  # positions are not wrapped
    wa = O2.cell.wrapPt(O2.bodies[a].state.pos)
    assert 0 <= wa[0] < 1.0
    assert O2.bodies[b].state.vel[0] > 0.3  # pushed through the face x = 1 ≡ 0
    px = sum(x.state.mass * x.state.vel[0] for x in O2.bodies)
    assert px == pytest.approx(O2.bodies[a].state.mass * 1.0, rel=1e-12)
    # while touching through the face the interaction records the image shift
    dim2.O.reset()
    O2.periodic = True
    O2.cell.setBox((1.0, 0.5))
    m = O2.materials.append(dim2.FrictMat(Kn=1e5, Ks=1e5, density=1000))
    O2.bodies.append(dim2.utils.disk((0.96, 0.25), 0.05, material=m))
    O2.bodies.append(dim2.utils.disk((0.05, 0.25), 0.05, material=m))
    O2.engines = _disk_engines()
    O2.dt = 1e-5
    O2.step()
    i = O2.interactions[0, 1]
    assert i.isReal and tuple(i.cellDist) in ((1, 0), (-1, 0))
    assert i.geom.penetrationDepth == pytest.approx(0.01, abs=1e-6)


def test_3d_lattice_follows_a_constant_velocity_gradient():
    O.reset()
    O.periodic = True
    O.cell.setBox(1, 1, 1)
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    x0 = []
    for i in range(2):
        for j in range(2):
            for k in range(2):
                p = (0.25 + 0.5 * i, 0.25 + 0.5 * j, 0.25 + 0.5 * k)
                O.bodies.append(sphere(p, 0.05, material=mat))
                x0.append(p)
    O.engines = [sudodem.ForceResetter(), sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb()]),
                 sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.NewtonIntegrator(damping=0.2)]
    L = np.array([[0.0, 0.5, 0.0], [0.0, -0.2, 0.0], [0.1, 0.0, 0.1]])
    O.cell.velGrad = Matrix3(*L.ravel())
    O.dt = 1e-3
    O.run(500, True)
    E = _expm(L * O.time)
    assert _np(O.cell.hSize, 3) == pytest.approx(E, abs=1e-12)
    assert _np(O.cell.trsf, 3) == pytest.approx(E, abs=1e-12)
    for b, p in zip(O.bodies, x0):
        assert list(b.state.pos) == pytest.approx(list(E @ np.array(p)), abs=1e-12)
        assert list(b.state.vel) == pytest.approx(list(L @ np.array(list(b.state.pos))), abs=1e-12)
    # a reset of trsf keeps the cell
    h = _np(O.cell.hSize, 3)
    O.cell.trsf = Matrix3.Identity
    O.cell.velGrad = Matrix3.Zero
    O.run(10, True)
    assert _np(O.cell.hSize, 3) == pytest.approx(h, abs=1e-15)
    assert _np(O.cell.getSmallStrain(), 3) == pytest.approx(np.zeros((3, 3)), abs=1e-15)


def test_periodic_checkpoint_roundtrip(tmp_path):
    O.reset()
    O.periodic = True
    O.cell.setBox(0.4, 0.4, 0.4)
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    for i in range(4):
        for j in range(4):
            O.bodies.append(sphere((0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.2 + 0.01 * ((i + j) % 2)), 0.052, material=mat))
    O.engines = [sudodem.ForceResetter(), sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb()]),
                 sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.NewtonIntegrator(damping=0.2)]
    O.cell.velGrad = Matrix3(0, 0.3, 0, 0, 0, 0, 0, 0, -0.1)
    O.dt = 1e-4
    O.run(100, True)
    f = str(tmp_path / "peri.bin")
    O.save(f)
    O.run(100, True)
    want = [tuple(b.state.pos) for b in O.bodies] + [tuple(O.cell.hSize[i, j] for j in range(3)) for i in range(3)]
    across = [i for i in O.interactions if i.isReal and any(i.cellDist)]
    assert across, "contacts through the faces"
    O.load(f)
    assert O.periodic and O.cell.velGrad[0, 1] == 0.3
    O.run(100, True)
    got = [tuple(b.state.pos) for b in O.bodies] + [tuple(O.cell.hSize[i, j] for j in range(3)) for i in range(3)]
    assert got == want


def test_vtk_and_snapshot_of_a_periodic_scene(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    dim2.O.reset()
    O2 = dim2.O
    O2.periodic = True
    O2.cell.hSize = Matrix2(1.0, 0.3, 0.0, 0.5)       # a sheared cell
    m = O2.materials.append(dim2.FrictMat(Kn=1e5, Ks=1e5, density=1000))
    O2.bodies.append(dim2.utils.disk((3.2, -0.7), 0.05, material=m))   # far outside: drawn wrapped
    O2.bodies.append(dim2.utils.disk((0.5, 0.25), 0.05, material=m))
    O2.engines = _disk_engines()
    O2.dt = 1e-5
    O2.step()
    files = dim2.vtk.export(str(tmp_path / "p"), resolution=4)
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(files[0])
    r.Update()
    pts = vtk_to_numpy(r.GetOutput().GetPoints().GetData())[:, :2]
    h = np.array([[1.0, 0.3], [0.0, 0.5]])
    c0 = pts[:16].mean(axis=0)
    u = np.linalg.solve(h, c0)
    assert np.all(u >= 0) and np.all(u < 1), u                 # the far disk is drawn in the cell
    assert list(c0) == pytest.approx(list(O2.cell.wrapPt((3.2, -0.7))), abs=1e-12)
    r.SetFileName(files[2])
    r.Update()
    g = r.GetOutput()
    ids = vtk_to_numpy(g.GetCellData().GetArray("id"))
    assert list(ids) == [-1] * 4
    bp = vtk_to_numpy(g.GetPoints().GetData())[:, :2]
    assert sorted(map(tuple, np.round(bp, 12))) == sorted(map(tuple, np.round(
        [[0, 0], [1, 0], [1, 0], [1.3, 0.5], [1.3, 0.5], [0.3, 0.5], [0.3, 0.5], [0, 0]], 12)))
    pytest.importorskip("matplotlib")
    assert dim2.snapshot(str(tmp_path / "p.png"), forceChains=True).endswith("p.png")
    # 3D: the cell's 12 edges
    O.reset()
    O.periodic = True
    O.cell.setBox(1, 2, 3)
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    O.bodies.append(sphere((0.5, 0.5, 0.5), 0.1, material=mat))
    f = sudodem.vtk.export(str(tmp_path / "q"), recorders=["boundaries"])
    r.SetFileName(f[0])
    r.Update()
    g = r.GetOutput()
    assert g.GetNumberOfCells() == 12
    bp = vtk_to_numpy(g.GetPoints().GetData())
    assert bp.max(axis=0) == pytest.approx([1, 2, 3]) and bp.min(axis=0) == pytest.approx([0, 0, 0])


def _peri_spheres(n, phi, seed=1, mu=0.0):
    rng = np.random.default_rng(seed)
    radii = rng.uniform(0.8e-3, 1.2e-3, n)
    side = (np.sum(4 / 3 * np.pi * radii ** 3) / phi) ** (1 / 3)
    O.reset()
    O.periodic = True
    O.cell.setBox(side, side, side)
    mat = O.materials.append(sudodem.FrictMat(young=2e8, poisson=0.5, frictionAngle=math.atan(mu), density=2650))
    for r in radii:
        O.bodies.append(sphere(tuple(rng.uniform(0, side, 3)), float(r), material=mat))
    return radii


def test_peritriax_reaches_anisotropic_goals_in_3d_and_calls_its_hook_once():
    # frictional (μ = 0.5): a frictionless packing cannot carry this deviator (q/p ≈ 0.5), it would flow
    _peri_spheres(300, 0.45, mu=0.5)
    calls = []
    import builtins
    builtins._peri_hook = lambda: calls.append((O.iter, list(PT.stress), PT.currUnbalanced))
    PT = sudodem.PeriTriaxController(goal=(-6e4, -8e4, -1e5), stressMask=7, maxStrainRate=(20, 20, 20),
                                     relStressTol=1e-3, maxUnbalanced=1e-2, doneHook="_peri_hook()")
    O.engines = [sudodem.ForceResetter(), sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb()], verletDist=1e-4),
                 sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.NewtonIntegrator(damping=0.3), PT]
    O.dt = 1.2e-6
    for _ in range(60):
        O.run(2000, True)
        if calls:
            break
    assert len(calls) == 1, "the hook ran once when the goals were reached"
    it, stress, unb = calls[0]
    for s, g in zip(stress, (-6e4, -8e4, -1e5)):
        assert s == pytest.approx(g, rel=1e-3)
    assert unb <= 1e-2
    # the controller's stress is the Love–Weber stress over the cell volume (branch vectors through
    # the faces), measured independently by utils.getStress
    s = utils.getStress(O.cell.volume)
    assert [s[0, 0], s[1, 1], s[2, 2]] == pytest.approx(list(PT.stress), rel=1e-9)
    st = PT.stressTensor
    assert st[0, 1] == pytest.approx(s[0, 1], rel=1e-9, abs=1e-9)
    assert any(any(i.cellDist) for i in O.interactions if i.isReal)
    # the strain is ln of the cell's stretch
    assert list(PT.strain) == pytest.approx([math.log(O.cell.trsf[k, k]) for k in range(3)], abs=1e-9)
    assert math.isfinite(PT.externalWork)


def test_peritriax_bad_input():
    with pytest.raises(ValueError, match="growDamping"):
        sudodem.PeriTriaxController(growDamping=1.5)
    with pytest.raises(ValueError, match="stressMask"):
        sudodem.PeriTriaxController(stressMask=9)
    with pytest.raises(ValueError, match="maxStrainRate"):
        sudodem.PeriTriaxController(maxStrainRate=(-1, 1, 1))
    with pytest.raises(SyntaxError):
        sudodem.PeriTriaxController(doneHook="f(")
    O.reset()
    O.bodies.append(sphere((0, 0, 0), 0.1))
    O.engines = [sudodem.ForceResetter(), sudodem.PeriTriaxController(goal=(-1, -1, -1), stressMask=7)]
    O.dt = 1e-6
    with pytest.raises(Exception, match="O.periodic = True"):
        O.run(1, True)


def test_peri_iso_compressor_goes_through_its_stresses():
    _peri_spheres(250, 0.45, mu=0.3)
    seen = []
    import builtins
    builtins._iso_done = lambda: seen.append((O.iter, iso.state, iso.sigma, iso.currUnbalanced,
                                              utils.getStress(O.cell.volume)))
    iso = sudodem.PeriIsoCompressor(stresses=[-2e4, -1e5], maxUnbalanced=1e-2, maxStrainRate=20,
                                    doneHook="_iso_done()", keepProportions=True)
    O.engines = [sudodem.ForceResetter(), sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb()], verletDist=1e-4),
                 sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 iso, sudodem.NewtonIntegrator(damping=0.3)]     # the controller before the integrator
    O.dt = 1.2e-6
    states = []
    h0 = O.cell.hSize
    for _ in range(60):
        O.run(1000, True)
        states.append(iso.state)
        if seen:
            break
    assert seen and len(seen) == 1, "the hook ran once, after the last stress"
    it, state, sigma, unb, s = seen[0]
    assert state == 2 and states[0] in (0, 1)      # both goals passed in order
    assert sigma == pytest.approx(-1e5, rel=1e-3) and unb <= 1e-2
    # the Love–Weber stress over the cell when the hook ran is the controller's mean stress
    assert (s[0, 0] + s[1, 1] + s[2, 2]) / 3 == pytest.approx(sigma, rel=1e-9)
    assert [O.cell.velGrad[k, k] for k in range(3)] == [0.0, 0.0, 0.0]   # the cell stopped
    # keepProportions: the cell shrank by the same factor along every axis
    h = O.cell.hSize
    ratios = [h[k, k] / h0[k, k] for k in range(3)]
    assert max(ratios) - min(ratios) < 1e-9 and ratios[0] < 1
    with pytest.raises(ValueError, match="stresses"):
        sudodem.PeriIsoCompressor(stresses=[float("nan")])


def test_stress_defaults_to_the_cell_volume_in_a_periodic_scene():
    dim2.O.reset()
    O2 = dim2.O
    O2.periodic = True
    O2.cell.setBox((0.4, 0.3))
    m = O2.materials.append(dim2.FrictMat(Kn=1e5, Ks=1e5, density=1000))
    O2.bodies.append(dim2.utils.disk((0.05, 0.1), 0.052, material=m))
    O2.bodies.append(dim2.utils.disk((0.35, 0.1), 0.052, material=m))   # touching through x = 0.4 ≡ 0
    O2.engines = _disk_engines()
    O2.dt = 1e-6
    O2.step()
    s = dim2.utils.getStress2D(z_dim=0.1)
    # one contact of force kn·δ along x, branch 0.1 through the face: σxx = −f·l/(A z)
    f = 1e5 * 0.004
    assert s[0, 0] == pytest.approx(-f * 0.1 / (0.12 * 0.1), rel=1e-6)
    assert dim2.utils.getStress2D(z_dim=0.1, area=0.24)[0, 0] == pytest.approx(s[0, 0] / 2, rel=1e-12)


def test_a_long_2d_shear_flips_the_cell_and_flipcell_by_hand():
    dim2.O.reset()
    O2 = dim2.O
    O2.periodic = True
    O2.cell.setBox((1.0, 1.0))
    m = O2.materials.append(dim2.FrictMat(Kn=1e5, Ks=1e5, frictionAngle=0.3, density=1000))
    rng = np.random.default_rng(2)
    for k in range(60):
        O2.bodies.append(dim2.utils.disk(tuple(rng.uniform(0, 1, 2)), 0.05, material=m))
    O2.engines = _disk_engines()
    O2.engines[-1].damping = 0.2
    O2.dt = 1e-4
    O2.cell.velGrad = Matrix2(0, 2, 0, 0)
    skews = []
    for _ in range(20):            # γ = 4: a cell that never flipped would have failed near γ ≈ 3
        O2.run(1000, True)
        h = _np(O2.cell.hSize, 2)
        skews.append(h[0, 1] / h[1, 1])
    assert O2.cell.trsf[0, 1] == pytest.approx(4.0, rel=1e-9)       # the deformation goes on
    assert max(abs(x) for x in skews) <= 0.55 + 1e-12 and min(skews) < 0
    # a hand flip returns the matrix and keeps every image where it was
    O2.cell.velGrad = Matrix2(0, 0, 0, 0)
    before = {(i.id1, i.id2): np.array(list(i.cellDist)) for i in O2.interactions}
    h0 = _np(O2.cell.hSize, 2)
    M = O2.cell.flipCell(Matrix2(1, 1, 0, 1))
    assert _np(M, 2).tolist() == [[1, 1], [0, 1]]
    h1 = _np(O2.cell.hSize, 2)
    assert h1 == pytest.approx(h0 @ np.array([[1, 1], [0, 1]]), abs=1e-15)
    for i in O2.interactions:
        s0 = before[(i.id1, i.id2)]
        assert h1 @ np.array(list(i.cellDist)) == pytest.approx(h0 @ s0, abs=1e-15)
    assert _np(O2.cell.flipCell(), 2).tolist() == [[1, -1], [0, 1]]   # the reduced basis back
    assert _np(O2.cell.flipCell(), 2).tolist() == [[1, 0], [0, 1]]    # already reduced
    with pytest.raises(ValueError, match="determinant"):
        O2.cell.flipCell(Matrix2(2, 0, 0, 1))
    with pytest.raises(ValueError, match="integers"):
        O2.cell.flipCell(Matrix2(1, 0.5, 0, 1))
