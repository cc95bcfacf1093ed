# A landslide of polyhedral rocks impacting a flexible barrier (the paper's Section 7.5, Fig. 24;
# reduced in size).
#   sudodem -x examples/landslide.py [perpendicular|vertical] [outdir] [n_rocks] [steps]
# Rocks: convex hulls of eight random points on a sphere of radius 0.15 m (GJK polyhedra, 1 cm
# margin, density 2650), inter-particle friction 0.3, kn = ks = 1e5 N/m for rocks and walls, the
# walls frictionless. They are first packed under gravity in a 3 m x 1.5 m container (about 0.6 m
# thick with 400 rocks, as the paper's rock layer); then the container's front gate goes and the
# gravity is turned by 30 degrees: the channel's bottom and side walls stay, the rock layer slides
# and hits a flexible barrier 1 m downstream. The barrier: a 1.5 m x 1 m membrane of 15 x 10
# cells (E = 1 MPa, nu = 0.3, 10 cm thick, density 100), its bottom and side edges fixed, its top
# edge free; 'perpendicular' stands it perpendicular to the channel bottom, 'vertical' upright
# (perpendicular to the horizon). Coordinates are the channel's (x down the slope, z normal to its
# bottom). Rocks that pass the barrier are erased 3 m beyond it.
# Writes <outdir>/vtk/ (ParaView series), <outdir>/summary.json (barrier deflection and its
# history, rocks retained, run-out, run time), <outdir>/barrier.png (deflection and the rocks'
# mean speed against time, if matplotlib) and <outdir>/final.png (POV-Ray, if installed).
import json, math, os, random, shutil, sys, time
import sudodem
from sudodem._fem_utils import membraneFromMesh

mode = sys.argv[1] if len(sys.argv) > 1 else "perpendicular"
if mode not in ("perpendicular", "vertical"):
    sys.exit(f"mode = {mode!r}: must be perpendicular or vertical")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join("out", "landslide_" + mode)
n_rocks = int(sys.argv[3]) if len(sys.argv) > 3 else 400
n_steps = int(sys.argv[4]) if len(sys.argv) > 4 else 40000
os.makedirs(out, exist_ok=True)
random.seed(75)
g, slope = 9.81, math.radians(30.0)
L, W = 3.0, 1.5            # container bottom
xb, hb = L + 1.0, 1.0      # barrier position and height
rock = GJKParticleMat(label="rock", Kn=1e5, Ks=1e5, frictionAngle=math.atan(0.3), density=2650.0)
wall = GJKParticleMat(label="wall", Kn=1e5, Ks=1e5, frictionAngle=0.0, density=2650.0)
net = RolFrictMat(label="barrier", Kn=1e5, Ks=1e5, frictionAngle=math.atan(0.3), density=100.0)
for m in (rock, wall, net):
    O.materials.append(m)
O.bodies.append([utils.wall(0.0, axis=2, sense=1, material="wall"), utils.wall(0.0, axis=1, sense=1, material="wall"),
                 utils.wall(W, axis=1, sense=-1, material="wall"), utils.wall(0.0, axis=0, sense=1, material="wall")])
