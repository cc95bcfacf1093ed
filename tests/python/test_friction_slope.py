"""Section 7.1 of the SudoDEM paper ("Test of the friction law"): a 10 mm GJK cube released on a
slope, modelled as in SudoDEM's cubesliding.py by a horizontal wall and gravity tilted by the slope
angle θ: g = (g sin θ, 0, −g cos θ). ρ = 2650, kn = ks = 1e5 N/m, μ = 1 (θc = 45°), dt = 1e-6 s,
10 ms (10^4 steps) per run, velocity along the slope sampled every 100 steps, βd = 0 or 0.5.

Geometry: our GJK dimensions are the kernel's (the particle is larger by the margin on every side
and the mass is the kernel's), so the kernel half-length is 0.005 − margin for an outer size of
10 mm. The margin is kept small (0.01 mm) on purpose: with μ = 1 a cube is at its tipping limit
(steady sliding needs the centre of pressure at μ·h = h from the face centre, h the outer
half-height), and the flat part of a rounded cube's face only reaches h − margin, so the rigid
cube carries a net tipping moment ≈ N·margin. At margin 0.01 mm that moment changes the normal
force (hence the friction) by ≈ 0.4 % over 10 ms; at 0.05 mm already by ≈ 2 %.

The cube starts at rest, face down, at its static normal overlap m g cos θ / kn, with no shear
spring: the shear force has to build up (Section 7.1: "It needs time for the cube to develop the
friction from zero to the maximum").
"""
import math

import numpy as np
import pytest

from sudodem import (
    O, utils, GJKCuboid, GJKParticleMat,
    ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator,
    Bo1_GJKParticle_Aabb, Bo1_Wall_Aabb, Ig2_Wall_GJKParticle_GJKParticleGeom,
    Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys, GJKParticleLaw,
)

G = 9.8
MU = 1.0
K = 1e5
DT = 1e-6
STEPS = 10000
EVERY = 100
MARGIN = 1e-5
HALF = 0.005 - MARGIN  # kernel half-length: outer size 2 (HALF + MARGIN) = 10 mm


