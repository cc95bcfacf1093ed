"""Elliptical Hertz contact of superellipsoids against an independent oracle (Johnson, *Contact
Mechanics*, 1985, §4.2).

The oracle below is written from the theory, not from the engine: the complete elliptic integrals
come from the arithmetic–geometric mean (Gauss/Legendre; cross-checked against trapezoidal
quadrature and Legendre's relation), the ellipse shape from Johnson's relation between the curvature ratio B/A and the
eccentricity, solved by bisection, and the two-body relative curvatures from Johnson's closed
formula with the angle between the principal directions (Eq. 4.3). The oracle is itself verified
(i) in the sphere limit against F = (4/3) E* √R* δ^{3/2} and (ii) by integrating the Boussinesq
displacement of its Hertz pressure over the ellipse, which must reproduce δ − A x² − B y² inside it.

Scenes: bodies placed overlapping, zero velocities, one step at dt = 1e-9; the force of the engine
is compared with the oracle at the depth the narrow phase reports.
"""
import math

import numpy as np
import pytest

from sudodem import (
    O, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator,
    SuperquadricsMat2, FrictMat, PolySuperellipsoidMat2,
    Bo1_Superquadrics_Aabb, Bo1_Wall_Aabb, Bo1_Sphere_Aabb, Bo1_PolySuperellipsoid_Aabb,
    Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2, Ig2_Wall_Superquadrics_SuperquadricsGeom2,
    Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
    Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom, Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom,
    Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys,
    Ip2_FrictMat_FrictMat_MindlinPhys, Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys,
    SuperquadricsLaw2, PolySuperellipsoidLaw2, Law2_ScGeom_MindlinPhys_Mindlin,
)
from sudodem import _superquadrics_utils as su
from sudodem.utils import sphere, wall

# ---------------------------------------------------------------------------------------------
# Oracle: elliptical Hertz theory
# ---------------------------------------------------------------------------------------------


def elliptic_KD(k):
    """Complete elliptic integrals for the axis ratio ``k = b/a = √(1 − e²)``, by the AGM.

    Returns ``(K, D, E)`` with ``D = (K − E)/e²`` (finite as e → 0). AGM: a0 = 1, g0 = k,
    c0 = e; K = π/(2 a∞); K − E = K Σ 2^{n−1} c_n². The c_n are propagated as
    c_{n+1} = c_n²/(4 a_{n+1}) (no subtraction), and the sum is accumulated divided by e².
    """
    m = 1.0 - k * k
    a, g = 1.0, k
    s = 0.5  # Σ 2^{n-1} c_n² / m, the n = 0 term
    c = math.sqrt(m)
    w = 0.5
    for _ in range(60):
        a_next = 0.5 * (a + g)
        c = c * c / (4.0 * a_next)
        g = math.sqrt(a * g)
        a = a_next
        w *= 2.0
        if m == 0.0 or c == 0.0:
            break
        term = w * c * c / m
        s += term
        if term < 1e-18 * s:
            break
    K = math.pi / (2.0 * a)
    D = K * s
    return K, D, K - m * D


def curvature_ratio_of_axis_ratio(k):
    """B/A of a Hertz ellipse of axis ratio k = b/a (Johnson Eq. 4.39):
    B/A = ((a/b)² E − K)/(K − E) = (K − D)/(k² D)."""
    K, D, _ = elliptic_KD(k)
    return (K - D) / (k * k * D)


def axis_ratio_of_curvature_ratio(r):
    """Solve Johnson's transcendental relation for k = b/a ∈ (0, 1] by bisection
    (B/A decreases monotonically from ∞ at k → 0 to 1 at k = 1)."""
    if r <= 1.0:
        return 1.0
    lo, hi = 1e-8, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if curvature_ratio_of_axis_ratio(mid) > r:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-16:
            break
    return 0.5 * (lo + hi)


def hertz_ellipse(A, B, e_star, delta):
    """Elliptical Hertz contact for relative curvatures A ≤ B, contact modulus E*, approach δ.

    Returns dict: a (semi-axis along the A direction, the larger), b, e (eccentricity), p0, F.
    From Johnson §4.2: δ = p0 b K/E*, A = (p0/E*) b (K − E)/(e² a²), F = (2/3) π a b p0.
    """
    assert 0 < A <= B * (1 + 1e-15)
    k = axis_ratio_of_curvature_ratio(B / A)
    K, D, E = elliptic_KD(k)
    # From the two relations: A = δ D/(a² K)  →  a² = δ D/(A K).
    a = math.sqrt(delta * D / (A * K))
    b = k * a
    p0 = e_star * delta / (b * K)
    F = 2.0 / 3.0 * math.pi * a * b * p0
    return dict(a=a, b=b, k=k, e=math.sqrt(1.0 - k * k), K=K, E=E, p0=p0, F=F)


def hertz_force(A, B, e_star, delta):
    return hertz_ellipse(A, B, e_star, delta)["F"]


