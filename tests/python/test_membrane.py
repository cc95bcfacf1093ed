"""Flexible membranes from Python, as SudoDEM scripts build them: ``NewMembrane`` on shared corner
positions, ``CylindricalWall``, ``O.nodes`` / ``O.nodeforces`` / ``O.elements``, ``FEMdriver`` and the
``Ig2_TriElement_*`` / ``Ip2_RolFrictMat_*_FrictPhys`` functors. Checked against statics (the rim of
a drum carries the particles and the membrane), geometry (a cylinder's nodes on its radius,
outward normals, the inscribed prism's area), VTK read back with VTK's own reader, checkpoints,
and bad input."""
import math

import pytest

from sudodem import (O, Vector3, Node, FEMdriver, RolFrictMat, PolySuperellipsoidMat, GJKParticleMat,
                     ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, Bo1_TriElement_Aabb,
                     Bo1_PolySuperellipsoid_Aabb, Bo1_Sphere_Aabb, Bo1_GJKParticle_Aabb,
                     Ig2_TriElement_PolySuperellipsoid_ScGeom, Ig2_TriElement_Sphere_ScGeom,
                     Ig2_TriElement_GJKParticle_ScGeom, Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys,
                     Ip2_RolFrictMat_GJKParticleMat_FrictPhys, Ip2_RolFrictMat_RolFrictMat_RolFrictPhys,
                     Law2_ScGeom_FrictPhys_CundallStrack, NewPolySuperellipsoid, GJKCuboid, utils,
                     Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom,
                     Ig2_GJKParticle_GJKParticle_GJKParticleGeom, Ig2_Sphere_Sphere_ScGeom,
                     Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys)
from sudodem._fem_utils import NewMembrane, CylindricalWall, membraneFromMesh

G = 9.81


def build_drum(a=0.25, n=10):
    """A square drum [-a, a]² of n × n cells, two triangles each, built from corner positions."""
    mem = RolFrictMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=1000.0)
    O.materials.append(mem)
    h = 2 * a / n
    P = lambda i, j: (-a + i * h, -a + j * h, 0.0)  # noqa: E731
    for j in range(n):
        for i in range(n):
            O.bodies.append(NewMembrane(P(i, j), P(i + 1, j), P(i + 1, j + 1), mem))
            O.bodies.append(NewMembrane(P(i, j), P(i + 1, j + 1), P(i, j + 1), mem))
    for nd in O.nodes:
        if abs(abs(nd.pos[0]) - a) < 1e-9 or abs(abs(nd.pos[1]) - a) < 1e-9:
            nd.blockedDOFs = 'xyz'
    return mem


