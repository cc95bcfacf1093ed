"""~1600 spheres falling into a box (a test scene for tests/python/test_threads.py).

Usable both as a module (``build(); O.run(...)``) and as a launcher script:
``sudodem -jN -x falling_spheres.py NSTEPS OUT.npy`` runs NSTEPS steps and saves
``O.bodies.positions()`` to OUT.npy.
"""
import sys

import numpy as np
from sudodem import O, utils, sphere, FrictMat, PWaveTimeStep
from sudodem import (ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator,
                     Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
                     Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack)

N_SIDE = 12
N_LAYERS = 11
R = 0.01


def build():
    O.reset()
    rng = np.random.default_rng(12345)
    mat = FrictMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2600)
    O.materials.append(mat)
    bodies = []
    for i in range(N_SIDE):
        for j in range(N_SIDE):
            for k in range(N_LAYERS):
                c = np.array([i, j, k]) * 2.05 * R + R + rng.uniform(-0.2 * R, 0.2 * R, 3) + (0, 0, 0.001)
                bodies.append(sphere(tuple(c), R * rng.uniform(0.9, 1.0), material=mat))
    O.bodies.append(bodies)
    side = N_SIDE * 2.05 * R + R
    for ax in range(3):
        O.bodies.append(utils.wall(0, axis=ax, sense=1, material=mat))
    O.bodies.append(utils.wall(side, axis=0, sense=-1, material=mat))
    O.bodies.append(utils.wall(side, axis=1, sense=-1, material=mat))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81)),
    ]
    O.dt = 0.5 * PWaveTimeStep()


if __name__ == "__main__" and len(sys.argv) >= 3:
    build()
    O.run(int(sys.argv[1]), True)
    np.save(sys.argv[2], O.bodies.positions())
    print("DONE", O.numThreads, len(O.bodies), O.iter, O.interactions.countReal())
