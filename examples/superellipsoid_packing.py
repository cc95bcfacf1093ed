# SudoDEM's superellipsoid packing example: 500 superellipsoids of random shape
# (rx = 0.1 m, ry, rz = 0.1 * U(0.4, 0.9) m, eps1, eps2 = U(0.7, 1.6)), random orientations, on a
# 5 x 5 x 20 lattice of spacing 0.2 m, fall into a box (walls at -0.1 and 0.9 m).
#   sudodem -x examples/superellipsoid_packing.py [outdir] [steps]
# Writes <outdir>/energy.csv, <outdir>/particles.txt (SudoDEM's 12-column outputParticles format:
# rx ry rz eps1 eps2 x y z q0 q1 q2 q3) and <outdir>/summary.json (packing fraction, contacts).
import json, math, os, random, sys
import sudodem

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "superellipsoid_packing")
n_steps = int(sys.argv[2]) if len(sys.argv) > 2 else 60000
os.makedirs(out, exist_ok=True)
rng = random.Random(3)
sudodem._superquadrics_utils.setSeed(3)
R, n = 0.1, 5

p_mat = SuperquadricsMat(label="grains", Kn=1e5, Ks=7e4, frictionAngle=math.atan(0.3), density=2650)
side = SuperquadricsMat(label="side", Kn=1e6, Ks=7e5, frictionAngle=0.0, density=2650)
floor = SuperquadricsMat(label="floor", Kn=1e6, Ks=7e5, frictionAngle=math.atan(1.0), density=2650)
for m in (p_mat, side, floor):
    O.materials.append(m)
O.bodies.append([utils.wall(-R, axis=2, sense=1, material=floor),
                 utils.wall(-R, axis=0, sense=1, material=side), utils.wall(2 * R * n - R, axis=0, sense=-1, material=side),
                 utils.wall(-R, axis=1, sense=1, material=side), utils.wall(2 * R * n - R, axis=1, sense=-1, material=side)])
for k in range(20):
    for j in range(n):
        for i in range(n):
            b = NewSuperquadrics2(R, R * rng.uniform(0.4, 0.9), R * rng.uniform(0.4, 0.9),
                                  rng.uniform(0.7, 1.6), rng.uniform(0.7, 1.6), p_mat, True, False)
            b.state.pos = (2 * R * i, 2 * R * j, 2 * R * k)
            O.bodies.append(b)
grains = [b for b in O.bodies if isinstance(b.shape, Superquadrics)]
log = open(os.path.join(out, "energy.csv"), "w")
log.write("iter,time,kinetic,contacts\n")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Superquadrics_Aabb(), Bo1_Wall_Aabb()], verletDist=0.2 * R),
    InteractionLoop([Ig2_Wall_Superquadrics_SuperquadricsGeom(), Ig2_Superquadrics_Superquadrics_SuperquadricsGeom()],
                    [Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys()], [SuperquadricsLaw()]),
    NewtonIntegrator(damping=0.1, gravity=(0, 0, -9.8), isSuperquadrics=1),
    # ParaView time series: open <out>/vtk/superparticles.pvd (contacts, boundaries likewise).
    VTKRecorder(fileName=os.path.join(out, "vtk", "super"), iterPeriod=5000, recorders=["all"], resolution=8),
    PyRunner(command="log.write('%d,%g,%.9g,%d\\n' % (O.iter, O.time, utils.kineticEnergy(), O.interactions.countReal()))",
             iterPeriod=1000),
]
O.dt = 5e-5
O.run(n_steps, True)
log.close()
with open(os.path.join(out, "particles.txt"), "w") as f:
    for b in grains:
        s, q, c = b.shape, b.shape.getOri(), b.shape.getCentroid()
        f.write(" ".join("%.9g" % x for x in [s.rx, s.ry, s.rz, s.eps1, s.eps2] + list(c) + [q[0], q[1], q[2], q[3]]) + "\n")
# Packing fraction by voxel sampling up to the bed height (95th percentile of the particles'
# highest points) and in the lower half of the bed.
tops = sorted(b.shape.support((0, 0, 1))[2] for b in grains)
top = tops[int(0.95 * len(tops))]
lo_c, hi_c = (-R, -R, -R), (2 * R * n - R, 2 * R * n - R, top)
phi = 1 - utils.voxelPorosity(250, lo_c, hi_c)
phi_lower = 1 - utils.voxelPorosity(250, lo_c, (hi_c[0], hi_c[1], -R + 0.5 * (top + R)))
summary = dict(n=len(grains), steps=O.iter, kinetic_energy=utils.kineticEnergy(), contacts=O.interactions.countReal(),
               bed_height_95pct=top, packing_fraction=phi, packing_fraction_lower_half=phi_lower)
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
# A POV-Ray render of the final packing (needs the povray program).
try:
    sudodem.snapshot(os.path.join(out, "packing_pov.png"), width=800, height=900)
    print("wrote", os.path.join(out, "packing_pov.png"))
except RuntimeError as e:
    print(e)