def relative_curvatures(k1a, k1b, k2a, k2b, phi):
    """Johnson Eq. (4.3): A, B of two bodies with principal curvatures (κ1', κ1''), (κ2', κ2'')
    whose κ1' and κ2' directions make the angle φ."""
    s = 0.5 * (k1a + k1b + k2a + k2b)
    d1, d2 = k1a - k1b, k2a - k2b
    diff = 0.5 * math.sqrt(max(0.0, d1 * d1 + d2 * d2 + 2.0 * d1 * d2 * math.cos(2.0 * phi)))
    # A + B = s, B − A = diff
    return 0.5 * (s - diff), 0.5 * (s + diff)


def e_star_of(E1, nu1, E2, nu2):
    return 1.0 / ((1 - nu1 ** 2) / E1 + (1 - nu2 ** 2) / E2)


def pole_curvatures(semi, axis):
    """Principal curvatures of an ellipsoid with semi-axes ``semi`` at the pole of ``axis``:
    a_axis / a_j² for the two other axes j (in the order of j)."""
    other = [j for j in range(3) if j != axis]
    return [semi[axis] / semi[j] ** 2 for j in other]


# --- checks of the oracle itself --------------------------------------------------------------


def _quad_KE(k, n=8192):
    """K and E by the trapezoid rule over a full period (exponentially convergent for this
    periodic analytic integrand): K = ¼ ∫₀^{2π} dθ/√(1 − e² sin²θ), E likewise with √(·)."""
    t = np.arange(n) * (2 * math.pi / n)
    q = 1.0 - (1.0 - k * k) * np.sin(t) ** 2
    h = 2 * math.pi / n / 4
    return float(h * np.sum(1 / np.sqrt(q))), float(h * np.sum(np.sqrt(q)))


@pytest.mark.parametrize("k", [1.0, 0.999, 0.9, 0.5, 0.2, 0.1, 0.05])
def test_oracle_elliptic_integrals_agm_vs_quadrature(k):
    K, D, E = elliptic_KD(k)
    Kq, Eq = _quad_KE(k)
    assert abs(K - Kq) < 1e-11 * K
    assert abs(E - Eq) < 1e-11 * E
    if k == 1.0:
        assert abs(D - math.pi / 4) < 1e-15
    # Legendre's relation at the complementary modulus: E K' + E' K − K K' = π/2.
    kc = math.sqrt(1 - k * k)
    if 0 < kc < 1:
        K2, _, E2 = elliptic_KD(kc)
        assert abs(E * K2 + E2 * K - K * K2 - math.pi / 2) < 1e-12


def test_oracle_axis_ratio_inverts_and_sphere_limit():
    for r in [1.0 + 1e-9, 1.5, 2, 5, 10, 20, 100]:
        k = axis_ratio_of_curvature_ratio(r)
        assert abs(curvature_ratio_of_axis_ratio(k) / r - 1) < 1e-12
        # Classical estimate b/a ≈ (A/B)^{2/3} (Johnson, §4.2): within 15 % up to B/A = 20.
        assert abs(k / r ** (-2.0 / 3.0) - 1) < (0.15 if r <= 20 else 0.25)
    E_star = 3.7e7
    for R_star in [1e-3, 0.01, 0.37]:
        for delta in [1e-7, 1e-5, 1e-3 * R_star]:
            A = 0.5 / R_star
            h = hertz_ellipse(A, A, E_star, delta)
            F_sphere = 4.0 / 3.0 * E_star * math.sqrt(R_star) * delta ** 1.5
            assert abs(h["F"] / F_sphere - 1) < 1e-13
            assert abs(h["a"] - math.sqrt(R_star * delta)) < 1e-13 * h["a"]
            # the limit is continuous: B slightly larger than A
            assert abs(hertz_force(A, A * (1 + 1e-9), E_star, delta) / F_sphere - 1) < 1e-8


def _boussinesq_displacement(h, E_star, x0, y0, nth=512, nrho=48):
    """Normal surface displacement at (x0, y0) inside the ellipse under the Hertz pressure
    p = p0 √(1 − x²/a² − y²/b²): u = 1/(π E*) ∫∫ p / r dA, in polar coordinates about the point
    (the 1/r singularity cancels with the Jacobian). Along a ray ρ ↦ (x0 + ρ c, y0 + ρ s) the
    pressure is p0 √(γ (ρ+ − ρ)(ρ − ρ−)); substituting ρ = ρ+ − u² makes the integrand smooth."""
    a, b, p0 = h["a"], h["b"], h["p0"]
    th = np.arange(nth) * (2 * np.pi / nth)  # periodic: trapezoid rule is spectral
    c, s = np.cos(th), np.sin(th)
    gam = c * c / a ** 2 + s * s / b ** 2
    beta = x0 * c / a ** 2 + y0 * s / b ** 2
    q0 = 1 - x0 ** 2 / a ** 2 - y0 ** 2 / b ** 2
    disc = np.sqrt(beta * beta + gam * q0)
    rp, rm = (-beta + disc) / gam, (-beta - disc) / gam
    xg, wg = np.polynomial.legendre.leggauss(nrho)
    um = np.sqrt(rp)[:, None]
    u = 0.5 * (xg[None, :] + 1) * um
    wu = 0.5 * wg[None, :] * um
    f = 2 * u * u * np.sqrt(gam[:, None] * (rp[:, None] - rm[:, None] - u * u))
    inner = np.sum(wu * f, axis=1)
    return p0 / (math.pi * E_star) * np.sum(inner) * (2 * np.pi / nth)


