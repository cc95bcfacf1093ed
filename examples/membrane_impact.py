# A granular column of poly-superellipsoids falling freely onto a flexible membrane (the paper's
# Fig. 8, Section 3.3; issue 17's membrane demo).
#   sudodem -x examples/membrane_impact.py [outdir] [n_particles] [steps]
# The membrane: a 0.3 m x 0.3 m square of 24 x 24 cells (two constant-strain triangles each,
# built with _fem_utils.NewMembrane from shared corner positions), rim fixed, E = 1 MPa,
# nu = 0.3, thickness 1 mm, density 1000 (FEMdriver, local damping 0.05, gravity). The column:
# poly-superellipsoids with the paper's shape ranges (eps1, eps2 in [0.5, 1.4], half-lengths in
# [3, 6] mm, random orientations) on a lattice in a cylinder of radius 4 cm starting 5 cm above
# the membrane's centre once it has sagged to rest under its own weight; Kn = Ks/0.5 = 1e4 N/m,
# mu = 0.5, density 2650, NewtonIntegrator damping 0.05. Particles thrown over the rim are erased
# 15 cm below it (counted in the summary).
# Writes <outdir>/vtk/ (ParaView series: particles, contacts, membranes with stresses, the
# triangles), <outdir>/summary.json (deflection, its time, the rim's reaction against the weight,
# particles on the membrane, run time) and <outdir>/deflection.png (centre deflection and
# membrane contacts against time, if matplotlib) and <outdir>/final.png (POV-Ray, if installed).
import json, math, os, random, sys, time
import sudodem
from sudodem._fem_utils import NewMembrane

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "membrane_impact")
n_part = int(sys.argv[2]) if len(sys.argv) > 2 else 300
n_steps = int(sys.argv[3]) if len(sys.argv) > 3 else 60000
os.makedirs(out, exist_ok=True)
random.seed(8)
g = 9.81
# -- the membrane
mem = RolFrictMat(label="membrane", Kn=1e4, Ks=5e3, frictionAngle=math.atan(0.5), density=1000.0)
O.materials.append(mem)
a, cells = 0.15, 24
h = 2 * a / cells
P = lambda i, j: (-a + i * h, -a + j * h, 0.0)  # noqa: E731
for j in range(cells):
    for i in range(cells):
        if (i + j) % 2 == 0:
            O.bodies.append(NewMembrane(P(i, j), P(i + 1, j), P(i + 1, j + 1), mem))
            O.bodies.append(NewMembrane(P(i, j), P(i + 1, j + 1), P(i, j + 1), mem))
        else:
            O.bodies.append(NewMembrane(P(i, j), P(i + 1, j), P(i, j + 1), mem))
            O.bodies.append(NewMembrane(P(i + 1, j), P(i + 1, j + 1), P(i, j + 1), mem))
rim = []
for k, nd in enumerate(O.nodes):
    if abs(abs(nd.pos[0]) - a) < 1e-9 or abs(abs(nd.pos[1]) - a) < 1e-9:
        nd.blockedDOFs = "xyz"
        rim.append(k)