def drum_engines():
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_TriElement_Aabb(), Bo1_PolySuperellipsoid_Aabb(), Bo1_Sphere_Aabb(),
                               Bo1_GJKParticle_Aabb()], verletDist=-0.2),
        InteractionLoop([Ig2_TriElement_PolySuperellipsoid_ScGeom(), Ig2_TriElement_Sphere_ScGeom(),
                         Ig2_TriElement_GJKParticle_ScGeom(), Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(),
                         Ig2_GJKParticle_GJKParticle_GJKParticleGeom(), Ig2_Sphere_Sphere_ScGeom()],
                        [Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys(), Ip2_RolFrictMat_GJKParticleMat_FrictPhys(),
                         Ip2_RolFrictMat_RolFrictMat_RolFrictPhys(),
                         Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        FEMdriver(young=1e6, nu=0.3, thickness=1e-3, damping=0.5, gravity=(0, 0, -G), label='fem'),
        NewtonIntegrator(damping=0.5, gravity=(0, 0, -G)),
    ]
    O.dt = 2e-5


def test_a_drum_built_from_corner_positions_carries_three_shapes_on_its_rim(tmp_path):
    mem = build_drum()
    # shared corners: one node per grid point, 200 triangles
    assert len(O.nodes) == 121 and len(O.elements) == 200
    assert all(e.shape.nodes[0] != e.shape.nodes[1] for e in O.elements)
    pm = PolySuperellipsoidMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=2000.0)
    O.materials.append(pm)
    p = NewPolySuperellipsoid([0.8, 1.1], [0.05, 0.04, 0.04, 0.035, 0.03, 0.025], pm, False)
    p.state.pos = (-0.1, -0.1, 0.04)
    s = utils.sphere((0.1, -0.1, 0.05), 0.035, material=RolFrictMat(Kn=1e5, Ks=5e4, density=2000.0))
    gm = GJKParticleMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=2000.0)
    O.materials.append(gm)
    c = GJKCuboid(Vector3(0.03, 0.03, 0.02), 0.004, gm)
    c.state.pos = (0.0, 0.1, 0.04)
    ids = [O.bodies.append(b) for b in (p, s, c)]
    drum_engines()
    assert fem.criticalDt() == pytest.approx(  # noqa: F821 (the label)
        (0.05 / math.sqrt(2)) / math.sqrt(1e6 / (1000 * (1 - 0.09))), rel=1e-9)
    O.run(60000, True)
    for i in ids:
        assert O.bodies[i].state.vel.norm() < 5e-3
    # statics: the rim carries every particle and the whole membrane (each node's weight is in its
    # own force); the free nodes balance
    rim = sum(O.nodeforces.f(k)[2] for k, nd in enumerate(O.nodes) if nd.blockedDOFs)
    free = sum((O.nodeforces.f(k) for k, nd in enumerate(O.nodes) if not nd.blockedDOFs), Vector3(0, 0, 0))
    w = (sum(O.bodies[i].state.mass for i in ids) + sum(nd.mass for nd in O.nodes)) * G
    assert rim == pytest.approx(-w, rel=5e-3)
    assert free.norm() < 5e-3 * w
    # lumped masses: ρ t A = 1000 × 1e-3 × 0.25
    assert sum(nd.mass for nd in O.nodes) == pytest.approx(0.25, rel=1e-12)
    # every particle touches the membrane and sits in a dimple
    touching = {i.id2 for i in O.interactions if i.isReal}
    assert set(ids) <= touching
    assert min(nd.pos[2] for nd in O.nodes) < -0.01
    # the membrane is stretched: positive principal strains, tensile stress along the surface
    e = O.elements[0]
    e1, e2 = e.shape.principalStrains
    assert e1 >= e2 and e1 > 0
    assert e.shape.stress.trace() > 0
    en = O.energy
    assert en["elastFEM"] > 0 and en["kinFEM"] >= 0 and "gravFEM" in en

    # VTK of the membranes, read back with VTK's reader
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    from sudodem import vtk as svtk
    files = svtk.export(str(tmp_path / "run"), recorders=["membranes", "boundaries"])
    mfile = [f for f in files if "membranes" in str(f)][0]
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(mfile))
    r.Update()
    grid = r.GetOutput()
    assert grid.GetNumberOfPoints() == 121 and grid.GetNumberOfCells() == 200
    pts = vtk_to_numpy(grid.GetPoints().GetData())
    for k in (0, 60, 120):
        assert list(pts[k]) == pytest.approx(list(O.nodes[k].pos), abs=1e-12)
    disp = vtk_to_numpy(grid.GetPointData().GetArray("displacement"))
    assert list(disp[60]) == pytest.approx(list(O.nodes[60].displ()), abs=1e-12)
    stress = vtk_to_numpy(grid.GetCellData().GetArray("stress"))
    sig = e.shape.stress
    assert stress[0].reshape(3, 3)[0, 1] == pytest.approx(sig[0, 1], rel=1e-12)
    assert stress.shape == (200, 9)