@pytest.mark.parametrize("ratio", [1.0, 2.0, 5.0, 20.0])
def test_oracle_pressure_satisfies_the_contact_condition(ratio):
    """The oracle's ellipse and peak pressure make the surfaces conform: the displacement of the
    Hertz pressure distribution equals δ − A x² − B y² at points inside the ellipse, and the
    pressure integrates to F."""
    E_star, A, delta = 2.5e7, 7.0, 3e-6
    B = ratio * A
    h = hertz_ellipse(A, B, E_star, delta)
    for fx, fy in [(0, 0), (0.5, 0), (0, 0.5), (0.4, -0.3), (-0.7, 0.2)]:
        x0, y0 = fx * h["a"], fy * h["b"]
        u = _boussinesq_displacement(h, E_star, x0, y0)
        assert abs(u - (delta - A * x0 ** 2 - B * y0 ** 2)) < 1e-9 * delta, (fx, fy, u)
    # total force: ∫∫ p dA over the ellipse, x = a ρ cos θ, y = b ρ sin θ, and u = √(1 − ρ²)
    # (ρ dρ = −u du) to remove the square-root edge
    u, w = np.polynomial.legendre.leggauss(16)
    u, w = 0.5 * (u + 1), 0.5 * w
    F = h["p0"] * h["a"] * h["b"] * 2 * np.pi * np.sum(w * u * u)
    assert abs(F / h["F"] - 1) < 1e-13


# ---------------------------------------------------------------------------------------------
# Scenes
# ---------------------------------------------------------------------------------------------

G, NU = 1.0e7, 0.3
E_YOUNG = 2 * G * (1 + NU)
REPORT = []  # rows (case, B/A, δ, F_engine, F_oracle, rel) for the summary
DEPOSITIONS = []  # (kind, n, packing fraction, bed top, contacts, Ek/ΔEp, max rise, final drift)


def _sq_engines():
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Superquadrics_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2(), Ig2_Wall_Superquadrics_SuperquadricsGeom2()],
                        [Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys()], [SuperquadricsLaw2()]),
        NewtonIntegrator(damping=0, gravity=(0, 0, 0)),
    ]
    O.dt = 1e-9


def _hertz_mat(label="m", G_=G, nu=NU):
    m = SuperquadricsMat2(G=G_, nu=nu, density=1000, frictionAngle=0, label=label)
    O.materials.append(m)
    return m


def _quat_axis_angle(axis, angle):
    ax = np.asarray(axis, float)
    ax = ax / np.linalg.norm(ax)
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), ax[0] * s, ax[1] * s, ax[2] * s)


def _rotate(q, v):
    """Rotate v by the unit quaternion q = (w, x, y, z)."""
    w, x, y, z = q
    u = np.array([x, y, z])
    v = np.asarray(v, float)
    return v + 2 * np.cross(u, np.cross(u, v) + w * v)


def _ori_tuple(b):
    q = b.state.ori
    return (q.w, q.x, q.y, q.z)


def _new_ellipsoid(semi, mat, q=None):
    if q is None:
        return su.NewSuperquadrics2(semi[0], semi[1], semi[2], 1.0, 1.0, mat)
    return su.NewSuperquadrics_rot2(semi[0], semi[1], semi[2], 1.0, 1.0, mat, *q)


def _check_orientation(b, q):
    """The body's frame is the one asked for (the shape's axes are those of the constructor)."""
    q = q or (1, 0, 0, 0)
    got = _ori_tuple(b)
    for e in np.eye(3):
        assert np.allclose(_rotate(got, e), _rotate(q, e), atol=1e-12), (got, q)


def _contact(bid):
    ii = O.interactions.withBody(bid)
    assert len(ii) == 1, f"body {bid} has {len(ii)} interactions"
    i = ii[0]
    assert i.isReal
    return i


def _record(case, ratio, delta, F, Fo):
    rel = F / Fo - 1
    REPORT.append((case, ratio, delta, F, Fo, rel))
    return rel


# --- (a) ellipsoid on a wall -----------------------------------------------------------------

WALL_CASES = []
for _r in [1.0, 2.0, 5.0, 10.0, 20.0]:
    # semi-axes: in-plane a_major, a_minor with (a_major/a_minor)² = B/A; normal axis 12 mm
    WALL_CASES.append(("z", _r))
    WALL_CASES.append(("x", _r))


