"""2D output and SudoDEM2D helpers: VTK files of a 2D scene read back with VTK's own XML readers
(the ``vtk`` package), the matplotlib snapshot, the particle-orientation fabric, particle growth
(``changeParticleSize2D``) and SudoDEM2D's ``FrictMat(Kn, Ks)``."""
import math
import struct
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from sudodem import dim2
from sudodem import _superellipse_utils as se

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

O = dim2.O


def _engines():
    return [dim2.ForceResetter(),
            dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb(), dim2.Bo1_Superellipse_Aabb(), dim2.Bo1_Wall_Aabb(),
                                        dim2.Bo1_Fwall_Aabb()]),
            dim2.InteractionLoop([dim2.Ig2_Wall_Disk_ScGeom(), dim2.Ig2_Wall_Superellipse_SuperellipseGeom(),
                                  dim2.Ig2_Fwall_Disk_ScGeom(), dim2.Ig2_Fwall_Superellipse_SuperellipseGeom(),
                                  dim2.Ig2_Disk_Disk_ScGeom(), dim2.Ig2_Superellipse_Superellipse_SuperellipseGeom()],
                                 [dim2.Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys(),
                                  dim2.Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [dim2.SuperellipseLaw()]),
            dim2.NewtonIntegrator(damping=0.3, gravity=(0, -9.81))]


def _scene():
    """A wall y = 0, a tilted finite wall, a rotated ellipse and a flat poly-superellipse resting
    on the wall, a disk on top of the ellipse."""
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(Kn=1e6, Ks=5e5, frictionAngle=0.4, density=1000, label="m"))
    O.bodies.append(dim2.utils.wall(0, axis=1, sense=1, material=m))
    O.bodies.append(dim2.utils.fwall((3, 1), (5, 0.2), material=m))
    e = se.NewSuperellipse_rot(0.6, 0.3, 1.0, O.materials[m], 0.4)
    e.state.pos = (0, 0.45)
    O.bodies.append(e)
    p = se.NewPolySuperellipse(0.4, [0.5, 0.3, 0.25, 0.35], O.materials[m])
    p.state.pos = (1.6, 0.349)
    O.bodies.append(p)
    O.bodies.append(dim2.utils.disk((0, 1.2), 0.3, material=m))
    O.engines = _engines()
    O.dt = 1e-3