def slide(theta_deg, beta):
    """One run on a fresh scene; samples every EVERY steps (t = 0 included)."""
    O.reset()
    th = math.radians(theta_deg)
    kw = dict(Kn=K, Ks=K, frictionAngle=math.atan(MU), density=2650, betan=beta, betas=beta)
    wall_mat = GJKParticleMat(**kw)
    cube_mat = GJKParticleMat(**kw)
    O.materials.append(wall_mat)
    O.materials.append(cube_mat)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=wall_mat))
    cube = GJKCuboid([HALF] * 3, MARGIN, cube_mat)
    O.bodies.append(cube)
    m = cube.state.mass
    cube.state.pos = (0.0, 0.0, HALF + MARGIN - m * G * math.cos(th) / K)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_GJKParticle_Aabb(), Bo1_Wall_Aabb()], verletDist=0.001),
        InteractionLoop([Ig2_Wall_GJKParticle_GJKParticleGeom()],
                        [Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys()], [GJKParticleLaw()]),
        NewtonIntegrator(damping=0.0, gravity=(G * math.sin(th), 0, -G * math.cos(th)), isSuperquadrics=4),
    ]
    O.dt = DT
    x0 = cube.state.pos[0]
    rec = dict(t=[], v=[], x=[], tilt=[], w=[], fn=[], fs=[])

    def sample():
        s = cube.state
        rec["t"].append(O.time)
        rec["v"].append(s.vel[0])
        rec["x"].append(s.pos[0] - x0)
        rec["tilt"].append(abs(s.ori.toAxisAngle()[1]))
        rec["w"].append(s.angVel.norm())
        fn = fs = 0.0
        for i in O.interactions:
            fn += i.phys.normalForce.norm()
            fs += i.phys.shearForce.norm()
        rec["fn"].append(fn)
        rec["fs"].append(fs)

    sample()
    O.step()
    ints = list(O.interactions)
    first_cp = (ints[0].geom.contactPoint - cube.state.pos) if ints else None
    O.run(EVERY - 1, True)
    sample()
    for _ in range(STEPS // EVERY - 1):
        O.run(EVERY, True)
        sample()
    assert O.iter == STEPS
    out = {k: np.array(v) for k, v in rec.items()}
    out.update(mass=m, first_cp=first_cp, theta=th,
               delta_t=m * G * math.sin(th) / K,  # elastic tangential displacement at rest
               x_free=0.5 * G * math.sin(th) * (STEPS * DT) ** 2)  # frictionless slide in 10 ms
    return out


def fit_acc(r, t0):
    sel = r["t"] >= t0 - 1e-12
    return np.polyfit(r["t"][sel], r["v"][sel], 1)[0]


def test_resting_cube_pushes_at_its_face_centre():
    # A flat face on the wall: the contact acts at the face centre, not at a kernel corner (a
    # corner would carry a moment N·a·√2 ≈ 1.5e-4 N·m and rock the cube).
    r = slide(30, 0.0)
    cp = r["first_cp"]
    assert cp is not None
    assert abs(cp[0]) < 1e-3 * HALF and abs(cp[1]) < 1e-3 * HALF
    assert cp[2] == pytest.approx(-(HALF + MARGIN), rel=1e-3)


@pytest.mark.parametrize("beta", [0.0, 0.5])
def test_cube_slides_at_60_degrees_with_the_coulomb_acceleration(beta):
    r = slide(60, beta)
    a_th = G * (math.sin(r["theta"]) - MU * math.cos(r["theta"]))  # 3.587 m/s²
    # Friction fully developed after 1 ms: the shear spring reaches μN after ≈ 0.2 ms, the last
    # sampled sticking contact is at 0.3 ms (βd = 0) / 0.5 ms (βd = 0.5), and the start-up
    # transient of the normal force (Fn up to ~2 mg cos θ while the cube rocks onto its leading
    # edge) is over. Friction ignored: 8.49 m/s²; μ read as φ = 0.785 rad: 4.65 m/s².
    a = fit_acc(r, 1e-3)
    assert a == pytest.approx(a_th, rel=0.02), (a, a_th)
    # The Coulomb cap: from 1 ms on the contact slides at every sample where the cube touches the
    # slope, |Fs| = μ·Fn (elastic normal force) to round-off. (The undamped cube rocks and leaves
    # the slope at a few samples: see the report; most of the time it is in contact.)
    late = r["t"] >= 1e-3
    touching = late & (r["fn"] > 0)
    assert touching.sum() >= 0.8 * late.sum()
    ratio = r["fs"][touching] / r["fn"][touching]
    assert ratio == pytest.approx(np.full(ratio.shape, MU), rel=1e-9)
    # No tipping: a fixed corner contact would tilt the cube by ~0.1 rad in 10 ms.
    assert np.max(r["tilt"]) < 1e-2
    assert np.max(r["w"]) < 2.0


def test_contact_damping_costs_velocity_at_60_degrees():
    # Fig. 19(a): the damped cube is slower from the start (the shear viscous force acts while
    # the contact sticks); both end up with the same Coulomb acceleration.
    v0 = slide(60, 0.0)["v"][-1]
    v5 = slide(60, 0.5)["v"][-1]
    assert 0.01 * v0 < v0 - v5 < 0.1 * v0, (v0, v5)


def test_cube_rests_at_30_degrees_and_damping_stops_it():
    damped = slide(30, 0.5)
    free = slide(30, 0.0)
    # A free slide reaches g sin θ · 10 ms = 4.9e-2 m/s (frictionless) and the undamped cube
    # keeps oscillating with ~1e-3 m/s; with βd = 0.5 the oscillation (period ≈ 1 ms) decays to
    # ~1e-5 m/s: over the whole last oscillation period |v| < 1e-4 m/s.
    last = damped["t"] >= 9e-3 - 1e-12
    assert np.max(np.abs(damped["v"][last])) < 1e-4
    assert np.max(np.abs(free["v"][free["t"] >= 9e-3 - 1e-12])) > 1e-4  # βd = 0 is not damped
    # Stuck: the damped cube stays within a few elastic tangential displacements (m g sin θ / ks
    # = 1.3e-7 m; the frictionless slide would go 2.45e-4 m); the undamped one rocks and creeps
    # (see the report) but stays far from sliding away.
    assert np.max(np.abs(damped["x"])) < 5 * damped["delta_t"]
    assert np.max(np.abs(free["x"])) < 0.05 * free["x_free"]
    # The resting cube does not rotate.
    for r in (damped, free):
        assert np.max(r["tilt"]) < 1e-3
        assert np.max(r["w"]) < 2.0