def _wall_scene(axis_label, ratio, delta):
    """Ellipsoid touching the wall z = 0 with the pole of its body axis ``axis_label`` ('z':
    unrotated; 'x': rotated by 90° about y so that body x is along the world normal, and the
    in-plane axes are body y (minor curvature) and body z)."""
    _hertz_mat()
    minor = 0.01
    major = minor * math.sqrt(ratio)
    normal = 0.012
    if axis_label == "z":
        semi, q, axis = (major, minor, normal), None, 2
    else:
        # body x → world z (rotation about y by −90°: x ↦ +z); body y, z in the plane
        semi, q, axis = (normal, major, minor), _quat_axis_angle((0, 1, 0), -math.pi / 2), 0
    b = _new_ellipsoid(semi, "m", q)
    _check_orientation(b, q)
    assert np.allclose(_rotate(q or (1, 0, 0, 0), np.eye(3)[axis]), (0, 0, 1), atol=1e-12)
    b.state.pos = (0.001, -0.002, semi[axis] - delta)
    O.bodies.append(b)
    O.bodies.append(wall(0, axis=2, sense=1, material="m"))
    _sq_engines()
    p0 = np.array(b.state.pos)
    O.step()
    assert np.allclose(np.array(b.state.pos), p0, atol=1e-12, rtol=0)
    i = _contact(b.id)
    kappa = pole_curvatures(semi, axis)
    A, B = sorted(0.5 * k for k in kappa)  # the wall is flat
    return i, A, B


@pytest.mark.parametrize("axis_label,ratio", WALL_CASES)
def test_ellipsoid_on_wall_matches_oracle(axis_label, ratio):
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)  # the wall is a half-space of the same material
    for delta in [2e-6, 2e-5, 2e-4]:
        O.reset()
        i, A, B = _wall_scene(axis_label, ratio, delta)
        assert abs(B / A - ratio) < 1e-12 * ratio
        d = i.geom.penetrationDepth
        assert abs(d / delta - 1) < 1e-6, (d, delta)
        n = np.array(i.geom.normal)
        assert abs(abs(n[2]) - 1) < 1e-9
        F = i.phys.normalForce.norm()
        Fo = hertz_force(A, B, e_star, d)
        rel = _record(f"wall/{axis_label}", ratio, d, F, Fo)
        assert abs(rel) < 0.01, (axis_label, ratio, delta, F, Fo, rel)


# --- (b) two ellipsoids pole to pole ---------------------------------------------------------

PAIR_CASES = [
    # (semi-axes body 1, semi-axes body 2, rotation φ of body 2 about the normal)
    ((0.010, 0.010, 0.010), (0.010, 0.010, 0.010), 0.0),  # spheres: B/A = 1
    ((0.0141421356, 0.010, 0.012), (0.0141421356, 0.010, 0.012), 0.0),  # B/A = 2
    ((0.0223606798, 0.010, 0.012), (0.0223606798, 0.010, 0.012), 0.0),  # B/A = 5
    ((0.0316227766, 0.010, 0.012), (0.0316227766, 0.010, 0.012), 0.0),  # B/A = 10
    ((0.0447213595, 0.010, 0.012), (0.0447213595, 0.010, 0.012), 0.0),  # B/A = 20
    ((0.0447213595, 0.010, 0.012), (0.0447213595, 0.010, 0.012), math.radians(30)),
    ((0.0447213595, 0.010, 0.012), (0.0447213595, 0.010, 0.012), math.radians(60)),
    ((0.0447213595, 0.010, 0.012), (0.0447213595, 0.010, 0.012), math.radians(90)),  # A = B !
    ((0.0316227766, 0.010, 0.012), (0.020, 0.011, 0.009), math.radians(30)),
    ((0.0316227766, 0.010, 0.012), (0.020, 0.011, 0.009), math.radians(90)),
    ((0.0316227766, 0.010, 0.012), (0.015, 0.015, 0.010), math.radians(45)),  # body 2 axisymmetric
]


def _pair_scene(s1, s2, phi, delta, tilt=None):
    """Body 1 at the origin touching body 2 pole (+z of 1) to pole (−z of 2); body 2 rotated by
    φ about the common z axis. ``tilt``: an extra rotation applied to the whole scene (both
    orientations and positions), so that the normal is oblique in the world frame."""
    _hertz_mat()
    q2 = _quat_axis_angle((0, 0, 1), phi)
    gap = s1[2] + s2[2] - delta
    p1, p2 = np.zeros(3), np.array([0, 0, gap])
    q1 = (1.0, 0.0, 0.0, 0.0)
    if tilt is not None:
        p2 = _rotate(tilt, p2)
        q1 = tilt
        q2 = _qmul(tilt, q2)
    b1 = _new_ellipsoid(s1, "m", q1)
    b2 = _new_ellipsoid(s2, "m", q2)
    _check_orientation(b1, q1)
    _check_orientation(b2, q2)
    b1.state.pos = tuple(p1 + [0.003, 0.001, -0.002])
    b2.state.pos = tuple(p2 + [0.003, 0.001, -0.002])
    O.bodies.append(b1)
    O.bodies.append(b2)
    _sq_engines()
    O.step()
    i = _contact(b1.id)
    k1 = pole_curvatures(s1, 2)  # (κ along body x, κ along body y)
    k2 = pole_curvatures(s2, 2)
    A, B = relative_curvatures(k1[0], k1[1], k2[0], k2[1], phi)
    return i, A, B


