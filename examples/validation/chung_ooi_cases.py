"""Shared setup of the Chung & Ooi (2011) benchmark (Granular Matter 13:643-656): materials, one
impact runner, the Hertz formulas and the rigid-body sliding limits. Used by
``examples/validation/chung_ooi.py`` (all eight tests, full parameter sets, CSV + PNG) and by
``tests/python/test_chung_ooi.py`` (subsets, assertions).

Scene (the same for every test)
-------------------------------
- Normal direction z. Sphere 1 (the projectile) is above, its centre at ``z = R1 + gap``, moving
  towards ``-z`` at ``vn``. The target is either a wall ``z = 0`` (``wall(0, axis=2, sense=1)``)
  or sphere 2 centred at ``z = -R2`` (moving towards ``+z`` at ``vn2``). ``gap = vrel dt / 2``:
  contact starts half a step after ``t = 0``, at the known time ``gap / vrel``.
- Rigid plane: the wall has a material with ``young = 1e30`` (ν = 0), which the Hertz–Mindlin law
  treats as adding no compliance: ``1/E* = (1-ν²)/E``, ``1/G* = (2-ν)/G`` of the sphere alone,
  ``R* = R``.
- Tangential direction +y, spin about +x. With the contact point of sphere 1 at ``r = (0,0,-R1)``,
  ``v + ω × r`` has the y component ``v_y + R1 ω_x``: so the scalar ``vt = vel[1]``,
  ``w = angVel[0]`` follow the convention of the paper (and of the md file's test 4/5/6 formulas)
  that the slip velocity of the contact point is ``vt + R w``; a spin ``w > 0`` without ``vt``
  makes the contact slip towards +y, friction pushes sphere 1 towards -y and reduces ``w``.
  For sphere 2 (contact point at ``(0,0,+R2)``) the contact point's velocity is ``v_y - R2 ω_x``.
- Gravity off, ``NewtonIntegrator(damping=0)``. Friction ``frictionAngle = atan(μ)`` on both
  materials. Damping: ``Ip2_FrictMat_FrictMat_MindlinPhys(en=e)`` (the law's exact e→βn map for a
  Hertzian contact) and no tangential damping (``es`` not given, materials' ``betas = 0``):
  Chung & Ooi give one e and damp the normal direction only; a tangential dashpot would also act
  while sticking and change the sticking-regime results, not the sliding limits.
"""
import math

from sudodem import (
    O, FrictMat, sphere, wall,
    ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator,
    Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
    Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
)

# Materials (E [Pa], ν, ρ [kg/m³]) as the md file lists them per test.
GLASS = (4.8e10, 0.20, 2800.0)
LIMESTONE = (2.0e10, 0.25, 2500.0)
AL_T2 = (7.0e10, 0.30, 2699.0)  # aluminium alloy of test 2
MG = (4.0e10, 0.35, 1800.0)
AL2O3 = (3.8e11, 0.23, 4000.0)
CAST_IRON = (1.0e11, 0.25, 7000.0)
AL = (7.0e10, 0.33, 2700.0)  # aluminium alloy of tests 4, 6, 7, 8
STEEL = (2.08e11, 0.30, 7850.0)
PE = (1.0e9, 0.40, 1400.0)
NYLON = (2.5e9, 0.40, 1000.0)
COPPER = (1.2e11, 0.35, 8900.0)
RIGID_E = 1e30


def mass(R, rho):
    return 4.0 / 3.0 * math.pi * R**3 * rho


# ----------------------------------------------------------------------------------------------
# Hertz theory (md file formulas)
# ----------------------------------------------------------------------------------------------
def hertz(Es, Rs, ms, v):
    """δmax, Fmax, tc of an elastic Hertz impact at relative speed v (md file formulas)."""
    dmax = (15.0 * ms * v**2 / (16.0 * Es * math.sqrt(Rs))) ** 0.4
    fmax = 4.0 / 3.0 * Es * math.sqrt(Rs) * dmax**1.5
    tc = 2.868 * (ms**2 / (Rs * Es**2 * v)) ** 0.2
    return dict(dmax=dmax, fmax=fmax, tc=tc, kno=4.0 / 3.0 * Es * math.sqrt(Rs), ms=ms)


