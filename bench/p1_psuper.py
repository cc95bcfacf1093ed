"""P1 "psuper-500" reference scene (../shared/bench/README.md): 500 poly-superellipsoids settled in a box.

SudoDEM's own example setup: half-lengths 0.08·(1.0, 0.5, 0.8, 0.9, 0.4, 0.6), random orientations, a
5×5×20 lattice of spacing 0.2 m; walls x = −0.1, 0.9, y = −0.1, 0.9, floor z = −0.1; particles Kn = 1e5,
Ks = 7e4, μ = 0.3, ρ = 2650; side walls Kn = 1e6, Ks = 7e5, μ = 0; floor μ = 1; damping 0.3, dt = 5e-5,
Verlet distance 0.02. Settle SETTLE steps (untimed), then time STEPS steps.

Run: ``sudodem -jN -x bench/p1_psuper.py [eps1 eps2]`` or ``python bench/p1_psuper.py eps1 eps2 [threads]``;
env SETTLE (50000), STEPS (5000), ALGO (hybrid). Prints a ``RESULT {json}`` line with µs per
particle-step (wall clock and CPU time of the timed loop).
"""
import json
import math
import os
import sys
import time

import sudodem
from sudodem import *  # noqa: F401,F403

args = [a for a in sys.argv[1:]]
eps = [float(args[0]), float(args[1])] if len(args) >= 2 else [1.0, 1.0]
if len(args) >= 3:
    sudodem.setNumThreads(int(args[2]))
settle = int(os.environ.get("SETTLE", 50000))
steps = int(os.environ.get("STEPS", 5000))
algo = os.environ.get("ALGO", "hybrid")

sudodem._superquadrics_utils.setSeed(1)
p_mat = PolySuperellipsoidMat(label="pmat", Kn=1e5, Ks=7e4, frictionAngle=math.atan(0.3), density=2650, betan=0, betas=0)
side_mat = PolySuperellipsoidMat(label="side", Kn=1e6, Ks=7e5, frictionAngle=0.0, density=2650)
floor_mat = PolySuperellipsoidMat(label="floor", Kn=1e6, Ks=7e5, frictionAngle=math.atan(1.0), density=2650)
for m in (p_mat, side_mat, floor_mat):
    O.materials.append(m)
O.bodies.append(utils.wall(-0.1, axis=0, sense=1, material=side_mat))
O.bodies.append(utils.wall(0.9, axis=0, sense=-1, material=side_mat))
O.bodies.append(utils.wall(-0.1, axis=1, sense=1, material=side_mat))
O.bodies.append(utils.wall(0.9, axis=1, sense=-1, material=side_mat))
O.bodies.append(utils.wall(-0.1, axis=2, sense=1, material=floor_mat))
rxyz = [0.08 * x for x in (1.0, 0.5, 0.8, 0.9, 0.4, 0.6)]
for i in range(5):
    for j in range(5):
        for k in range(20):
            b = NewPolySuperellipsoid(eps, rxyz, p_mat, True, False)
            b.state.pos = (0.2 * i, 0.2 * j, 0.2 * k)
            O.bodies.append(b)
n = len(O.bodies) - 5
newton = NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.8), isSuperquadrics=2)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_PolySuperellipsoid_Aabb(), Bo1_Wall_Aabb()], verletDist=0.02),
    InteractionLoop([Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom(),
                     Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(algorithm=algo)],
                    [Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys()],
                    [PolySuperellipsoidLaw()]),
    newton,
]
O.dt = 5e-5
t0 = time.time()
O.run(settle, True)
t_settle = time.time() - t0
w0, c0 = time.perf_counter(), time.process_time()
O.run(steps, True)
wall, cpu = time.perf_counter() - w0, time.process_time() - c0
stats = sudodem.contactStats()
real = [i for i in O.interactions if i.isReal]
walls = sum(1 for i in real if i.id1 < 5 or i.id2 < 5)
res = {
    "scene": "P1", "eps": eps, "threads": sudodem.numThreads(), "algorithm": algo, "particles": n,
    "settle_steps": settle, "settle_s": round(t_settle, 2), "steps": steps,
    "wall_s": wall, "cpu_s": cpu,
    "us_per_particle_step": 1e6 * wall / (n * steps), "cpu_us_per_particle_step": 1e6 * cpu / (n * steps),
    "contacts_pp": len(real) - walls, "contacts_wall": walls,
    "kinetic_energy": utils.kineticEnergy(),
    "narrow_calls_per_step": stats["calls"] / steps, "mean_iterations": stats["meanIterations"],
    "p99_iterations": stats["p99Iterations"], "gjk_fraction": stats["gjkFraction"],
    "not_converged": stats["notConverged"], "support_calls_per_query": stats["supportCalls"] / max(stats["calls"], 1),
    "touching_queries_per_step": stats["touching"] / steps,
}
print("RESULT " + json.dumps(res))