def _qmul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw)


@pytest.mark.parametrize("s1,s2,phi", PAIR_CASES)
def test_ellipsoid_pair_pole_to_pole_matches_oracle(s1, s2, phi):
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    for delta in [4e-6, 4e-5]:
        O.reset()
        i, A, B = _pair_scene(s1, s2, phi, delta)
        d = i.geom.penetrationDepth
        assert abs(d / delta - 1) < 1e-4, (d, delta)
        F = i.phys.normalForce.norm()
        Fo = hertz_force(A, B, e_star, d)
        rel = _record(f"pair φ={math.degrees(phi):.0f}°", B / A, d, F, Fo)
        assert abs(rel) < 0.01, (s1, s2, math.degrees(phi), delta, A, B, F, Fo, rel)


@pytest.mark.parametrize("phi", [0.0, math.radians(30), math.radians(90)])
def test_ellipsoid_pair_with_oblique_normal(phi):
    """The same pole-to-pole pairs with the whole scene rotated (the contact normal and the
    principal directions are then oblique to the world axes)."""
    s1 = s2 = (0.0447213595, 0.010, 0.012)
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    tilt = _quat_axis_angle((1, 2, 3), 0.9)
    delta = 4e-5
    i, A, B = _pair_scene(s1, s2, phi, delta, tilt=tilt)
    n = np.array(i.geom.normal)
    assert abs(abs(n @ _rotate(tilt, (0, 0, 1))) - 1) < 1e-6
    d = i.geom.penetrationDepth
    F = i.phys.normalForce.norm()
    Fo = hertz_force(A, B, e_star, d)
    rel = _record(f"pair tilted φ={math.degrees(phi):.0f}°", B / A, d, F, Fo)
    assert abs(rel) < 0.01, (math.degrees(phi), A, B, F, Fo, rel)


# --- (a', b') contacts away from the poles -----------------------------------------------------


def _rotation_matrix(q):
    return np.column_stack([_rotate(q, e) for e in np.eye(3)])


def ellipsoid_support_curvatures(semi, q, n):
    """Principal curvatures and (world) directions of the ellipsoid x^T M x = 1 (M = diag(1/a²)),
    orientation q, at the point where its outward normal is the world unit vector n.

    The point is p = M⁻¹ν / √(νᵀ M⁻¹ ν) (ν = n in the body frame); the shape operator of the
    implicit surface is P (∇²F) P / |∇F| with F = xᵀMx, P = I − ννᵀ; its two non-zero
    eigenvalues are the principal curvatures."""
    R = _rotation_matrix(q)
    nu = R.T @ np.asarray(n, float)
    M = np.diag(1.0 / np.asarray(semi, float) ** 2)
    Minv = np.linalg.inv(M)
    p = Minv @ nu / math.sqrt(nu @ Minv @ nu)
    grad = 2 * M @ p
    assert np.allclose(grad / np.linalg.norm(grad), nu, atol=1e-12)
    P = np.eye(3) - np.outer(nu, nu)
    S = P @ (2 * M) @ P / np.linalg.norm(grad)
    w, V = np.linalg.eigh(S)
    order = np.argsort(np.abs(V.T @ nu))  # the two tangent eigenvectors first (ν has eigenvalue 0)
    (i1, i2) = sorted(order[:2], key=lambda i: w[i])
    return (w[i1], R @ V[:, i1]), (w[i2], R @ V[:, i2]), R @ p