def test_cylindrical_wall_geometry():
    mem = RolFrictMat(Kn=1e5, Ks=5e4, density=1000.0)
    O.materials.append(mem)
    r, h, n = 0.05, 0.12, 24
    bodies = CylindricalWall((0.1, 0.2, 0.3), r, h, n, mem)
    ids = O.bodies.append(bodies)
    assert len(ids) == len(O.elements) > 0
    for nd in O.nodes:
        x, y, z = nd.pos[0] - 0.1, nd.pos[1] - 0.2, nd.pos[2]
        assert math.hypot(x, y) == pytest.approx(r, rel=1e-12)
        assert 0.3 - 1e-12 <= z <= 0.3 + h + 1e-12
    assert sum(1 for nd in O.nodes if abs(nd.pos[2] - 0.3) < 1e-12) == n
    area = 0.0
    for e in O.elements:
        v = e.shape.vertices
        mid = (v[0] + v[1] + v[2]) / 3
        radial = Vector3(mid[0] - 0.1, mid[1] - 0.2, 0)
        assert e.shape.normal.dot(radial) > 0, "normals point out"
        area += e.shape.area
    # staggered rows: each triangle has a chord c = 2r sin(π/n) of one ring as base and its apex
    # on the next ring at the mid angle, so its height is √(dz² + (r(1 − cos π/n))²)
    rows = len({round(nd.pos[2], 12) for nd in O.nodes}) - 1
    c, dz = 2 * r * math.sin(math.pi / n), h / rows
    assert len(O.elements) == 2 * n * rows
    assert area == pytest.approx(n * rows * c * math.hypot(dz, r * (1 - math.cos(math.pi / n))), rel=1e-12)


def test_nodes_api_and_checkpoint(tmp_path):
    n = Node(pos=(1, 2, 3), mass=0.5, blockedDOFs='xz')
    assert n.id == -1 and n.blockedDOFs == 'xz'
    k = O.nodes.append(n)
    assert k == 0 and n.id == 0 and O.nodes[0].mass == 0.5
    assert O.nodes.append([Node(pos=(0, 0, 0)), Node(pos=(1, 0, 0))]) == [1, 2]
    n.pos = (1, 2, 4)
    assert list(O.nodes[0].displ()) == [0, 0, 1]
    assert list(O.nodes.positions()[0]) == [1, 2, 4]
    assert O.nodes[-1].pos[0] == 1
    mem = RolFrictMat(Kn=1e5, Ks=5e4, density=1000.0)
    O.materials.append(mem)
    # ids, Node objects and positions (an existing one is shared) mix
    b = NewMembrane(0, O.nodes[1], (1, 0, 0), mem, halfThick=0.001)
    eid = O.bodies.append(b)
    assert O.bodies[eid].shape.nodes == [0, 1, 2] and len(O.nodes) == 3
    assert O.bodies[eid].shape.halfThick == 0.001
    O.bodies[eid].shape.surfLoad = 10.0
    # moving a node before the run moves its triangle
    O.nodes[2].pos = (2, 0, 0)
    O.engines = [ForceResetter(), FEMdriver(young=1e5, nu=0.25, thickness=1e-3, damping=0.1)]
    O.dt = 1e-5
    O.run(10, True)
    assert O.bodies[eid].shape.vertices[2][0] == pytest.approx(2.0, abs=1e-6)
    O.save(str(tmp_path / "m.bin"))
    O.run(10, True)
    ref = [list(nd.pos) for nd in O.nodes]
    O.load(str(tmp_path / "m.bin"))
    O.run(10, True)
    assert [list(nd.pos) for nd in O.nodes] == ref


