"""Facets with every shape: a superellipsoid and a poly-superellipsoid (rotations blocked: the
sliding block of Section 7.1) slide down an inclined facet plane at a = g (sin θ − μ cos θ); a
sphere on a facet belt driven by a TranslationEngine is dragged into rolling at 2/7 of the belt's
speed (the contact sees the facet's velocity); an STL box read with ``ymport.stl`` holds spheres
like ``geom.facetBox``; ``geom.facetCylinder`` builds a closed cylinder that holds them too."""
import math

import numpy as np
import pytest

import sudodem
from sudodem import O, utils, geom

G = 9.81


def _plane(theta, mat, half=0.2):
    """Two facets: the square of side 2·half in the plane through the origin tilted by θ about y
    (downhill along +x')."""
    c, s = math.cos(theta), math.sin(theta)
    p = lambda u, v: (u * c, v, -u * s)
    return [utils.facet([p(-half, -half), p(half, -half), p(half, half)], material=mat),
            utils.facet([p(-half, -half), p(half, half), p(-half, half)], material=mat)]


@pytest.mark.parametrize("shape", ["superellipsoid", "poly"])
def test_blocks_slide_down_an_inclined_facet_at_the_coulomb_rate(shape):
    O.reset()
    theta, mu = math.radians(35), 0.4
    mat = sudodem.PolySuperellipsoidMat(Kn=1e5, Ks=1e5, frictionAngle=math.atan(mu), density=2650)
    O.materials.append(mat)
    facets = _plane(theta, mat)
    O.bodies.append(facets)
    if shape == "superellipsoid":
        b = sudodem.NewSuperquadrics2(0.01, 0.008, 0.006, 0.7, 1.2, mat, False)
        hz = 0.006
    else:
        b = sudodem.NewPolySuperellipsoid([0.7, 1.2], [0.01, 0.009, 0.008, 0.007, 0.006, 0.006], mat, False, False)
        hz = 0.006
    # resting on the plane at its static overlap m g cos θ / kn, its z axis along the normal
    n = (math.sin(theta), 0.0, math.cos(theta))
    b.state.ori = sudodem.Quaternion((0, 1, 0), theta)
    delta = b.state.mass * G * math.cos(theta) / 1e5
    b.state.pos = tuple(n[k] * (hz - delta) for k in range(3))
    b.state.blockedDOFs = "XYZ"
    O.bodies.append(b)
    Fc = sudodem.Ig2_Facet_Superquadrics_SuperquadricsGeom if shape == "superellipsoid" else \
        sudodem.Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom
    O.engines = [sudodem.ForceResetter(),
                 sudodem.InsertionSortCollider([sudodem.Bo1_Facet_Aabb(), sudodem.Bo1_Superquadrics_Aabb(),
                                                sudodem.Bo1_PolySuperellipsoid_Aabb()]),
                 sudodem.InteractionLoop([Fc()], [sudodem.Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys()],
                                         [sudodem.PolySuperellipsoidLaw()]),
                 sudodem.NewtonIntegrator(damping=0.0, gravity=(0, 0, -G))]
    O.dt = 1e-5
    t, v = [], []
    down = (math.cos(theta), 0.0, -math.sin(theta))
    for _ in range(60):
        O.run(50, True)
        t.append(O.time)
        v.append(sum(b.state.vel[k] * down[k] for k in range(3)))
    t, v = np.array(t), np.array(v)
    sel = t > 0.005        # after the normal spring has settled
    a = np.polyfit(t[sel], v[sel], 1)[0]
    want = G * (math.sin(theta) - mu * math.cos(theta))
    assert a == pytest.approx(want, rel=0.02), (a, want)
    assert len([i for i in O.interactions if i.isReal]) >= 1