def _read_ug(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    return r.GetOutput()


def _implicit(shape, x, y):
    """|x/r|^(2/ε) + |y/r|^(2/ε) with the half-axis of the quadrant (shape frame)."""
    rx1, rx2, ry1, ry2 = shape.rxy
    e = shape.eps
    rx = rx1 if x >= 0 else rx2
    ry = ry1 if y >= 0 else ry2
    return abs(x / rx) ** (2 / e) + abs(y / ry) ** (2 / e)


def test_vtk_files_of_a_2d_scene_read_back_with_vtk(tmp_path):
    _scene()
    O.run(1500, True)
    files = dim2.vtk.export(str(tmp_path / "run"), resolution=6)
    assert [f.rsplit(".", 2)[0].rsplit("/", 1)[1] for f in files] == ["runparticles", "runcontacts", "runboundaries"]
    g = _read_ug(files[0])
    parts = [b for b in O.bodies if isinstance(b.shape, (dim2.Disk, dim2.Superellipse))]
    assert g.GetNumberOfCells() == len(parts) == 3
    ids = vtk_to_numpy(g.GetPointData().GetArray("id"))
    pts = vtk_to_numpy(g.GetPoints().GetData())
    assert np.all(pts[:, 2] == 0.0)
    for c, b in enumerate(parts):
        cell = g.GetCell(c)
        assert g.GetCellType(c) == vtk.VTK_POLYGON and cell.GetNumberOfPoints() == 24
        idx = [cell.GetPointId(k) for k in range(24)]
        assert set(ids[idx]) == {b.id}
        xy = pts[idx, :2]
        if isinstance(b.shape, dim2.Disk):
            r = np.linalg.norm(xy - np.array(b.state.pos), axis=1)
            assert np.allclose(r, b.shape.radius, rtol=0, atol=1e-12)
        else:
            # back into the shape frame: x_shape = R^T (x − pos) + centroid
            t = float(b.state.ori)
            c0, s0 = math.cos(t), math.sin(t)
            cen = b.shape.getCentroid()
            for x, y in xy:
                dx, dy = x - b.state.pos[0], y - b.state.pos[1]
                u, v = c0 * dx + s0 * dy + cen[0], -s0 * dx + c0 * dy + cen[1]
                assert _implicit(b.shape, u, v) == pytest.approx(1.0, abs=1e-9)
            # counter-clockwise, convex: every turn is to the left
            d = np.roll(xy, -1, axis=0) - xy
            assert np.all(d[:, 0] * np.roll(d, -1, axis=0)[:, 1] - d[:, 1] * np.roll(d, -1, axis=0)[:, 0] >= -1e-15)
        k = idx[0]
        assert vtk_to_numpy(g.GetPointData().GetArray("mass"))[k] == pytest.approx(b.state.mass, rel=1e-15)
        assert vtk_to_numpy(g.GetPointData().GetArray("angVel"))[k] == pytest.approx(float(b.state.angVel), abs=1e-300)
        vel = vtk_to_numpy(g.GetPointData().GetArray("velocity"))[k]
        assert list(vel) == pytest.approx([b.state.vel[0], b.state.vel[1], 0.0], abs=1e-300)
    # contacts: one line per real interaction, normal force along the normal
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(files[1])
    r.Update()
    pd = r.GetOutput()
    real = [i for i in O.interactions if i.isReal]
    assert len(real) >= 3 and pd.GetNumberOfLines() == len(real)
    id1 = vtk_to_numpy(pd.GetCellData().GetArray("id1"))
    fn = vtk_to_numpy(pd.GetCellData().GetArray("normalForce"))
    for k, i in enumerate(real):
        assert id1[k] == i.id1
        assert fn[k] == pytest.approx(i.phys.normalForce.dot(i.geom.normal), rel=1e-9)
    # boundaries: a line per wall, the finite wall between its vertices
    g = _read_ug(files[2])
    assert g.GetNumberOfCells() == 2 and {g.GetCellType(k) for k in range(2)} == {vtk.VTK_LINE}
    bp = vtk_to_numpy(g.GetPoints().GetData())
    assert np.allclose(bp[2:4, :2], [[3, 1], [5, 0.2]], atol=1e-12)
    assert bp[0, 1] == bp[1, 1] == 0.0 and bp[0, 0] < -0.5 and bp[1, 0] > 1.6


def test_vtk_recorder_in_2d_writes_a_series(tmp_path):
    _scene()
    O.engines = O.engines + [dim2.VTKRecorder(fileName=str(tmp_path) + "/s/", iterPeriod=50, recorders=["particles"])]
    O.run(151, True)
    pvd = ET.parse(tmp_path / "s" / "particles.pvd").getroot()
    names = [d.get("file") for d in pvd.iter("DataSet")]
    assert names == [f"particles.{i}.vtu" for i in (50, 100, 150)]
    assert _read_ug(tmp_path / "s" / names[-1]).GetNumberOfCells() == 3
    with pytest.raises(ValueError, match="resolution"):
        dim2.vtk.export(str(tmp_path / "x"), resolution=1)


def test_snapshot_png(tmp_path):
    pytest.importorskip("matplotlib")
    _scene()
    O.run(100, True)
    out = dim2.snapshot(str(tmp_path / "pics" / "a.png"), forceChains=True, colors=lambda b: (0.2, 0.4, 0.8))
    data = open(out, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    assert w > 300 and h > 50
    with pytest.raises(ValueError, match="resolution"):
        dim2.snapshot(str(tmp_path / "b.png"), resolution=0)


def test_particle_orientation_fabric():
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(density=1000))
    mat = O.materials[m]
    assert dim2.utils.getFabricTensorPO2D() == dim2.Matrix2()
    for a in (0.0, math.pi / 2):
        O.bodies.append(se.NewSuperellipse_rot(1.0, 0.5, 1.0, mat, a))
    f = dim2.utils.getFabricTensorPO2D()
    assert [f[0, 0], f[0, 1], f[1, 1]] == pytest.approx([0.5, 0.0, 0.5], abs=1e-15)
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(density=1000))
    mat = O.materials[m]
    O.bodies.append(se.NewSuperellipse_rot(1.0, 0.5, 0.5, mat, math.radians(30)))
    O.bodies.append(se.NewSuperellipse_rot(0.4, 0.8, 1.0, mat, math.radians(-60)))  # long axis along y: 30°
    O.bodies.append(se.NewPolySuperellipse_rot(1.0, [0.8, 0.6, 0.3, 0.2], mat, math.radians(30)))
    O.bodies.append(se.NewSuperellipse(0.5, 0.5, 1.0, mat))  # a circle: no long axis
    O.bodies.append(dim2.utils.disk((3, 3), 0.5))
    f = dim2.utils.getFabricTensorPO2D()
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    assert [f[0, 0], f[0, 1], f[1, 0], f[1, 1]] == pytest.approx([c * c, c * s, c * s, s * s], abs=1e-12)


