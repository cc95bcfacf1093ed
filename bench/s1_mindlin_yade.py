# S1 "spheres-10k" with Hertz–Mindlin in YADE (Debian yade 2023.02a), for the side-by-side
# speed ratio of sudodem's Hertz–Mindlin step (issue: Hertz–Mindlin bench).
#   NSTEPS=2000 WARMUP=300 yade -j1 -n -x bench/s1_mindlin_yade.py
# Loads the settled bed of /work/shared/bench/data/s1_settled.yade.gz (the linear-law S1 state),
# gives its material the Hertz constants of sudodem's variant (benches/common/s1.rs:
# young = 2.73e9, poisson = 0.3: at the bed's overlaps the secant stiffness of kn = 1e5 N/m),
# replaces the physics and law by Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin,
# forgets the contacts (they re-form with Mindlin physics in the warm-up) and times NSTEPS steps.
import os, json, time, resource

NSTEPS = int(os.environ.get('NSTEPS', '2000'))
WARMUP = int(os.environ.get('WARMUP', '300'))
SAVED = os.environ.get('SAVED', '/work/shared/bench/data/s1_settled.yade.gz')
YOUNG = 2.0 * (1.0 - 0.09) * 0.75 * 1e8 / 0.05

O.load(SAVED)
O.dt = 1e-5
for m in O.materials:
    m.young = YOUNG
    m.poisson = 0.3
O.interactions.clear()
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys()],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81)),
]


def cpu():
    ru = resource.getrusage(resource.RUSAGE_SELF)
    return ru.ru_utime + ru.ru_stime


O.run(WARMUP, True)
n = sum(1 for b in O.bodies if isinstance(b.shape, Sphere))
real0 = sum(1 for i in O.interactions if i.isReal)
c0, t0 = cpu(), time.time()
O.run(NSTEPS, True)
c1, t1 = cpu(), time.time()
real1 = sum(1 for i in O.interactions if i.isReal)
kinds = sorted({type(i.phys).__name__ for i in O.interactions if i.isReal})
print('RESULT ' + json.dumps(dict(scene='S1', code='yade', law='mindlin', threads=O.numThreads, nsteps=NSTEPS,
                                  warmup=WARMUP, n_particles=n, wall_s=t1 - t0, cpu_s=c1 - c0,
                                  us_per_particle_step=1e6 * (t1 - t0) / (n * NSTEPS),
                                  us_per_particle_step_cpu=1e6 * (c1 - c0) / (n * NSTEPS),
                                  contacts_start=real0, contacts_end=real1, phys=kinds)))