def _random_quat(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return tuple(q)


@pytest.mark.parametrize("seed", range(4))
def test_tilted_ellipsoid_on_wall_matches_oracle(seed):
    """A randomly oriented ellipsoid on the wall: the contact is at the point whose normal is −z,
    away from any pole; its curvatures from the implicit-surface shape operator."""
    rng = np.random.default_rng(seed)
    semi = (0.03, 0.015, 0.01)
    q = _random_quat(rng)
    (k1, _), (k2, _), p = ellipsoid_support_curvatures(semi, q, (0, 0, -1))
    delta = 3e-5
    _hertz_mat()
    b = _new_ellipsoid(semi, "m", q)
    _check_orientation(b, q)
    b.state.pos = (0.0, 0.0, -p[2] - delta)
    O.bodies.append(b)
    O.bodies.append(wall(0, axis=2, sense=1, material="m"))
    _sq_engines()
    O.step()
    i = _contact(b.id)
    d = i.geom.penetrationDepth
    assert abs(d / delta - 1) < 1e-6, (d, delta)
    A, B = 0.5 * k1, 0.5 * k2
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    F = i.phys.normalForce.norm()
    Fo = hertz_force(A, B, e_star, d)
    rel = _record(f"wall tilted #{seed}", B / A, d, F, Fo)
    assert abs(rel) < 0.01, (seed, A, B, F, Fo, rel)


@pytest.mark.parametrize("seed", range(6))
def test_random_ellipsoid_pair_matches_oracle(seed):
    """Two randomly oriented ellipsoids touching at general points: with the engine's normal n,
    the contact points are the points of normal +n on body 1 and −n on body 2; their principal
    curvatures and directions (shape operator) give A, B by Johnson's formula with the angle
    between the directions of κ1' and κ2'."""
    rng = np.random.default_rng(100 + seed)
    s1, s2 = (0.03, 0.015, 0.01), (0.02, 0.012, 0.009)
    q1, q2 = _random_quat(rng), _random_quat(rng)
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    # the points of normal +u on body 1 and −u on body 2 are made to overlap by δ0 along u:
    # u is then the common normal (to O(δ0/R))
    _, _, p1 = ellipsoid_support_curvatures(s1, q1, u)
    _, _, p2 = ellipsoid_support_curvatures(s2, q2, -u)
    delta0 = 2e-5
    shift = p1 - p2 - delta0 * u
    c1 = np.array([0.001, 0.002, 0.003])
    _hertz_mat()
    b1, b2 = _new_ellipsoid(s1, "m", q1), _new_ellipsoid(s2, "m", q2)
    b1.state.pos = tuple(c1)
    b2.state.pos = tuple(c1 + shift)
    O.bodies.append(b1)
    O.bodies.append(b2)
    _sq_engines()
    O.step()
    i = _contact(b1.id)
    n = np.array(i.geom.normal)
    n /= np.linalg.norm(n)
    if n @ (np.array(b2.state.pos) - np.array(b1.state.pos)) < 0:
        n = -n
    (k1a, d1a), (k1b, _), x1 = ellipsoid_support_curvatures(s1, q1, n)
    (k2a, d2a), (k2b, _), x2 = ellipsoid_support_curvatures(s2, q2, -n)
    # the depth the engine reports is the overlap of the two surfaces along its normal
    assert n @ u > 1 - 1e-3, (n, u)
    depth_geom = ((c1 + x1) - (c1 + shift + x2)) @ n
    d = i.geom.penetrationDepth
    assert abs(d / depth_geom - 1) < 1e-3, (d, depth_geom)
    phi = math.acos(min(1.0, abs(d1a @ d2a)))
    A, B = relative_curvatures(k1a, k1b, k2a, k2b, phi)
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    F = i.phys.normalForce.norm()
    Fo = hertz_force(A, B, e_star, d)
    rel = _record(f"pair random #{seed}", B / A, d, F, Fo)
    assert abs(rel) < 0.01, (seed, A, B, d, F, Fo, rel)


# --- (c) the sphere limit -------------------------------------------------------------------


def _sphere_pair_force(kind, R1, R2, delta, direction):
    """Force between two spheres of radii R1, R2 (R2 = None: against the wall z = 0) overlapping
    by δ along ``direction``; ``kind``: 'sq' (superellipsoids ε = 1, Hertz–Mindlin of
    SuperquadricsMat2) or 'sphere' (Sphere bodies, FrictMat, Ip2_FrictMat_FrictMat_MindlinPhys)."""
    n = np.asarray(direction, float)
    n = n / np.linalg.norm(n)
    if kind == "sq":
        _hertz_mat()
        _sq_engines()
    else:
        O.materials.append(FrictMat(young=E_YOUNG, poisson=NU, density=1000, frictionAngle=0, label="m"))
        O.engines = [
            ForceResetter(),
            InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                            [Ip2_FrictMat_FrictMat_MindlinPhys()], [Law2_ScGeom_MindlinPhys_Mindlin()]),
            NewtonIntegrator(damping=0, gravity=(0, 0, 0)),
        ]
        O.dt = 1e-9

    def body(center, R):
        if kind == "sq":
            b = su.NewSuperquadrics2(R, R, R, 1.0, 1.0, "m")
            b.state.pos = tuple(center)
            return b
        return sphere(tuple(center), R, material="m")

    c1 = np.array([0.002, -0.001, 0.0005])
    if R2 is None:
        b1 = body((0.002, -0.001, R1 - delta), R1)
        O.bodies.append(b1)
        O.bodies.append(wall(0, axis=2, sense=1, material="m"))
    else:
        b1 = body(c1, R1)
        O.bodies.append(b1)
        O.bodies.append(body(c1 + (R1 + R2 - delta) * n, R2))
    O.step()
    i = _contact(b1.id)
    return i.phys.normalForce.norm(), i.geom.penetrationDepth