def test_change_particle_size_2d_scales_mass_inertia_and_keeps_the_mass_centre():
    O.reset()
    m = O.materials.append(dim2.SuperellipseMat(density=2000))
    p = se.NewPolySuperellipse_rot(0.7, [0.5, 0.3, 0.25, 0.4], O.materials[m], 0.3, z_dim=0.1)
    p.state.pos = (1.0, 2.0)
    O.bodies.append(p)
    O.bodies.append(dim2.utils.disk((4, 0), 0.5, z_dim=0.1, material=m))
    O.bodies.append(dim2.utils.wall(-1, axis=1, sense=1))
    before = [(b.state.mass, b.state.inertia, tuple(b.state.pos)) for b in O.bodies]
    area = O.bodies[0].shape.getArea()
    assert dim2.utils.changeParticleSize2D(1.5) == 2
    for b, (mass, inertia, pos) in zip(list(O.bodies)[:2], before):
        assert b.state.mass == pytest.approx(mass * 1.5 ** 2, rel=1e-12)
        assert float(b.state.inertia) == pytest.approx(float(inertia) * 1.5 ** 4, rel=1e-12)
        assert tuple(b.state.pos) == pos
    assert O.bodies[0].shape.getArea() == pytest.approx(area * 2.25, rel=1e-12)
    assert list(O.bodies[0].shape.rxy) == pytest.approx([0.75, 0.45, 0.375, 0.6], rel=1e-15)
    # the shape frame moved so that the mass centre (not the frame's origin) stayed
    c = O.bodies[0].shape.getCentroid()
    assert abs(c[0]) + abs(c[1]) > 1e-3
    assert O.bodies[1].shape.radius == pytest.approx(0.75, rel=1e-15)
    assert O.bodies[1].state.mass == pytest.approx(2000 * 0.1 * math.pi * 0.75 ** 2, rel=1e-12)
    with pytest.raises(ValueError, match="multiplier"):
        dim2.utils.changeParticleSize2D(-1)


def test_sudodem2d_frictmat_kn_ks():
    O.reset()
    mat = dim2.FrictMat(label="mat1", Kn=1e6, Ks=4e5, frictionAngle=math.atan(0.3), density=2650)
    assert mat.Kn == 1e6 and mat.Ks == 4e5 and mat.density == 2650
    assert dim2.FrictMat(Kn=2e6).Ks == 0.7e5  # SudoDEM2D's ElastMat default
    a = O.materials.append(mat)
    b = O.materials.append(dim2.FrictMat(label="soft", Kn=2e5, Ks=1e5))
    c = O.materials.append(dim2.FrictMat(young=1e7, poisson=0.5))
    O.bodies.append(dim2.utils.disk((0, 0), 0.5, material=a))
    O.bodies.append(dim2.utils.disk((0.99, 0), 0.5, material=a))
    O.bodies.append(dim2.utils.disk((0, -0.99), 0.5, material=b))
    O.bodies.append(dim2.utils.disk((-0.99, 0), 0.5, material=c))
    O.engines = _engines()
    O.dt = 1e-5
    O.step()
    def phys(i, j):
        return O.interactions[i, j].phys
    assert phys(0, 1).kn == pytest.approx(1e6, rel=1e-15) and phys(0, 1).ks == pytest.approx(4e5, rel=1e-15)
    assert phys(0, 2).kn == pytest.approx(2 * 1e6 * 2e5 / 1.2e6, rel=1e-15)
    # against a young-based FrictMat: its side is E·R (YADE), in series with Kn
    assert phys(0, 3).kn == pytest.approx(2 * 1e6 * 5e6 / 6e6, rel=1e-15)
    assert phys(0, 3).ks == pytest.approx(2 * 4e5 * 2.5e6 / 2.9e6, rel=1e-15)
    # setting Kn on a young-based FrictMat turns it into one of explicit stiffness
    m = dim2.FrictMat(young=1e8)
    m.Kn = 3e5
    assert m.Kn == 3e5 and m.Ks == 0.7e5
    with pytest.raises(ValueError, match="Kn"):
        dim2.FrictMat(Kn=-1)
