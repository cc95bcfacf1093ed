# Our own script in SudoDEM2D's style (as its periodic examples): a loose gas of disks in a
# periodic cell is consolidated isotropically to 100 kPa by a PeriTriaxController; its doneHook
# raises friction, resets the cell's strain and saves the state; the script then shears the saved
# packing biaxially (strain control along y at constant lateral stress) for a short while.
# Run by sudodem2d; writes results.json.
from sudodem import utils
from minieigen import *
import json
import math
import random
random.seed(2468)

boxsize = [0.3, 0.3]
O.periodic = True
O.cell.setBox(boxsize)
mat = FrictMat(label="mat1", Kn=1e6, Ks=1e6, frictionAngle=math.atan(0.001), density=2650)
O.materials.append(mat)
r = 0.005
for k in range(300):
    x = random.uniform(0.0, boxsize[0])
    y = random.uniform(0.0, boxsize[1])
    O.bodies.append(utils.disk((x, y), r * random.uniform(0.8, 1.2), material="mat1"))

done = {}


def post_consol():
    done["iter"] = O.iter
    done["stress"] = [PT.stress[0], PT.stress[1]]
    done["unbalanced"] = PT.currUnbalanced
    done["hSize"] = [[O.cell.hSize[i, j] for j in range(2)] for i in range(2)]
    done["trsf_before"] = O.cell.trsf[0, 0]
    O.engines = O.engines[:4]
    O.materials[0].frictionAngle = math.atan(0.5)
    for itr in O.interactions:
        itr.phys.tangensOfFrictionAngle = 0.5
    O.cell.trsf = Matrix2.Identity
    O.cell.velGrad = Matrix2.Zero
    for p in O.bodies:
        p.state.vel = Vector2.Zero
        p.state.angVel = 0.0
    O.save("con_disk.xml.bz2")
    O.pause()


PT = PeriTriaxController(
    dynCell=True,
    z_dim=0.075,
    goal=(-1.e5, -1.e5),
    stressMask=3,
    relStressTol=.001,
    maxUnbalanced=.001,
    maxStrainRate=(.5, .5),
    doneHook='post_consol()',
    label='biax'
)
O.dt = 5e-5
newton = NewtonIntegrator(damping=0.2, gravity=(0., 0.0), label="newton")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Disk_Aabb(), Bo1_Wall_Aabb()], verletDist=0.25e-3),
    InteractionLoop(
        [Ig2_Wall_Disk_ScGeom(), Ig2_Disk_Disk_ScGeom()],
        [Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom_FrictPhys_CundallStrack()]
    ),
    newton,
    PT,
]
O.run(400000, True)
res = {"consol": done, "n_engines": len(O.engines), "cell_area": O.cell.volume}
area = sum(math.pi * b.shape.radius ** 2 for b in O.bodies)
res["phi"] = area / O.cell.volume
s = utils.getStress2D(z_dim=0.075, area=O.cell.volume)
res["love_weber"] = [s[0, 0], s[1, 1], s[0, 1]]
res["cross"] = sum(1 for i in O.interactions if i.isReal and any(i.cellDist))
res["contacts"] = O.interactions.countReal()

# biaxial shear of the saved packing: y compressed at 0.05/s, x held at -100 kPa
O.load("con_disk.xml.bz2")
res["loaded_trsf"] = O.cell.trsf[0, 0]
PT2 = PeriTriaxController(dynCell=True, goal=(-1.e5, -0.02), z_dim=0.075, stressMask=1, relStressTol=.02,
                          maxUnbalanced=10, maxStrainRate=(0.5, 0.05), label='biax')
O.engines = O.engines + [PT2]
rec = []
for k in range(8):
    O.run(1000, True)
    rec.append([PT2.strain[0], PT2.strain[1], PT2.stress[0], PT2.stress[1]])
res["shear"] = rec
json.dump(res, open("results.json", "w"))