def test_bad_membrane_input_is_named():
    with pytest.raises(ValueError, match="bending"):
        FEMdriver(bending=True)
    with pytest.raises(ValueError, match="nu"):
        FEMdriver(nu=0.6)
    with pytest.raises(ValueError, match="thickness"):
        FEMdriver(thickness=-1)
    with pytest.raises(ValueError, match="mass"):
        Node(pos=(0, 0, 0), mass=-1)
    with pytest.raises(ValueError, match="blockedDOFs"):
        Node(blockedDOFs='q')
    with pytest.raises(ValueError, match="shrinkFactor"):
        Ig2_TriElement_Sphere_ScGeom(shrinkFactor=0.1)
    with pytest.raises(IndexError, match="node index"):
        O.nodes[5]
    mem = RolFrictMat(Kn=1e5, Ks=5e4, density=1000.0)
    O.materials.append(mem)
    with pytest.raises(ValueError, match="must differ"):
        NewMembrane((0, 0, 0), (0, 0, 0), (1, 0, 0), mem)
    with pytest.raises(ValueError, match="collinear"):
        NewMembrane((0, 0, 0), (1, 0, 0), (2, 0, 0), mem)
    with pytest.raises(IndexError, match="out of range"):
        NewMembrane(7, 8, 9, mem)
    with pytest.raises(ValueError, match="halfThick"):
        NewMembrane((0, 0, 0), (1, 0, 0), (0, 1, 0), mem, halfThick=-1)
    with pytest.raises(ValueError, match="elm_res"):
        CylindricalWall((0, 0, 0), 1.0, 1.0, 2, mem)
    O.bodies.append(NewMembrane((0, 0, 0), (1, 0, 0), (0, 1, 0), mem))
    # the driver without constants names them at the first step
    O.engines = [ForceResetter(), FEMdriver()]
    O.dt = 1e-5
    with pytest.raises(ValueError, match="FEMdriver.young"):
        O.run(1, True)
    # and it must come after the interaction loop
    O.engines = [FEMdriver(young=1e6, nu=0.3, thickness=1e-3), InteractionLoop([], [], [])]
    with pytest.raises(ValueError, match="after InteractionLoop"):
        O.run(1, True)
    O.bodies[0].state.mass = 1.0
    with pytest.raises(ValueError, match="cannot be dynamic"):
        O.bodies[0].dynamic = True


def test_a_ball_on_a_damped_contact_settles_and_the_scene_draws(tmp_path):
    """Viscous contact damping on membrane contacts uses the nodes' inertia (a particle's mass
    would make the light nodes explode); POV-Ray draws the triangles."""
    mem = build_drum(n=8)
    m = RolFrictMat(Kn=1e5, Ks=5e4, density=2000.0, betan=0.5, betas=0.5)
    sid = O.bodies.append(utils.sphere((0.0, 0.0, 0.05), 0.04, material=m))
    drum_engines()
    O.engines[-1].damping = 0.0
    fem.damping = 0.2  # noqa: F821
    O.run(20000, True)
    st = O.bodies[sid].state
    # (the contact damping takes the inertia of the membrane point, 1/Σ λᵢ²/mᵢ, with the particle's)
    assert max(nd.vel.norm() for nd in O.nodes) < 5.0, "the nodes stayed bounded"
    assert st.vel.norm() < 2.0 and min(nd.pos[2] for nd in O.nodes) < st.pos[2] < 0.05
    from sudodem import pov
    f = tmp_path / "s.pov"
    n = pov.export(str(f))
    text = f.read_text()
    assert n == 1 + len(O.elements) and text.count("triangle {") == len(O.elements)


def _hencky_coefficient(nu, n=2000):
    """w0 / (a (q a / E t)^(1/3)) of Hencky's clamped circular membrane under uniform pressure,
    by shooting on the nondimensional Föppl–Hencky equation s'' + 3 s'/x + 1/(8 s²) = 0 (s the
    radial membrane force over E t (q a / E t)^(2/3), x = r/a), s'(0) = 0 and u(a) = 0, i.e.
    s'(1) + (1 − ν) s(1) = 0; then w0 = ∫ x / (2 s) dx over [0, 1]. RK4, bisection on s(0).
    Returns the coefficients of w0 and of w at r = a/2 (the integral over [1/2, 1])."""
    def shoot(s0):
        x0 = 1e-3
        c = -1.0 / (64 * s0 * s0)          # the series start s = s0 + c x²
        y = [s0 + c * x0 * x0, 2 * c * x0, x0 * x0 / (4 * s0)]
        h = (1.0 - x0) / n

        def f(x, y):
            return [y[1], -3 * y[1] / x - 1.0 / (8 * y[0] * y[0]), x / (2 * y[0])]
        x, at_half = x0, None
        for _ in range(n):
            if at_half is None and x + h > 0.5:
                at_half = y[2] + (0.5 - x) * x / (2 * y[0])
            k1 = f(x, y)
            k2 = f(x + h / 2, [y[i] + h / 2 * k1[i] for i in range(3)])
            k3 = f(x + h / 2, [y[i] + h / 2 * k2[i] for i in range(3)])
            k4 = f(x + h, [y[i] + h * k3[i] for i in range(3)])
            y = [y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(3)]
            x += h
        return y[1] + (1 - nu) * y[0], y[2], y[2] - at_half
    lo, hi = 0.1, 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if shoot(mid)[0] > 0:
            hi = mid
        else:
            lo = mid
    return shoot(0.5 * (lo + hi))[1:]