def hertz_pair(mat, R, v_rel):
    """Two identical spheres: E* = E/(2(1-ν²)), R* = R/2, m* = m/2."""
    E, nu, rho = mat
    return hertz(E / (2 * (1 - nu**2)), R / 2, mass(R, rho) / 2, v_rel)


def hertz_plane(mat, R, v):
    """Sphere on a rigid plane: E* = E/(1-ν²), R* = R, m* = m."""
    E, nu, rho = mat
    return hertz(E / (1 - nu**2), R, mass(R, rho), v)


def hertz_curve(h, v, n=4000):
    """The undamped Hertz impact m* δ'' = -kno δ^1.5, δ(0)=0, δ'(0)=v, by RK4 over [0, tc]:
    arrays (t, δ, F) for the force-time plot."""
    ms, k = h["ms"], h["kno"]
    dt = 1.05 * h["tc"] / n

    def acc(x):
        return -k * max(x, 0.0) ** 1.5 / ms

    t, x, u = 0.0, 0.0, v
    ts, xs = [0.0], [0.0]
    for _ in range(n):
        k1x, k1u = u, acc(x)
        k2x, k2u = u + 0.5 * dt * k1u, acc(x + 0.5 * dt * k1x)
        k3x, k3u = u + 0.5 * dt * k2u, acc(x + 0.5 * dt * k2x)
        k4x, k4u = u + dt * k3u, acc(x + dt * k3x)
        x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        u += dt / 6 * (k1u + 2 * k2u + 2 * k3u + k4u)
        t += dt
        if x < 0:
            break
        ts.append(t)
        xs.append(x)
    fs = [k * xx**1.5 for xx in xs]
    return ts, xs, fs


# ----------------------------------------------------------------------------------------------
# Rigid-body sliding limits (md file formulas; a = μ(1+e) v_n is the tangential velocity change
# of a contact sliding throughout the impact: tangential impulse μ × normal impulse m(1+e)v_n)
# ----------------------------------------------------------------------------------------------
def t4_limits(theta_deg, mu, e, v, R):
    th = math.radians(theta_deg)
    return dict(
        et=1 - mu * (1 + e) / math.tan(th),
        w=-2.5 * mu * (1 + e) * v * math.cos(th) / R,
        angle=math.degrees(math.atan((math.tan(th) - 3.5 * mu * (1 + e)) / e)),
    )


def t5_limits(psi1):
    """e = 1: ψ2 = ψ1 - 7, -Rω'/(μ vn) = +5 in the convention slip = vt + Rω (the md file's
    '→ -5' is the opposite spin sign: its own test-4 formula ω' = -2.5 μ(1+e) v cosθ / R gives
    -Rω'/(μ vn) = +5 for e = 1)."""
    return dict(psi2=psi1 - 7.0, spin=5.0)


def t6_limits(w0, mu, e, vn, R):
    """Spin ω0 > 0 (slip +Rω0), vt = 0: β_sl = 3.5 μ(1+e) vn/(Rω0) - 1 (md file); rebound angle
    (vt' + Rω')/vn' = (Rω0/vn - 3.5 μ(1+e))/e. The md file writes the latter as
    (-3.5 μ(1+e) - Rω0/vn)/e, which cannot hold together with its β formula (both define
    vt' + Rω' of the same impact); the physical one is used."""
    return dict(
        beta=3.5 * mu * (1 + e) * vn / (R * w0) - 1.0,
        angle=(R * w0 / vn - 3.5 * mu * (1 + e)) / e,
    )


