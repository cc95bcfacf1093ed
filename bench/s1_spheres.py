# Reference scene S1 "spheres-10k" of ../shared/bench, built with sudodem's Python API.
#
#   sudodem -j1 -x bench/s1_spheres.py            (1 thread; -j2 for 2 threads)
#   NSTEPS=3000 WARMUP=200 BENCH=../shared/bench sudodem -j1 -x bench/s1_spheres.py
#
# Starts from the settled bed (data/s1_settled_state.txt.gz: id x y z radius vx vy vz wx wy wz),
# runs WARMUP untimed steps, then NSTEPS timed steps, and prints a RESULT json line with the CPU
# time of the timed loop and µs per particle-step (same protocol as the YADE script there).
import gzip, json, math, os, resource, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
BENCH = os.environ.get("BENCH", os.path.join(HERE, "..", "..", "shared", "bench"))
NSTEPS = int(os.environ.get("NSTEPS", "3000"))
WARMUP = int(os.environ.get("WARMUP", "200"))
R, RHO, KN, KS, MU, L, DAMP, DT, G = 0.005, 2650.0, 1e5, 7e4, 0.5, 0.24, 0.3, 1e-5, -9.81


def cpu():
    ru = resource.getrusage(resource.RUSAGE_SELF)
    return ru.ru_utime + ru.ru_stime


def build():
    mat = O.materials.append(RolFrictMat(Kn=KN, Ks=KS, frictionAngle=math.atan(MU), density=RHO, label="mat"))
    O.bodies.append([utils.wall(0.0, axis=2, sense=1, material=mat),
                     utils.wall(0.0, axis=0, sense=1, material=mat), utils.wall(L, axis=0, sense=-1, material=mat),
                     utils.wall(0.0, axis=1, sense=1, material=mat), utils.wall(L, axis=1, sense=-1, material=mat)])
    spheres = []
    with gzip.open(os.path.join(BENCH, "data", "s1_settled_state.txt.gz"), "rt") as f:
        for line in f:
            if line.startswith("#"):
                continue
            a = [float(x) for x in line.split()]
            spheres.append((a[1:4], a[4], a[5:8], a[8:11]))
    ids = O.bodies.append([utils.sphere(c, r, material=mat) for c, r, _, _ in spheres])
    import numpy as np
    O.bodies.setVelocities(np.vstack([np.zeros((5, 3)), np.array([v for _, _, v, _ in spheres])]))
    for i, (_, _, _, w) in zip(ids, spheres):
        O.bodies[i].state.angVel = w
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=-0.5),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                        [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                        [RollingResistanceLaw(use_rolling_resistance=False)]),
        NewtonIntegrator(damping=DAMP, gravity=(0, 0, G)),
    ]
    O.dt = DT
    return len(spheres)


def contacts():
    pp = pw = 0
    for i in O.interactions:
        if i.id1 < 5:
            pw += 1
        else:
            pp += 1
    return pp, pw


n = build()
O.run(WARMUP, True)
t_eng0 = [e.execTime for e in O.engines]
c0 = contacts()
t0, cp0 = time.perf_counter(), cpu()
O.run(NSTEPS, True)
t1, cp1 = time.perf_counter(), cpu()
c1 = contacts()
vmax = float(max((O.bodies.velocities()[5:] ** 2).sum(axis=1)) ** 0.5)
res = dict(scene="S1", code="sudodem", threads=O.numThreads, nsteps=NSTEPS, warmup=WARMUP, wall_s=t1 - t0, cpu_s=cp1 - cp0,
           us_per_particle_step=1e6 * (t1 - t0) / (n * NSTEPS), us_per_particle_step_cpu=1e6 * (cp1 - cp0) / (n * NSTEPS),
           contacts_pp=c1[0], contacts_pw=c1[1], contacts_start=c0, vmax_end=vmax, unbalanced=utils.unbalancedForce())
res["engine_ms_per_step"] = {e.__class__.__name__: (e.execTime - t0e) * 1e-6 / NSTEPS for e, t0e in zip(O.engines, t_eng0)}
print("RESULT", json.dumps(res))
sys.stdout.flush()