def test_a_clamped_circular_membrane_under_pressure_deflects_as_hencky_solved_it():
    """Hencky's problem (1915): a clamped circular membrane (no bending) under a uniform pressure q
    deflects at its centre by w0 = f(ν) a (q a / E t)^(1/3); f(0.3) = 0.6534 from the shooting
    above (0.653 in the literature). The membrane: a disc of 10 rings of triangles built with
    membraneFromMesh, its rim fixed, surfLoad = q, relaxed by the FEMdriver's damping."""
    a, E, t, nu, q, K = 0.5, 1e6, 1e-3, 0.3, 10.0, 10
    coef, coef_half = _hencky_coefficient(nu)
    assert coef == pytest.approx(0.6534, abs=5e-4)
    verts, rings = [(0.0, 0.0, 0.0)], [[0]]
    for k in range(1, K + 1):
        rings.append([])
        for i in range(6 * k):
            th = 2 * math.pi * i / (6 * k)
            verts.append((a * k / K * math.cos(th), a * k / K * math.sin(th), 0.0))
            rings[-1].append(len(verts) - 1)
    tris = [(0, rings[1][i], rings[1][(i + 1) % 6]) for i in range(6)]
    for k in range(2, K + 1):
        inner, outer = rings[k - 1], rings[k]
        i = j = 0
        while i < len(inner) or j < len(outer):   # zip the two rings by angle, counter-clockwise
            if j < len(outer) and (i >= len(inner) or (j + 1) / len(outer) <= (i + 1) / len(inner)):
                tris.append((inner[i % len(inner)], outer[j], outer[(j + 1) % len(outer)]))
                j += 1
            else:
                tris.append((inner[i], outer[j % len(outer)], inner[(i + 1) % len(inner)]))
                i += 1
    mem = RolFrictMat(Kn=1e5, Ks=5e4, density=1000.0)
    O.materials.append(mem)
    O.bodies.append(membraneFromMesh(verts, tris, mem))
    assert all(e.shape.normal[2] > 0 for e in O.elements)
    for e in O.elements:
        e.shape.surfLoad = q          # pushes along −n: down
    for k in rings[K]:
        O.nodes[k].blockedDOFs = 'xyz'
    fem = FEMdriver(young=E, nu=nu, thickness=t, damping=0.6)
    O.engines = [ForceResetter(), fem]
    O.dt = 0.5 * fem.criticalDt()
    O.run(8000, True)
    assert max(n.vel.norm() for n in O.nodes) < 1e-9
    w0 = -O.nodes[0].pos[2]
    hencky = coef * a * (q * a / (E * t)) ** (1 / 3)
    # measured: 0.26 % above (331 nodes; the faceted membrane is slightly softer)
    assert w0 == pytest.approx(hencky, rel=1e-2)
    # the shape: the ring half way out lies on Hencky's profile (all its nodes; measured 0.31 %)
    for k in rings[K // 2]:
        assert -O.nodes[k].pos[2] == pytest.approx(coef_half * a * (q * a / (E * t)) ** (1 / 3), rel=1e-2)
