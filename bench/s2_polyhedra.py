"""S2 "polyhedra-1k" reference scene (../shared/bench/README.md): 1,000 random convex polyhedra (hulls
of 8 points on a sphere of radius 0.015 m), density 2650, box of floor z = 0 and walls x = 0, 0.25,
y = 0, 0.25, starting from the dense bed YADE settled (``data/s2_settled_state.txt.gz``).

YADE uses its volumetric Polyhedra law; sudodem uses GJK particles with the linear law (Eq. 3), so the
physics differs and the comparison is the cost per particle-step of the same dense bed. Our particles
are the given polyhedra with their edges rounded by a margin of MARGIN (0.1 mm, 0.7 % of the size:
kernels = the polyhedra with their faces moved in by the margin, swept by it); linear
contact Kn = 1e4 N/m, Ks = 7e3 N/m (the effective stiffness of YADE's law on face contacts here),
μ = 0.5, local damping 0.3, dt = 1e-4 s as in YADE's script. YADE's bed has corner overlaps of up to
5 mm (its law's force grows with the overlap volume); they are first relaxed under strong local
damping (0.95, RELAX steps), then the bed settles with damping 0.3 (WARMUP steps), untimed.

Run: ``python bench/s2_polyhedra.py [threads]``; env BENCH (the shared bench folder, default
../shared/bench), RELAX (3000), WARMUP (2000), STEPS (2000), MARGIN (1e-4). Prints ``RESULT {json}``.
"""
import gzip
import json
import math
import os
import sys
import time

import sudodem
from sudodem import *  # noqa: F401,F403

if len(sys.argv) >= 2:
    sudodem.setNumThreads(int(sys.argv[1]))
here = os.path.dirname(os.path.abspath(__file__))
root = os.environ.get("BENCH", os.path.join(here, "..", "..", "shared", "bench"))
relax = int(os.environ.get("RELAX", 3000))
warmup = int(os.environ.get("WARMUP", 2000))
steps = int(os.environ.get("STEPS", 2000))
margin = float(os.environ.get("MARGIN", 1e-4))
L = 0.25

mat = GJKParticleMat(label="pmat", Kn=1e4, Ks=7e3, frictionAngle=math.atan(0.5), density=2650)
O.materials.append(mat)
for pos, axis, sense in [(0.0, 2, 1), (0.0, 0, 1), (L, 0, -1), (0.0, 1, 1), (L, 1, -1)]:
    O.bodies.append(utils.wall(pos, axis=axis, sense=sense, material=mat))


def rotate(axis, angle, v):
    """Rodrigues' rotation of v about the unit axis."""
    c, s = math.cos(angle), math.sin(angle)
    k = axis
    kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2]
    kx = (k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0])
    return [v[i] * c + kx[i] * s + k[i] * kv * (1 - c) for i in range(3)]


with gzip.open(os.path.join(root, "data", "s2_settled_state.txt.gz"), "rt") as f:
    for line in f:
        if line.startswith("#"):
            continue
        a = [float(x) for x in line.split()]
        pos, axis, angle = a[1:4], a[4:7], a[7]
        vel, angvel = a[8:11], a[11:14]
        nv = int(a[18])
        local = [a[19 + 3 * k:22 + 3 * k] for k in range(nv)]
        world = [[pos[i] + r[i] for i in range(3)] for r in (rotate(axis, angle, v) for v in local)]
        b = GJKPolyhedron(world, [1, 1, 1], margin, mat, False)
        b.state.vel = vel
        b.state.angVel = angvel
        O.bodies.append(b)
n = len(O.bodies) - 5
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_GJKParticle_Aabb(), Bo1_Wall_Aabb()], verletDist=0.0015),
    InteractionLoop([Ig2_Wall_GJKParticle_GJKParticleGeom(), Ig2_GJKParticle_GJKParticle_GJKParticleGeom()],
                    [Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys()], [GJKParticleLaw()]),
    NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81), isSuperquadrics=4, label="newton"),
]
O.dt = 1e-4
# YADE's volumetric law leaves corner overlaps of up to ~5 mm in its bed, far too deep for a linear
# law: relax them first with strong local damping (untimed), then settle with the scene's damping.
newton = O.engines[-1]
newton.damping = 0.95
O.run(relax, True)
relax_max_depth = max([i.geom.PenetrationDepth for i in O.interactions if i.isReal] or [0.0])
newton.damping = 0.3
O.run(warmup, True)
w0, c0 = time.perf_counter(), time.process_time()
O.run(steps, True)
wall, cpu = time.perf_counter() - w0, time.process_time() - c0
stats = sudodem.contactStats()
real = [i for i in O.interactions if i.isReal]
walls = sum(1 for i in real if i.id1 < 5 or i.id2 < 5)
res = {
    "scene": "S2", "code": "sudodem", "threads": sudodem.numThreads(), "particles": n, "margin": margin,
    "relax": relax, "relax_max_depth": relax_max_depth, "warmup": warmup, "steps": steps, "wall_s": wall, "cpu_s": cpu,
    "us_per_particle_step": 1e6 * wall / (n * steps), "cpu_us_per_particle_step": 1e6 * cpu / (n * steps),
    "contacts_pp": len(real) - walls, "contacts_wall": walls, "kinetic_energy": utils.kineticEnergy(),
    "narrow_calls_per_step": stats["calls"] / steps, "mean_iterations": stats["meanIterations"],
    "p99_iterations": stats["p99Iterations"], "epa_fraction": stats["epaFraction"],
    "support_calls_per_query": stats["supportCalls"] / max(stats["calls"], 1),
    "touching_queries_per_step": stats["touching"] / steps,
}
print("RESULT " + json.dumps(res))
