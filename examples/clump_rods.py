# Rod-like particles poured into a box: clumps of three overlapping spheres against GJK cylinders
# of the same radius and length (issue 17's clump example).
#   sudodem -x examples/clump_rods.py [kind] [outdir] [n_rods] [steps]
# kind: clump (default) or cylinder. A rod: three spheres of radius R = 2.5 mm whose centres are
# 1.25 R apart along the rod's axis (length 4.5 R, aspect 2.25), or the cylinder of radius R and
# length 4.5 R (GJK, 0.1 R margin). The rods start on a lattice with random orientations above a
# 10 x 10 cm box of walls and settle under gravity (local damping 0.3; kn ~ 1e4 N/m for both kinds,
# mu = 0.5, density 2650).
# Writes <outdir>/vtk/ (ParaView series), <outdir>/summary.json (packing fraction of the lower half
# of the bed by voxels, coordination with considerClumps, mass of a rod) and <outdir>/profile.png
# (solid fraction against height, if matplotlib).
import json, math, os, random, sys, time
import sudodem

kind = sys.argv[1] if len(sys.argv) > 1 else "clump"
if kind not in ("clump", "cylinder"):
    sys.exit(f"kind = {kind!r}: must be clump or cylinder")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join("out", "clump_rods_" + kind)
n_rods = int(sys.argv[3]) if len(sys.argv) > 3 else 300
n_steps = int(sys.argv[4]) if len(sys.argv) > 4 else 30000
os.makedirs(out, exist_ok=True)
random.seed(5)
R, L, rho = 2.5e-3, 0.1, 2650.0
spacing = 1.25 * R
length = 2 * spacing + 2 * R
if kind == "clump":
    mat = FrictMat(label="grains", young=1e4 / R, poisson=0.7, frictionAngle=math.atan(0.5), density=rho)
    wall_mat = FrictMat(label="walls", young=1e4 / R, poisson=0.7, frictionAngle=math.atan(0.5), density=rho)
else:
    mat = GJKParticleMat(label="grains", Kn=1e4, Ks=7e3, frictionAngle=math.atan(0.5), density=rho)
    wall_mat = GJKParticleMat(label="walls", Kn=1e4, Ks=7e3, frictionAngle=math.atan(0.5), density=rho)
O.materials.append(mat)
O.materials.append(wall_mat)
O.bodies.append([utils.wall(0, axis=0, sense=1, material="walls"), utils.wall(L, axis=0, sense=-1, material="walls"),
                 utils.wall(0, axis=1, sense=1, material="walls"), utils.wall(L, axis=1, sense=-1, material="walls"),
                 utils.wall(0, axis=2, sense=1, material="walls")])


def random_axis():
    z = random.uniform(-1, 1)
    t = random.uniform(0, 2 * math.pi)
    return (math.sqrt(1 - z * z) * math.cos(t), math.sqrt(1 - z * z) * math.sin(t), z)


cell = 1.1 * length
per_row = int(L / cell)
rod_mass = None
for k in range(n_rods):
    i, j, h = k % per_row, (k // per_row) % per_row, k // (per_row * per_row)
    c = ((i + 0.5) * cell, (j + 0.5) * cell, R + 0.5 * cell + h * cell)
    a = random_axis()
    if kind == "clump":
        members = [utils.sphere(tuple(c[q] + s * spacing * a[q] for q in range(3)), R, material="grains")
                   for s in (-1, 0, 1)]
        cid, ids = O.bodies.appendClumped(members)
        rod_mass = O.bodies[cid].state.mass
    else:
        b = GJKCylinder(R, length, 0.1 * R, mat, False)
        # the cylinder's axis (z of its frame) along a
        ax = (-a[1], a[0], 0.0)
        n = math.hypot(ax[0], ax[1])
        ang = math.acos(max(-1.0, min(1.0, a[2])))
        q = Quaternion((ax[0] / n, ax[1] / n, 0.0), ang) if n > 1e-12 else Quaternion((1, 0, 0), 0.0)
        b.state.ori = q
        b.state.pos = c
        O.bodies.append(b)
        rod_mass = b.state.mass
if kind == "clump":
    collider = InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=0.2 * R)
    loop = InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                           [Law2_ScGeom_FrictPhys_CundallStrack()])
else:
    collider = InsertionSortCollider([Bo1_GJKParticle_Aabb(), Bo1_Wall_Aabb()], verletDist=0.2 * R)
    loop = InteractionLoop([Ig2_Wall_GJKParticle_GJKParticleGeom(), Ig2_GJKParticle_GJKParticle_GJKParticleGeom()],
                           [Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys()], [GJKParticleLaw()])
O.engines = [
    ForceResetter(), collider, loop,
    NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81)),
    VTKRecorder(fileName=os.path.join(out, "vtk", kind), iterPeriod=max(1, n_steps // 6), recorders=["all"], resolution=6),
]
O.dt = 2e-5
t0 = time.time()
O.run(n_steps, True)
wall_s = time.time() - t0
grains = [b for b in O.bodies if not isinstance(b.shape, (Wall, Clump))]
top = max(b.state.pos[2] for b in grains)
z_half = 0.5 * top
phi = 1.0 - utils.voxelPorosity(150, (0, 0, 0), (L, L, z_half))
profile = []
nz = 12
for q in range(nz):
    z0, z1 = q * top / nz, (q + 1) * top / nz
    profile.append((0.5 * (z0 + z1), 1.0 - utils.voxelPorosity(80, (0, 0, z0), (L, L, z1))))
summary = {"kind": kind, "rods": n_rods, "steps": n_steps, "wall_s": round(wall_s, 1),
           "rod_mass": rod_mass, "kinetic_energy": utils.kineticEnergy(), "bed_top": top,
           "packing_fraction_lower_half": phi,
           "coordination": utils.avgNumInteractions(considerClumps=True),
           "contacts": len([i for i in O.interactions if i.isReal])}
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4, 4))
    ax.plot([p for _, p in profile], [1e3 * z for z, _ in profile], "o-")
    ax.set_xlabel("solid fraction")
    ax.set_ylabel("height [mm]")
    ax.set_title(f"{n_rods} rods ({kind})")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "profile.png"), dpi=120)
except ImportError:
    pass