def test_a_moving_facet_belt_drags_a_sphere_into_rolling():
    O.reset()
    mat = sudodem.FrictMat(young=1e7, poisson=0.5, frictionAngle=0.5, density=2000)
    O.materials.append(mat)
    belt = [utils.facet([(-1, -0.1, 0), (1, -0.1, 0), (1, 0.1, 0)], material=mat),
            utils.facet([(-1, -0.1, 0), (1, 0.1, 0), (-1, 0.1, 0)], material=mat)]
    ids = O.bodies.append(belt)
    r = 0.01
    s = O.bodies.append(utils.sphere((0, 0, r * (1 - 1e-4)), r, material=mat))
    V = 0.5
    x0 = O.bodies[ids[0]].state.pos[0]
    O.engines = [sudodem.ForceResetter(),
                 sudodem.InsertionSortCollider([sudodem.Bo1_Facet_Aabb(), sudodem.Bo1_Sphere_Aabb()]),
                 sudodem.InteractionLoop([sudodem.Ig2_Facet_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.TranslationEngine(ids=ids, velocity=V, translationAxis=(1, 0, 0)),
                 sudodem.NewtonIntegrator(damping=0.0, gravity=(0, 0, -G))]
    O.dt = 1e-5
    O.run(30000, True)    # sliding lasts 2V/(7 μ g) ≈ 0.03 s
    vx = O.bodies[s].state.vel[0]
    assert vx == pytest.approx(2 / 7 * V, rel=0.02)
    # rolling on the belt: the contact point moves with the belt
    w = O.bodies[s].state.angVel[1]
    assert vx - w * r == pytest.approx(V, rel=0.02)          # (v + ω × (−r ẑ))_x = v − ω_y r
    assert O.bodies[ids[0]].state.pos[0] == pytest.approx(x0 + V * O.time, rel=1e-9)     # the belt moved


def _fill(r=0.004, lo=0.02, hi=0.08, n_side=4):
    """Spheres on a jittered lattice over [lo, hi]² in x, y (no initial overlaps), 3 layers."""
    mat = O.materials[0]
    rng = np.random.default_rng(2)
    step = (hi - lo) / (n_side - 1)
    for k in range(3):
        for j in range(n_side):
            for i in range(n_side):
                p = (lo + i * step, lo + j * step, 0.02 + 0.025 * k) + rng.uniform(-1e-3, 1e-3, 3)
                O.bodies.append(utils.sphere(tuple(p), r, material=mat))


def _run_box(facets, steps=30000, fill={}):
    O.bodies.append(facets)
    _fill(**fill)
    O.engines = [sudodem.ForceResetter(),
                 sudodem.InsertionSortCollider([sudodem.Bo1_Facet_Aabb(), sudodem.Bo1_Sphere_Aabb()]),
                 sudodem.InteractionLoop([sudodem.Ig2_Facet_Sphere_ScGeom(), sudodem.Ig2_Sphere_Sphere_ScGeom()],
                                         [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.NewtonIntegrator(damping=0.4, gravity=(0, 0, -G))]
    O.dt = 2e-5
    O.run(steps, True)
    return [b for b in O.bodies if isinstance(b.shape, sudodem.Sphere)]


def test_an_stl_box_holds_spheres_like_facetbox(tmp_path):
    meshio = pytest.importorskip("meshio")
    from sudodem import ymport
    # an open box (no lid) as an STL file, written by meshio: 5 faces, 10 triangles
    P = np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0],
                  [0, 0, 0.1], [0.1, 0, 0.1], [0.1, 0.1, 0.1], [0, 0.1, 0.1]], dtype=float)
    quads = [(0, 3, 2, 1), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))] + [(0, 0, 1)]   # one degenerate
    f = tmp_path / "box.stl"
    meshio.write(str(f), meshio.Mesh(P, [("triangle", np.array(tris))]), file_format="stl", binary=True)
    results = {}
    for name in ("stl", "facetBox"):
        O.reset()
        O.materials.append(sudodem.FrictMat(young=1e6, frictionAngle=0.4, density=2000))
        if name == "stl":
            facets = ymport.stl(str(f), scale=1.0, shift=(0, 0, 0))
            assert len(facets) == 10                        # the degenerate triangle skipped
        else:
            facets = geom.facetBox((0.05, 0.05, 0.05), (0.05, 0.05, 0.05), wallMask=31)
        spheres = _run_box(facets)
        z = [b.state.pos[2] for b in spheres]
        assert min(z) > 0.004 * 0.9 and all(0 < b.state.pos[0] < 0.1 and 0 < b.state.pos[1] < 0.1 for b in spheres)
        results[name] = sorted(z)
    assert np.mean(results["stl"]) == pytest.approx(np.mean(results["facetBox"]), rel=0.05)
    with pytest.raises(FileNotFoundError):
        ymport.stl(str(tmp_path / "none.stl"))
    with pytest.raises(ValueError, match="scale"):
        ymport.stl(str(f), scale=-1)


def test_facet_cylinder_holds_spheres():
    O.reset()
    O.materials.append(sudodem.FrictMat(young=1e6, frictionAngle=0.4, density=2000))
    cyl = geom.facetCylinder((0.05, 0.05, 0.05), 0.04, 0.1, segmentsNumber=16, wallMask=6)   # side + bottom
    assert len(cyl) == 16 * 2 + 16                         # side panels + bottom fan
    spheres = _run_box(cyl, fill=dict(lo=0.03, hi=0.07))
    for b in spheres:
        x, y, z = b.state.pos
        assert math.hypot(x - 0.05, y - 0.05) < 0.04 and z > 0.0
    with pytest.raises(ValueError, match="segmentsNumber"):
        geom.facetCylinder((0, 0, 0), 1, 1, segmentsNumber=2)
