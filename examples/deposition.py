# Demo: 2,000 spheres rained into a box settle into a packing.
#   sudodem -x examples/deposition.py [outdir]
# Writes <outdir>/energy.csv (time, kinetic energy, unbalanced force, contacts), the final
# packing <outdir>/packing.csv (x y z r vx vy vz) and <outdir>/summary.json (packing fraction...).
import json, math, os, random, sys
import sudodem

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "deposition")
os.makedirs(out, exist_ok=True)
random.seed(1)
R, L = 0.005, 0.1                     # sphere radius, box side [m]
mat = O.materials.append(RolFrictMat(Kn=1e5, Ks=7e4, frictionAngle=math.atan(0.5), density=2650, label="grains"))
O.bodies.append([utils.wall(0, axis=2, sense=1, material=mat),
                 utils.wall(0, axis=0, sense=1, material=mat), utils.wall(L, axis=0, sense=-1, material=mat),
                 utils.wall(0, axis=1, sense=1, material=mat), utils.wall(L, axis=1, sense=-1, material=mat)])
n_side, spacing = 9, 2.2 * R
for k in range(25):                  # a loose lattice with jitter, 25 layers of 9 x 9
    for i in range(n_side):
        for j in range(n_side):
            if len(O.bodies) >= 5 + 2000:
                break
            c = (R * 1.2 + spacing * i + random.uniform(-1, 1) * 0.1 * R,
                 R * 1.2 + spacing * j + random.uniform(-1, 1) * 0.1 * R,
                 R * 1.5 + spacing * k)
            O.bodies.append(sphere(c, R * random.uniform(0.85, 1.0), material=mat))

log = open(os.path.join(out, "energy.csv"), "w")
log.write("time,iter,kinetic_energy,unbalanced_force,contacts\n")


def record():
    log.write("%g,%d,%g,%g,%d\n" % (O.time, O.iter, utils.kineticEnergy(), utils.unbalancedForce(), O.interactions.countReal()))


O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=-0.5),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                    [RollingResistanceLaw(use_rolling_resistance=False)]),
    NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81), label="newton"),
    PyRunner(command="record()", iterPeriod=500, label="recorder"),
    # ParaView time series: open <out>/vtk/depositionparticles.pvd (and ...contacts.pvd).
    VTKRecorder(fileName=os.path.join(out, "vtk", "deposition"), iterPeriod=10000, recorders=["spheres", "contacts"],
                resolution=4),
]
O.dt = 1e-5
O.run(100000, True)
record()
log.close()

with open(os.path.join(out, "packing.csv"), "w") as f:
    f.write("x,y,z,r,vx,vy,vz\n")
    for b in O.bodies:
        if isinstance(b.shape, Sphere):
            p, v = b.state.pos, b.state.vel
            f.write("%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g\n" % (p[0], p[1], p[2], b.shape.radius, v[0], v[1], v[2]))
# packing fraction of the lower part of the bed (away from the free surface)
zs = sorted(b.state.pos[2] for b in O.bodies if isinstance(b.shape, Sphere))
h = zs[int(0.8 * len(zs))]
vol = sum(4 / 3 * math.pi * b.shape.radius ** 3 for b in O.bodies if isinstance(b.shape, Sphere) and b.state.pos[2] < h)
summary = dict(n=len(zs), time=O.time, iterations=O.iter, kinetic_energy=utils.kineticEnergy(),
               unbalanced_force=utils.unbalancedForce(), contacts=O.interactions.countReal(),
               packing_fraction_lower_80pct=vol / (L * L * h))
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
# A POV-Ray render of the bed (needs the povray program).
try:
    sudodem.snapshot(os.path.join(out, "packing_pov.png"), width=800, height=600)
    print("wrote", os.path.join(out, "packing_pov.png"))
except RuntimeError as e:
    print(e)