gate = O.bodies.append(utils.wall(L, axis=0, sense=-1, material="wall"))
# rocks on a lattice of 0.32 m above the container
cell = 0.32
nx, ny = int(L / cell), int(W / cell)
for k in range(n_rocks):
    i, j, h = k % nx, (k // nx) % ny, k // (nx * ny)
    b = GJKPolyhedron([], (0.15, 0.15, 0.15), 0.01, rock, True, k=8)
    b.state.pos = ((i + 0.5) * L / nx, (j + 0.5) * W / ny, 0.2 + h * cell)
    O.bodies.append(b)
rocks = [b.id for b in O.bodies if isinstance(b.shape, GJKParticle)]
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_GJKParticle_Aabb(), Bo1_Wall_Aabb(), Bo1_TriElement_Aabb()], verletDist=0.02),
    InteractionLoop([Ig2_Wall_GJKParticle_GJKParticleGeom(), Ig2_GJKParticle_GJKParticle_GJKParticleGeom(),
                     Ig2_TriElement_GJKParticle_ScGeom()],
                    [Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys(), Ip2_RolFrictMat_GJKParticleMat_FrictPhys()],
                    [GJKParticleLaw()]),
    NewtonIntegrator(damping=0.3, gravity=(0, 0, -g), label="newton"),
]
O.dt = 1e-4
t0 = time.time()
O.run(max(1, n_steps // 3), True)   # the packing settles in the container
bed = max(O.bodies[i].state.pos[2] for i in rocks)

# the barrier
up = (-math.sin(slope), 0.0, math.cos(slope)) if mode == "vertical" else (0.0, 0.0, 1.0)
nu_, nv_ = 15, 10
verts = [(xb + up[0] * hb * jv / nv_, W * iu / nu_, up[2] * hb * jv / nv_) for jv in range(nv_ + 1) for iu in range(nu_ + 1)]
tris = []
for jv in range(nv_):
    for iu in range(nu_):
        a, b_, c, d = jv * (nu_ + 1) + iu, jv * (nu_ + 1) + iu + 1, (jv + 1) * (nu_ + 1) + iu + 1, (jv + 1) * (nu_ + 1) + iu
        tris += [(a, b_, c), (a, c, d)] if (iu + jv) % 2 == 0 else [(a, b_, d), (b_, c, d)]
first_node = len(O.nodes)
O.bodies.append(membraneFromMesh(verts, tris, "barrier"))
for k in range(first_node, len(O.nodes)):
    iu, jv = (k - first_node) % (nu_ + 1), (k - first_node) // (nu_ + 1)
    if jv == 0 or iu == 0 or iu == nu_:        # bottom and side edges fixed, the top edge free
        O.nodes[k].blockedDOFs = "xyz"
top_mid = first_node + nv_ * (nu_ + 1) + nu_ // 2
gvec = (g * math.sin(slope), 0.0, -g * math.cos(slope))
fem = FEMdriver(young=1e6, nu=0.3, thickness=0.1, damping=0.1, gravity=gvec)
O.engines = O.engines[:3] + [fem, O.engines[3],
                             VTKRecorder(fileName=os.path.join(out, "vtk", "slide"), iterPeriod=max(1, n_steps // 12),
                                         recorders=["particles", "membranes", "boundaries"], resolution=4)]
newton.gravity = gvec   # noqa: F821 (label)
newton.damping = 0.05   # noqa: F821
O.bodies.erase(gate)
nodes0 = [O.nodes[k].pos for k in range(first_node, len(O.nodes))]
history, passed = [], []
slide_steps = n_steps - O.iter
chunk = max(1, slide_steps // 100)
t_slide = O.time
while O.iter < n_steps:
    O.run(min(chunk, n_steps - O.iter), True)
    for i in list(rocks):
        if O.bodies[i].state.pos[0] > xb + 3.0:
            O.bodies.erase(i)
            rocks.remove(i)
            passed.append(i)
    defl = max(O.nodes[k].pos[0] - nodes0[k - first_node][0] for k in range(first_node, len(O.nodes)))
    speed = sum(O.bodies[i].state.vel.norm() for i in rocks) / max(1, len(rocks))
    history.append((O.time - t_slide, defl, speed))
wall_s = time.time() - t0
front = max(O.bodies[i].state.pos[0] for i in rocks)
behind = sum(1 for i in rocks if O.bodies[i].state.pos[0] < xb + 0.5)
summary = {
    "mode": mode, "rocks": n_rocks, "steps": n_steps, "dt": O.dt, "wall_s": round(wall_s, 1),
    "bed_top_m": bed, "barrier_nodes": len(O.nodes), "barrier_triangles": len(O.elements),
    "max_barrier_deflection_m": max(d for _, d, _ in history),
    "time_of_max_deflection_s": max(history, key=lambda x: x[1])[0],
    "final_barrier_deflection_m": history[-1][1],
    "top_middle_node_displacement_m": list(O.nodes[top_mid].displ()),
    "rocks_retained": behind, "rocks_passed": len(passed) + len(rocks) - behind,
    "front_x_m": front, "final_mean_speed_m_s": history[-1][2],
    "barrier_elastic_energy_J": O.energy["elastFEM"],
}
if shutil.which("povray"):
    sudodem.pov.snapshot(os.path.join(out, "final.png"), width=800, height=600)
    summary["picture"] = "final.png"
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([t for t, _, _ in history], [d for _, d, _ in history], "b-")
    ax.set_xlabel("time since release [s]")
    ax.set_ylabel("largest barrier deflection [m]", color="b")
    ax2 = ax.twinx()
    ax2.plot([t for t, _, _ in history], [v for _, _, v in history], "r--")
    ax2.set_ylabel("mean rock speed [m/s]", color="r")
    ax.set_title(f"{n_rocks} rocks, barrier {mode} ({'to the channel bottom' if mode == 'perpendicular' else 'upright'})",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "barrier.png"), dpi=120)
except ImportError:
    pass