def t7_limits(w0, mu, e, v, R):
    """Two identical spheres, each at speed v towards the other, the same spin vector ω0 (their
    surfaces at the contact move at ±Rω0, relative slip 2Rω0). Sliding throughout (2Rω0 > 7 μ(1+e)
    v): each sphere's tangential COM speed μ(1+e)v (sphere 1 towards -y, sphere 2 towards +y) and
    both spins reduced to ω0 - 2.5 μ(1+e) v / R. Rigid-body sticking (2Rω0 < 7 μ(1+e) v): rolling
    at the end, vt' = ∓2Rω0/7, ω' = 2ω0/7."""
    a = mu * (1 + e) * v
    slide = 2 * R * w0 >= 7 * a
    return dict(
        vt=a if slide else 2 * R * w0 / 7,
        w=w0 - 2.5 * a / R if slide else 2 * w0 / 7,
        sliding=slide,
    )


def rigid4(theta_deg, mu, e, v, R):
    """Rigid body with Coulomb friction and no tangential compliance (for the plots): the sliding
    limit while tanθ ≥ 3.5 μ(1+e), else rolling at the end (e_t = 5/7, ω' = -5 vt/(7R), angle 0)."""
    th = math.radians(theta_deg)
    if math.tan(th) >= 3.5 * mu * (1 + e):
        return t4_limits(theta_deg, mu, e, v, R)
    return dict(et=5 / 7, w=-5 * v * math.sin(th) / (7 * R), angle=0.0)


def rigid5(psi1):
    """e = 1 rigid body: sliding for ψ1 ≥ 7, else rolling (ψ2 = 0, -Rω'/(μ vn) = 5ψ1/7)."""
    return t5_limits(psi1) if psi1 >= 7 else dict(psi2=0.0, spin=5 * psi1 / 7)


def rigid6(w0, mu, e, vn, R):
    """Rigid body: sliding for Rω0 ≥ 3.5 μ(1+e) vn, else rolling (β = 0, angle 0)."""
    if R * w0 >= 3.5 * mu * (1 + e) * vn:
        return t6_limits(w0, mu, e, vn, R)
    return dict(beta=0.0, angle=0.0)


