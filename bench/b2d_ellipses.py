# Issue 15's 2D benchmark: a settled packing of 5,000 ellipses (eps = 1, aspect 1.5),
# superellipses (eps = 0.5, same half-axes) or disks of the same area, in a box of walls:
#   sudodem2d -x bench/b2d_ellipses.py <disk|ellipse|super> [n=5000] [settle=6000] [measure=1000]
# Builds the bed on a loose lattice, lets it settle under gravity (damping 0.3), then times
# `measure` steps on 1 thread and on 2 threads (the same state each time, loaded from a snapshot).
# Prints one JSON line: shape, n, contacts, mean coordination, the kinetic energy per particle at
# the start of the timing, and per thread count: wall seconds and microseconds per particle-step.
import json, math, os, random, sys, time, tempfile
from sudodem import _superellipse_utils as se

kind = sys.argv[1] if len(sys.argv) > 1 else "ellipse"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 5000
settle = int(sys.argv[3]) if len(sys.argv) > 3 else 6000
measure = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
if kind not in ("disk", "ellipse", "super"):
    raise SystemExit("shape must be disk, ellipse or super")
rng = random.Random(5)
se.setSeed(5)
cols = 70
W = 1.6 * cols + 0.2
mat = SuperellipseMat(Kn=1e7, Ks=5e6, frictionAngle=math.atan(0.5), density=1000, betan=0.3, betas=0.3)
fm = FrictMat(Kn=1e7, Ks=5e6, frictionAngle=math.atan(0.5), density=1000, betan=0.3, betas=0.3)
O.materials.append(mat)
O.materials.append(fm)
O.bodies.append([utils.wall(0, axis=1, sense=1, material=mat), utils.wall(0, axis=0, sense=1, material=mat),
                 utils.wall(W, axis=0, sense=-1, material=mat)])
r_disk = math.sqrt(0.75 * 0.5)  # the ellipse's area
for k in range(n):
    i, j = k % cols, k // cols
    x = 0.9 + 1.6 * i + rng.uniform(-0.05, 0.05)
    y = 0.8 + 1.6 * j
    if kind == "disk":
        O.bodies.append(utils.disk((x, y), r_disk, material=fm))
    else:
        b = se.NewSuperellipse(0.75, 0.5, 1.0 if kind == "ellipse" else 0.5, mat, rotate=True)
        b.state.pos = (x, y)
        O.bodies.append(b)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Superellipse_Aabb(), Bo1_Disk_Aabb(), Bo1_Wall_Aabb()], verletDist=0.05),
    InteractionLoop([Ig2_Wall_Superellipse_SuperellipseGeom(), Ig2_Superellipse_Superellipse_SuperellipseGeom(),
                     Ig2_Wall_Disk_ScGeom(), Ig2_Disk_Disk_ScGeom()],
                    [Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys(), Ip2_FrictMat_FrictMat_FrictPhys()],
                    [SuperellipseLaw(), Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.3, gravity=(0, -9.81)),
]
O.dt = 0.2 * utils.PWaveTimeStep()
setNumThreads(2)
t0 = time.time()
O.run(settle, True)
t_settle = time.time() - t0
snap = os.path.join(tempfile.gettempdir(), f"b2d_{kind}_{os.getpid()}.bin")
O.save(snap)
res = dict(shape=kind, n=n, dt=O.dt, settle_steps=settle, settle_seconds=round(t_settle, 2),
           contacts=O.interactions.countReal(), mean_coordination=round(utils.getMeanCN(), 3),
           kinetic_per_particle=utils.kineticEnergy() / n)
for threads in (1, 2):
    O.load(snap)
    setNumThreads(threads)
    O.run(50, True)  # warm the collider and the caches
    t0 = time.time()
    O.run(measure, True)
    sec = time.time() - t0
    res[f"threads_{threads}"] = dict(seconds=round(sec, 3), us_per_particle_step=round(1e6 * sec / (measure * n), 4))
os.remove(snap)
res["speedup_2_threads"] = round(res["threads_1"]["seconds"] / res["threads_2"]["seconds"], 3)
print(json.dumps(res))
