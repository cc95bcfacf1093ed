# Section 7.3 of the SudoDEM paper: 500 poly-superellipsoids of random shape, on a 5 x 5 x 20
# lattice, fall into a 1 m x 1 m x 4 m box and settle.
#   sudodem -x examples/psuper_packing.py [outdir] [steps] [linear|hertz]
# Shapes as the paper draws them (Eq. 9): eps1, eps2 in [0.4, 1.6]; principal lengths lx = 0.1 m,
# ly, lz in [0.02, 0.1] m; eccentricities ex, ey, ez in [0.2, 0.8] (r+ = l e, r- = l (1 - e)).
# rho = 2650, kn = 1e5 N/m, ks = 7e4 N/m, mu = 0.1; energy is dissipated in the contacts only
# (viscous ratios betan = betas = 0.5, no local damping, so free fall keeps the total energy). Writes <outdir>/energy.csv (kinetic,
# potential and total energy against steps, as Fig. 21), <outdir>/energy.png (if matplotlib is
# installed), <outdir>/packing_pov.png (POV-Ray render, if povray is installed), <outdir>/packing.txt (SudoDEM's 15-column outputParticles format) and
# <outdir>/summary.json (packing fraction, contacts, narrow-phase statistics).
# "hertz": the same packing with the Hertz–Mindlin law (PolySuperellipsoidMat2, G = 3.7e7 Pa,
# nu = 0.3: at the bed's typical contact force, ~10 N, the Hertz contacts have about the overlap
# of kn = 1e5 N/m; same friction and viscous ratios).
import json, math, os, random, sys
import sudodem

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "psuper_packing")
n_steps = int(sys.argv[2]) if len(sys.argv) > 2 else 80000
law = sys.argv[3] if len(sys.argv) > 3 else "linear"
if law not in ("linear", "hertz"):
    raise SystemExit("law must be 'linear' or 'hertz', got %r" % law)
os.makedirs(out, exist_ok=True)
rng = random.Random(7)
sudodem._superquadrics_utils.setSeed(7)
g = 9.81

if law == "hertz":
    mat = PolySuperellipsoidMat2(label="grains", G=3.7e7, nu=0.3, frictionAngle=math.atan(0.1), density=2650,
                                 betan=0.5, betas=0.5)
    physics = [Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys()]
    contact_law = [PolySuperellipsoidLaw2()]
else:
    mat = PolySuperellipsoidMat(label="grains", Kn=1e5, Ks=7e4, frictionAngle=math.atan(0.1), density=2650,
                                betan=0.5, betas=0.5)
    physics = [Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys()]
    contact_law = [PolySuperellipsoidLaw()]
O.materials.append(mat)
# The box: floor z = 0, sides x, y = 0 and 1 (4 m tall: open top).
O.bodies.append([utils.wall(0, axis=2, sense=1, material=mat),
                 utils.wall(0, axis=0, sense=1, material=mat), utils.wall(1, axis=0, sense=-1, material=mat),
                 utils.wall(0, axis=1, sense=1, material=mat), utils.wall(1, axis=1, sense=-1, material=mat)])
for k in range(20):
    for j in range(5):
        for i in range(5):
            l = (0.1, rng.uniform(0.02, 0.1), rng.uniform(0.02, 0.1))
            e = [rng.uniform(0.2, 0.8) for _ in range(3)]
            rxyz = [l[0] * e[0], l[0] * (1 - e[0]), l[1] * e[1], l[1] * (1 - e[1]), l[2] * e[2], l[2] * (1 - e[2])]
            b = NewPolySuperellipsoid([rng.uniform(0.4, 1.6), rng.uniform(0.4, 1.6)], rxyz, mat, True, False)
            b.state.pos = (0.1 + 0.2 * i, 0.1 + 0.2 * j, 0.1 + 0.2 * k)
            O.bodies.append(b)
grains = [b for b in O.bodies if isinstance(b.shape, PolySuperellipsoid)]

log = open(os.path.join(out, "energy.csv"), "w")
log.write("iter,time,kinetic,potential,total,contacts\n")
rows = []


def record():
    ek = utils.kineticEnergy()
    ep = sum(b.state.mass * g * b.state.pos[2] for b in grains)
    rows.append((O.iter, ek, ep, ek + ep))
    log.write("%d,%g,%.9g,%.9g,%.9g,%d\n" % (O.iter, O.time, ek, ep, ek + ep, O.interactions.countReal()))


O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_PolySuperellipsoid_Aabb(), Bo1_Wall_Aabb()], verletDist=0.01),
    InteractionLoop([Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom(),
                     Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom()],
                    physics, contact_law),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, -g), isSuperquadrics=2, label="newton"),
    # ParaView time series: open <out>/vtk/psuperparticles.pvd (contacts, boundaries likewise).
    VTKRecorder(fileName=os.path.join(out, "vtk", "psuper"), iterPeriod=5000, recorders=["all"], resolution=8),
    PyRunner(command="record()", iterPeriod=500, label="recorder"),
]
O.dt = 5e-5
record()
O.run(n_steps, True)
record()
log.close()

with open(os.path.join(out, "packing.txt"), "w") as f:
    f.write("# rx+ rx- ry+ ry- rz+ rz- eps1 eps2 x y z q0 q1 q2 q3 (q: orientation of the shape frame)\n")
    for b in grains:
        s, q = b.shape, b.shape.getOri()
        c = s.getCentroid()
        f.write(" ".join("%.9g" % x for x in list(s.rxyz) + [s.eps1, s.eps2] + list(c) + [q[0], q[1], q[2], q[3]]) + "\n")

# Packing fraction by voxel sampling (utils.voxelPorosity) of the whole box up to the bed height
# (95th percentile of the particles' highest points), and of its lower half.
tops = sorted(b.shape.support((0, 0, 1))[2] for b in grains)
top = tops[int(0.95 * len(tops))]
phi = 1 - utils.voxelPorosity(250, (0, 0, 0), (1, 1, top))
phi_lower = 1 - utils.voxelPorosity(250, (0, 0, 0), (1, 1, 0.5 * top))
mean_volume = sum(b.shape.getVolume() for b in grains) / len(grains)
st = sudodem.contactStats()
summary = dict(law=law, n=len(grains), steps=O.iter, time=O.time, kinetic_energy=utils.kineticEnergy(),
               initial_total_energy=rows[0][3], final_total_energy=rows[-1][3],
               contacts=O.interactions.countReal(), bed_height_95pct=top, packing_fraction=phi,
               packing_fraction_lower_half=phi_lower, mean_particle_volume=mean_volume,
               narrow_phase_last_run=dict((k, v) for k, v in st.items() if k != "histogram"))
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
print(json.dumps(summary))

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    it = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(it, [r[1] for r in rows], label="kinetic")
    ax.plot(it, [r[2] for r in rows], label="potential")
    ax.plot(it, [r[3] for r in rows], label="total")
    ax.set_xlabel("steps")
    ax.set_ylabel("energy [J]")
    ax.set_title("Packing of 500 poly-superellipsoids (cf. Fig. 21)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=120)
    print("wrote", os.path.join(out, "energy.png"))
except ImportError:
    print("matplotlib not installed: no energy.png (pip install matplotlib)")
# A POV-Ray render of the final packing (needs the povray program; the .pov is kept beside it).
try:
    sudodem.snapshot(os.path.join(out, "packing_pov.png"), width=800, height=900, keepPov=True)
    print("wrote", os.path.join(out, "packing_pov.png"))
except RuntimeError as e:
    print(e)