SPHERE_CASES = [
    (0.01, 0.01, (0, 0, 1)),
    (0.01, 0.01, (1, 0, 0)),
    (0.01, 0.004, (0, 0, 1)),
    (0.01, 0.01, (1, 1, 1)),
    (0.01, 0.006, (0.3, -0.5, 0.8)),
    (0.01, None, (0, 0, 1)),  # against the wall: R* = R
]


@pytest.mark.parametrize("R1,R2,direction", SPHERE_CASES)
def test_spherical_superellipsoids_equal_the_sphere_law(R1, R2, direction):
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    R_star = R1 if R2 is None else R1 * R2 / (R1 + R2)
    kno = 4.0 / 3.0 * e_star * math.sqrt(R_star)
    for delta in [1e-6, 3e-5]:
        out = {}
        for kind in ("sq", "sphere"):
            O.reset()
            F, d = _sphere_pair_force(kind, R1, R2, delta, direction)
            assert abs(d / delta - 1) < 1e-6, (kind, d, delta)
            out[kind] = (F, d)
            rel = F / (kno * d ** 1.5) - 1
            if kind == "sq":
                _record("sphere-limit sq" + (" wall" if R2 is None else ""), 1.0, d, F, kno * d ** 1.5)
            assert abs(rel) < 1e-9, (kind, R1, R2, direction, delta, F, kno * d ** 1.5, rel)
        # and the oracle's sphere limit
        F_sq, d_sq = out["sq"]
        A = 0.5 / R_star
        assert abs(F_sq / hertz_force(A, A, e_star, d_sq) - 1) < 1e-9


# --- the documented curvature clamp ---------------------------------------------------------


def _superellipsoid_volume(a, b, c, eps):
    """Volume of |x/a|^{2/ε} + |y/b|^{2/ε} + |z/c|^{2/ε} = 1 (equal squareness):
    2abc ε² B(ε/2 + 1, ε) B(ε/2, ε/2)."""
    beta = lambda x, y: math.gamma(x) * math.gamma(y) / math.gamma(x + y)
    return 2 * a * b * c * eps * eps * beta(eps / 2 + 1, eps) * beta(eps / 2, eps / 2)


@pytest.mark.parametrize("eps", [0.5, 0.7, 1.5, 1.8])
def test_flat_and_pointed_poles_follow_the_clamp(eps):
    """At the pole of a superellipsoid with ε < 1 both curvatures vanish, with ε > 1 they are
    infinite; the model clamps each radius of curvature to [r_eq/100, 100 r_eq] (r_eq: radius of
    the sphere of equal volume), so the pole contacts the wall as a sphere of radius 100 r_eq
    (flat) or r_eq/100 (pointed)."""
    semi = (0.02, 0.015, 0.01)
    _hertz_mat()
    b = su.NewSuperquadrics2(*semi, eps, eps, "m")
    V = _superellipsoid_volume(*semi, eps)
    assert abs(b.shape.getVolume() / V - 1) < 1e-12
    r_eq = (3 * V / (4 * math.pi)) ** (1 / 3)
    delta = 1e-5
    b.state.pos = (0, 0, semi[2] - delta)
    O.bodies.append(b)
    O.bodies.append(wall(0, axis=2, sense=1, material="m"))
    _sq_engines()
    O.step()
    i = _contact(b.id)
    d = i.geom.penetrationDepth
    assert abs(d / delta - 1) < 1e-6
    R_star = 100 * r_eq if eps < 1 else r_eq / 100
    e_star = e_star_of(E_YOUNG, NU, E_YOUNG, NU)
    F = i.phys.normalForce.norm()
    Fo = hertz_force(0.5 / R_star, 0.5 / R_star, e_star, d)
    rel = _record(f"clamp eps={eps}", 1.0, d, F, Fo)
    assert abs(rel) < 1e-9, (eps, F, Fo)


# ---------------------------------------------------------------------------------------------
# A small deposition with the Hertz–Mindlin law
# ---------------------------------------------------------------------------------------------

BOX = 0.06


