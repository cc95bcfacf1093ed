"""How the sphere step scales with the number of particles (issue 18, item 4).

A simple-cubic block of n³ spheres (r = 5 mm, spacing 0.999·2r: every sphere presses on its six
neighbours, 3 contacts and about 12 potential pairs per sphere) held by a box of six walls
(FrictMat E = 1e7 Pa, local damping 0.3, no gravity, dt = 1e-5 s): the same state, with the same
contacts, whatever n. It is built with the bulk constructor ``utils.spheres``, run WARMUP steps,
then STEPS timed steps. Each size and thread count runs in its own process, so that its
peak resident memory is its own. Reported per run: build time, µs per particle-step (wall and
CPU), peak RSS and (peak RSS − RSS after import) / N, interactions.

    python bench/scaling.py [n_side ...]         # default 22 46 100: N = 10,648, 97,336, 10^6
    python bench/scaling.py --one n_side threads steps warmup

Writes bench/results/scaling.json and bench/results/scaling.png (matplotlib).
"""
import json
import os
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def one(n_side, threads, steps, warmup):
    import numpy as np
    import sudodem
    from sudodem import (O, utils, FrictMat, ForceResetter, InsertionSortCollider, InteractionLoop,
                         NewtonIntegrator, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom,
                         Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack)
    base = rss_kib()
    sudodem.setNumThreads(threads)
    r = 0.005
    t0 = time.time()
    idx = np.indices((n_side, n_side, n_side)).reshape(3, -1).T.astype(float)
    a = 0.999 * r
    centers = (2 * idx + 1) * a
    mat = FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2600.0)
    O.materials.append(mat)
    side = 2 * n_side * a
    for axis in range(3):
        O.bodies.append(utils.wall(0.0, axis=axis, sense=1, material=mat))
        O.bodies.append(utils.wall(side, axis=axis, sense=-1, material=mat))
    utils.spheres(centers, r, material=mat)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=0.1 * r),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.3),
    ]
    O.dt = 1e-5
    build_s = time.time() - t0
    O.run(warmup, True)
    w0, c0 = time.time(), time.process_time()
    O.run(steps, True)
    wall, cpu = time.time() - w0, time.process_time() - c0
    n = n_side ** 3
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    return {"n": n, "threads": threads, "steps": steps, "build_s": round(build_s, 3),
            "us_per_particle_step": 1e6 * wall / (n * steps), "us_per_particle_step_cpu": 1e6 * cpu / (n * steps),
            "peak_rss_mib": peak / 1024, "bytes_per_particle": (peak - base) * 1024 / n,
            "interactions": len(O.interactions), "real": O.interactions.countReal()}


def main(sides):
    rows = []
    for n_side in sides:
        n = n_side ** 3
        steps = max(20, min(2000, int(2e7 // n)))
        for threads in (1, 2):
            out = subprocess.run([sys.executable, __file__, "--one", str(n_side), str(threads), str(steps),
                                  str(max(10, steps // 10))], capture_output=True, text=True, check=True)
            row = json.loads(out.stdout.strip().splitlines()[-1])
            print(json.dumps(row))
            rows.append(row)
    res = os.path.join(HERE, "results")
    os.makedirs(res, exist_ok=True)
    json.dump(rows, open(os.path.join(res, "scaling.json"), "w"), indent=1)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 3.4))
        for t, style in ((1, "o-"), (2, "s--")):
            rr = [x for x in rows if x["threads"] == t]
            a1.plot([x["n"] for x in rr], [x["us_per_particle_step"] for x in rr], style, label=f"{t} thread(s), wall")
        a1.set_xscale("log")
        a1.set_xlabel("particles N")
        a1.set_ylabel("µs per particle-step")
        a1.legend(fontsize=8)
        rr = [x for x in rows if x["threads"] == 1]
        a2.plot([x["n"] for x in rr], [x["bytes_per_particle"] for x in rr], "o-")
        a2.axhline(1024, color="grey", ls=":", label="1 KiB")
        a2.set_xscale("log")
        a2.set_xlabel("particles N")
        a2.set_ylabel("peak RSS growth / N [bytes]")
        a2.legend(fontsize=8)
        fig.suptitle("spheres: a pressed simple-cubic block in a box", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(res, "scaling.png"), dpi=120)
    except ImportError:
        pass


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--one":
        print(json.dumps(one(*map(int, sys.argv[2:6]))))
    else:
        main([int(x) for x in sys.argv[1:]] or [22, 46, 100])