# ----------------------------------------------------------------------------------------------
# The runner
# ----------------------------------------------------------------------------------------------
def impact(mat1, R1, vn, vt=0.0, w=0.0, mu=0.0, e=1.0, dt=1e-8, target=None, record=False,
           max_steps=2_000_000):
    """One impact on a fresh scene; returns a dict of results.

    ``mat1``: (E, ν, ρ) of sphere 1, radius ``R1``, normal approach speed ``vn`` (> 0, towards
    the target), tangential velocity ``vt`` (+y) and spin ``w`` (about +x). ``target``: None
    (rigid wall z = 0) or dict(mat=(E, ν, ρ), R=R2, vn=speed towards sphere 1, vt=..., w=...).
    ``e``: restitution given to the Ip2 functor (``en``; 1: no damping).

    Run step by step until the overlap computed from the positions is negative again after the
    contact, i.e. until the forces are zero for good. Sampled at every step: overlap δ (from the
    positions, 2 R - distance / R - z), the contact's normal force magnitude, whether it slides.
    The force of a step is computed from the positions at the step's start, so each force sample
    is paired with the overlap before the step.
    """
    O.reset()
    mu_angle = math.atan(mu)
    E1, nu1, rho1 = mat1
    O.materials.append(FrictMat(young=E1, poisson=nu1, density=rho1, frictionAngle=mu_angle, label="m1"))
    vn2 = 0.0
    if target is None:
        O.materials.append(FrictMat(young=RIGID_E, poisson=0.0, density=rho1, frictionAngle=mu_angle,
                                    label="rigid"))
        O.bodies.append(wall(0, axis=2, sense=1, material="rigid"))
        R2 = None
    else:
        E2, nu2, rho2 = target["mat"]
        O.materials.append(FrictMat(young=E2, poisson=nu2, density=rho2, frictionAngle=mu_angle, label="m2"))
        R2 = target["R"]
        vn2 = target.get("vn", 0.0)
        b2 = O.bodies.append(sphere((0, 0, -R2), R2, material="m2"))
        O.bodies[b2].state.vel = (0, target.get("vt", 0.0), vn2)
        O.bodies[b2].state.angVel = (target.get("w", 0.0), 0, 0)
    vrel = vn + vn2
    gap = 0.5 * vrel * dt
    b1 = O.bodies.append(sphere((0, 0, R1 + gap), R1, material="m1"))
    s1 = O.bodies[b1].state
    s1.vel = (0, vt, -vn)
    s1.angVel = (w, 0, 0)
    s2 = None if target is None else O.bodies[b2].state
    ip2 = Ip2_FrictMat_FrictMat_MindlinPhys(en=e) if e < 1.0 else Ip2_FrictMat_FrictMat_MindlinPhys()
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [ip2],
                        [Law2_ScGeom_MindlinPhys_Mindlin()]),
        NewtonIntegrator(damping=0, gravity=(0, 0, 0)),
    ]
    O.dt = dt

    def overlap():
        if s2 is None:
            return R1 - s1.pos[2]
        return R1 + R2 - (s1.pos - s2.pos).norm()

    ts, ds, fs = [], [], []
    dmax = fmax = 0.0
    n_contact = n_sliding = 0
    started = False
    t_end = None
    for _ in range(max_steps):
        t0, d0 = O.time, overlap()
        O.run(1, True)
        ii = O.interactions.withBody(b1)
        f = 0.0
        if ii:
            f = ii[0].phys.normalForce.norm()
            if d0 > 0:
                n_contact += 1
                n_sliding += bool(ii[0].phys.isSliding)
        if d0 > 0:
            started = True
        dmax = max(dmax, d0)
        fmax = max(fmax, f)
        if record:
            ts.append(t0)
            ds.append(d0)
            fs.append(f)
        d1 = overlap()
        if started and d1 <= 0:
            # last sample with δ > 0 is d0 at t0; the crossing, linearly interpolated.
            t_end = t0 + dt * d0 / (d0 - d1)
            break
    else:
        raise RuntimeError("impact did not end within max_steps")
    t_start = gap / vrel
    out = dict(
        dmax=dmax, fmax=fmax, tc=t_end - t_start, steps=len(ts) if record else None,
        vt=s1.vel[1], vn=s1.vel[2], w=s1.angVel[0],  # sphere 1 after; vn > 0: moving away
        slide_frac=n_sliding / max(n_contact, 1), n_contact=n_contact,
    )
    if s2 is not None:
        out.update(vt2=s2.vel[1], vn2=-s2.vel[2], w2=s2.angVel[0])  # vn2 > 0: moving away
    if record:
        out.update(t=[t - t_start for t in ts], d=ds, f=fs)
    return out


# ----------------------------------------------------------------------------------------------
# The eight tests: one function per test and case, returning per-case dicts (what the CSV rows
# hold). Time steps: md values where given, else ≥ ~400 steps per contact.
# ----------------------------------------------------------------------------------------------
T1_DT = 1e-7   # md value; tc ≈ 40-54 µs: 400-540 steps per contact
T2_DT = 2e-7   # not given in the md; tc ≈ 0.73-0.77 ms: ≈ 3700 steps per contact
T3_DT = 1e-8   # md value; tc ≈ 6-13 µs
T4_DT = 1e-8   # as test 3 (same sphere size); tc ≥ 6 µs
T5_DT = 1e-10  # md value; tc ≈ 38 ns (steel), 157 ns (PE)
T6_DT = 5e-7   # md value; tc ≈ 0.73 ms (Al), 1.8 ms (nylon)
T7_DT = 5e-7   # as test 6
T8_DT = 5e-7   # as test 6


def run1(mat, record=False):
    R, v = 0.010, 10.0
    r = impact(mat, R, vn=v, mu=0.35, e=1.0, dt=T1_DT, record=record,
               target=dict(mat=mat, R=R, vn=v))
    r["theory"] = hertz_pair(mat, R, 2 * v)
    r["v_rel"] = 2 * v
    return r


def run2(mat, record=False):
    R, v = 0.10, 0.2
    r = impact(mat, R, vn=v, mu=0.0, e=1.0, dt=T2_DT, record=record)
    r["theory"] = hertz_plane(mat, R, v)
    r["v_rel"] = v
    return r