def _deposit(kind, nsteps=20000, chunk=250):
    """45 randomly oriented superellipsoids (ε = 0.8, 1.2) or poly-superellipsoids dropped from a
    grid into a 6 cm box of walls under gravity: Hertz–Mindlin with friction 0.4, contact
    damping βn = βs = 0.3, local damping 0.2. Returns the energy history and the final state."""
    su.setSeed(1)
    kw = dict(G=1e6, nu=0.3, density=1000, frictionAngle=0.4, betan=0.3, betas=0.3, label="m",
              Kn=2000, Ks=1400)  # Kn, Ks: only for the time-step estimate (not used by Hertz)
    O.materials.append(SuperquadricsMat2(**kw) if kind == "sq" else PolySuperellipsoidMat2(**kw))
    for ax in range(2):
        O.bodies.append(wall(0, axis=ax, sense=1, material="m"))
        O.bodies.append(wall(BOX, axis=ax, sense=-1, material="m"))
    O.bodies.append(wall(0, axis=2, sense=1, material="m"))
    rng = np.random.default_rng(3)
    ids = []
    for k in range(5):
        for j in range(3):
            for i in range(3):
                if kind == "sq":
                    b = su.NewSuperquadrics2(0.008, 0.006, 0.0045, 0.8, 1.2, "m", rotate=True)
                else:
                    b = su.NewPolySuperellipsoid([0.8, 1.2], [0.008, 0.005, 0.006, 0.005, 0.0045, 0.004], "m",
                                                 rotate=True)
                b.state.pos = (0.012 + 0.018 * i + 0.001 * rng.random(), 0.012 + 0.018 * j + 0.001 * rng.random(),
                               0.012 + 0.018 * k)
                ids.append(O.bodies.append(b))
    if kind == "sq":
        bo = Bo1_Superquadrics_Aabb()
        geoms = [Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2(), Ig2_Wall_Superquadrics_SuperquadricsGeom2()]
        phys, laws = [Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys()], [SuperquadricsLaw2()]
    else:
        bo = Bo1_PolySuperellipsoid_Aabb()
        geoms = [Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(),
                 Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom()]
        phys, laws = [Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys()], [PolySuperellipsoidLaw2()]
    O.engines = [ForceResetter(), InsertionSortCollider([bo, Bo1_Wall_Aabb()], verletDist=0.001),
                 InteractionLoop(geoms, phys, laws), NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81))]
    O.dt = 2e-5
    O.trackEnergy = True
    e0 = O.energy
    totals = [e0.total()]
    for _ in range(nsteps // chunk):
        O.run(chunk, True)
        totals.append(O.energy.total())
    return ids, e0, O.energy, np.array(totals)


def _all_finite():
    for b in O.bodies:
        for v in (b.state.pos, b.state.vel, b.state.angVel):
            assert all(math.isfinite(x) for x in v), (b.id, v)
        q = _ori_tuple(b)
        assert all(math.isfinite(x) for x in q) and abs(sum(x * x for x in q) - 1) < 1e-9, (b.id, q)
    n = 0
    for i in O.interactions:
        if not i.isReal:
            continue
        n += 1
        assert math.isfinite(i.geom.penetrationDepth)
        for v in (i.phys.normalForce, i.phys.shearForce, i.geom.normal, i.geom.contactPoint):
            assert all(math.isfinite(x) for x in v), (i.id1, i.id2, v)
        assert math.isfinite(i.phys.kn) and math.isfinite(i.phys.ks)
    return n


@pytest.mark.parametrize("kind", ["sq", "poly"])
def test_hertz_deposition_settles_without_energy_gain(kind):
    ids, e0, e, totals = _deposit(kind)
    assert all(math.isfinite(x) for x in totals)
    assert all(math.isfinite(v) for v in e.values()), e.items()
    ncontacts = _all_finite()
    assert ncontacts > len(ids)  # a bed, not a gas
    # The sum of the energies and of what was dissipated never rises above a previous value by
    # more than the integration error (the linear law in the same deposition: < 4e-6 J, 2e-4 of
    # the total).
    tol = 5e-4 * abs(totals[0])
    rise = np.max(totals - np.minimum.accumulate(totals))
    assert rise < tol, (rise, tol)
    # Settled: little kinetic energy left compared with the potential energy released.
    lost = e0["gravPotential"] - e["gravPotential"]
    kin = e["kinTrans"] + e["kinRot"]
    assert lost > 0.5 * e0["gravPotential"] and kin < 2e-3 * lost, (kin, lost)
    # All particles in the box, resting on the floor or on each other.
    top = 0.0
    for i in ids:
        b = O.bodies[i]
        p = np.array(b.state.pos)
        assert np.all(p[:2] > 0) and np.all(p[:2] < BOX) and 0 < p[2] < 0.06, (i, p)
        top = max(top, b.shape.support((0, 0, 1))[2])
    phi = sum(O.bodies[i].shape.getVolume() for i in ids) / (BOX * BOX * top)
    DEPOSITIONS.append((kind, len(ids), phi, top, ncontacts, kin / lost, rise / totals[0],
                        (totals[-1] - totals[0]) / totals[0]))


def test_print_report():
    """Not a check: prints the table of the cases run above (shown with ``-s``)."""
    print("\n%-24s %7s %11s %13s %13s %11s" % ("case", "B/A", "delta", "F_engine", "F_oracle", "rel.err"))
    for c, r, d, F, Fo, rel in REPORT:
        print("%-24s %7.3f %11.4e %13.6e %13.6e %11.3e" % (c, r, d, F, Fo, rel))
    for kind, n, phi, top, nc, ek, rise, drift in DEPOSITIONS:
        print(f"deposition {kind}: {n} bodies, packing fraction {phi:.4f} (bed top {top:.4f} m), {nc} contacts, "
              f"Ek/ΔEp = {ek:.1e}, max rise of the energy sum {rise:.1e}, final drift {drift:+.2e} (of the total)")