centre = min(range(len(O.nodes)), key=lambda k: O.nodes[k].pos[0] ** 2 + O.nodes[k].pos[1] ** 2)
# the membrane first sags to rest under its own weight (strongly damped)
O.engines = [ForceResetter(), FEMdriver(young=1e6, nu=0.3, thickness=1e-3, damping=0.5, gravity=(0, 0, -g))]
O.dt = 2e-5
O.run(10000, True)
sag = -O.nodes[centre].pos[2]
O.resetTime()
# -- the column
grain = PolySuperellipsoidMat(label="grains", Kn=1e4, Ks=5e3, frictionAngle=math.atan(0.5), density=2650.0)
O.materials.append(grain)
cell = 0.0125
ring = [(x * cell, y * cell) for x in range(-3, 4) for y in range(-3, 4) if math.hypot(x, y) * cell < 0.04]
for k in range(n_part):
    x, y = ring[k % len(ring)]
    z = 0.05 - sag + 0.5 * cell + (k // len(ring)) * cell
    eps = [random.uniform(0.5, 1.4), random.uniform(0.5, 1.4)]
    r = [random.uniform(3e-3, 6e-3) for _ in range(6)]
    b = NewPolySuperellipsoid(eps, r, grain, True)
    b.state.pos = (x, y, z)
    O.bodies.append(b)
grains = [b.id for b in O.bodies if isinstance(b.shape, PolySuperellipsoid)]
weight = sum(O.bodies[i].state.mass for i in grains) * g
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_PolySuperellipsoid_Aabb(), Bo1_TriElement_Aabb()], verletDist=-0.3),
    InteractionLoop([Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(),
                     Ig2_TriElement_PolySuperellipsoid_ScGeom()],
                    [Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys(),
                     Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys()],
                    [PolySuperellipsoidLaw()]),
    FEMdriver(young=1e6, nu=0.3, thickness=1e-3, damping=0.05, gravity=(0, 0, -g), label="fem"),
    NewtonIntegrator(damping=0.05, gravity=(0, 0, -g)),
    VTKRecorder(fileName=os.path.join(out, "vtk", "impact"), iterPeriod=max(1, n_steps // 10),
                recorders=["particles", "contacts", "membranes", "boundaries"], resolution=6),
]
O.dt = 2e-5
history = []
fell = []  # particles thrown over the rim: erased once 15 cm below it


def drop_fallen():
    for i in list(grains):
        if O.bodies[i].state.pos[2] < -0.15:
            O.bodies.erase(i)
            grains.remove(i)
            fell.append(i)



els = {b.id for b in O.elements}
t0 = time.time()
chunk = max(1, n_steps // 100)
while O.iter < n_steps:
    O.run(min(chunk, n_steps - O.iter), True)
    drop_fallen()
    on = {i.id2 for i in O.interactions if i.isReal and i.id1 in els}
    history.append((O.time, O.nodes[centre].pos[2], len(on)))
wall_s = time.time() - t0
reaction = -sum(O.nodeforces.f(k)[2] for k in rim)
weight = sum(O.bodies[i].state.mass for i in grains) * g  # of the particles still there
m_membrane = sum(nd.mass for nd in O.nodes)
fall_time = math.sqrt(2 * 0.05 / g)
summary = {
    "particles": len(grains) + len(fell), "thrown_over_the_rim": len(fell), "nodes": len(O.nodes), "triangles": len(O.elements), "steps": n_steps,
    "dt": O.dt, "wall_s": round(wall_s, 1),
    "weight_N": weight, "membrane_weight_N": m_membrane * g,
    "rim_reaction_N": reaction, "reaction_over_weight": reaction / (weight + m_membrane * g),
    "sag_under_own_weight_m": sag,
    "max_deflection_m": -min(z for _, z, _ in history),
    "time_of_max_deflection_s": min(history, key=lambda x: x[1])[0],
    "first_impact_expected_s": fall_time,
    "final_deflection_m": -history[-1][1],
    "particles_on_membrane": history[-1][2],
    "kinetic_energy_J": utils.kineticEnergy(),
    "membrane_energy_J": O.energy["elastFEM"],
    "critical_dt_membrane": fem.criticalDt(),  # noqa: F821 (label)
}
import shutil
if shutil.which("povray"):  # a picture of the final state, like Fig. 8 (needs POV-Ray)
    sudodem.pov.snapshot(os.path.join(out, "final.png"), width=800, height=600)
    summary["picture"] = "final.png"
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([t for t, _, _ in history], [-1e3 * z for _, z, _ in history], "b-")
    ax.axvline(fall_time, color="grey", ls=":", label="free fall of the column's base")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("centre deflection [mm]", color="b")
    ax2 = ax.twinx()
    ax2.plot([t for t, _, _ in history], [n for _, _, n in history], "r--")
    ax2.set_ylabel("particles on the membrane", color="r")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{len(grains)} poly-superellipsoids on a membrane")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "deflection.png"), dpi=120)
except ImportError:
    pass