def run3(mat, e):
    R, v = 0.0025, 3.9
    r = impact(mat, R, vn=v, mu=0.0, e=e, dt=T3_DT)
    r["e_in"] = e
    r["e_meas"] = r["vn"] / v
    return r


T4_MU, T4_E, T4_V, T4_R = 0.092, 0.98, 3.9, 0.0025


def run4(mat, theta_deg):
    th = math.radians(theta_deg)
    vn, vt = T4_V * math.cos(th), T4_V * math.sin(th)
    r = impact(mat, T4_R, vn=vn, vt=vt, mu=T4_MU, e=T4_E, dt=T4_DT)
    r.update(theta=theta_deg, et=r["vt"] / vt, w_out=r["w"],
             angle=math.degrees(math.atan2(r["vt"] + T4_R * r["w"], r["vn"])),
             limit=t4_limits(theta_deg, T4_MU, T4_E, T4_V, T4_R), vn_in=vn, vt_in=vt)
    return r


T5_MU, T5_VN, T5_R = 0.3, 5.0, 1e-5


def run5(mat, vt):
    r = impact(mat, T5_R, vn=T5_VN, vt=vt, mu=T5_MU, e=1.0, dt=T5_DT)
    psi1 = vt / (T5_MU * T5_VN)
    r.update(vt_in=vt, psi1=psi1, psi2=(r["vt"] + T5_R * r["w"]) / (T5_MU * r["vn"]),
             spin=-T5_R * r["w"] / (T5_MU * T5_VN), limit=t5_limits(psi1))
    return r


T6_MU, T6_E, T6_VN, T6_R = 0.4, 0.5, 0.2, 0.10


def _spin_outputs(r, w0, R, vn):
    s = r["vt"] + R * r["w"]
    r.update(w0=w0, x=R * w0 / vn, beta=-s / (R * w0), angle=s / r["vn"])
    return r


def run6(mat, w0):
    r = impact(mat, T6_R, vn=T6_VN, w=w0, mu=T6_MU, e=T6_E, dt=T6_DT)
    _spin_outputs(r, w0, T6_R, T6_VN)
    r["limit"] = t6_limits(w0, T6_MU, T6_E, T6_VN, T6_R)
    return r


T7_MU, T7_E, T7_V, T7_R = 0.4, 0.5, 0.2, 0.10


def run7(mat, w0):
    r = impact(mat, T7_R, vn=T7_V, w=w0, mu=T7_MU, e=T7_E, dt=T7_DT,
               target=dict(mat=mat, R=T7_R, vn=T7_V, w=w0))
    r.update(w0=w0, limit=t7_limits(w0, T7_MU, T7_E, T7_V, T7_R))
    return r


T8_MU, T8_E, T8_V, T8_R1, T8_R2 = 0.4, 0.5, 0.2, 0.10, 0.50


def t8_materials(mat, case):
    """Sphere 1 and sphere 2 materials of test 8. Sphere 2 has ρ2 = 1000 ρ1 (quasi-rigid mass).
    Case 'A': both spheres with E doubled (aluminium: 1.4e11, the md file's value), so that the
    pair's E* = E/(1-ν²) and G* equal those of the sphere on a rigid plane (test 6). Case 'B':
    both spheres with the material's own E and ν (the same shear modulus for both)."""
    E, nu, rho = mat
    if case == "A":
        E = 2 * E
    return (E, nu, rho), (E, nu, 1000 * rho)


def run8(mat, w0, case="A"):
    m1, m2 = t8_materials(mat, case)
    r = impact(m1, T8_R1, vn=T8_V, w=w0, mu=T8_MU, e=T8_E, dt=T8_DT,
               target=dict(mat=m2, R=T8_R2, vn=0.0))
    _spin_outputs(r, w0, T8_R1, T8_V)
    r["limit"] = t6_limits(w0, T8_MU, T8_E, T8_V, T8_R1)
    return r
