# Our own script in SudoDEM2D's style (as its packing examples): layers of ellipses made with
# NewSuperellipse are dropped by a PyRunner(virtPeriod=...) into a box of infinite walls, then the
# runner is killed from inside itself once enough bodies exist. Run by sudodem2d; writes results.json.
from sudodem import utils
from sudodem._superellipse_utils import *
import json
import math
import random
random.seed(4321)

rx, ry = 0.3, 0.2
width = 8.0
grains = SuperellipseMat(label="grains", Kn=1e7, Ks=7e6, frictionAngle=math.atan(0.3), density=2650)
O.materials.append(grains)
O.bodies.append(utils.wall(0.0, axis=1, sense=1, material="grains"))
O.bodies.append(utils.wall(-0.5 * width, axis=0, sense=1, material="grains"))
O.bodies.append(utils.wall(0.5 * width, axis=0, sense=-1, material="grains"))


def top():
    return max([b.state.pos[1] for b in O.bodies if isinstance(b.shape, Superellipse)] + [0.0])


def add_layer():
    y = top() + 1.0
    for k in range(10):
        b = NewSuperellipse(rx, ry, 1.0, grains, True, False)
        b.state.pos = [-0.5 * width + 0.4 + 0.8 * k + random.uniform(-0.05, 0.05), y]
        b.state.vel = [0, -1]
        O.bodies.append(b)
    if len(O.bodies) - 3 >= 60:
        O.engines[-1].dead = True


O.dt = 5e-4
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Superellipse_Aabb(), Bo1_Wall_Aabb()], verletDist=0.05),
    InteractionLoop([Ig2_Wall_Superellipse_SuperellipseGeom(), Ig2_Superellipse_Superellipse_SuperellipseGeom()],
                    [Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys()], [SuperellipseLaw()]),
    NewtonIntegrator(damping=0.3, gravity=(0., -10.0), label="newton", isSuperellipse=True),
    PyRunner(command="add_layer()", virtPeriod=0.3, label="check", dead=False),
]
O.run(12000, True)
els = [b for b in O.bodies if isinstance(b.shape, Superellipse)]
res = dict(n=len(els), dead=O.engines[-1].dead, area=els[0].shape.getArea(), mass=els[0].state.mass,
           ymin=min(b.state.pos[1] for b in els), vmax=max(b.state.vel.norm() for b in els),
           finite=all(math.isfinite(b.state.pos[0]) and math.isfinite(b.state.pos[1]) for b in els),
           inside=all(abs(b.state.pos[0]) < 0.5 * width for b in els), contacts=O.interactions.countReal())
json.dump(res, open("results.json", "w"))
