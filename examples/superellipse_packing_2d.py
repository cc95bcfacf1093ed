# A 2D packing of superellipses falling into a box, in the style of SudoDEM2D's packingEllipses.py
# (our own script): layers of NewSuperellipse(0.75, 0.5, eps) with random orientations drop into a
# box 20 wide and settle under gravity.
#   sudodem2d -x examples/superellipse_packing_2d.py [outdir] [eps] [steps] [poly]
# eps = 1: ellipses of aspect 1.5; eps = 0.5: rounded rectangles; eps = 1.5: pointed shapes;
# "poly" as the fourth argument: poly-superellipses NewPolySuperellipse(eps, [0.75, 0.45, 0.5, 0.35])
# (asymmetric half-axes: egg- or kite-like grains whose mass centre is off the frame's origin).
# Writes <outdir>/summary.json (packing fraction of the lower part of the bed, contacts, mean
# coordination), <outdir>/particles.txt (rx+ rx- ry+ ry- eps x y angle per body) and <outdir>/packing.png
# (the shapes as polygons; needs matplotlib), <outdir>/snapshot.png (sudodem.dim2.snapshot with the
# force chains) and the VTK files <outdir>/vtk/packing{particles,contacts,boundaries}.*.
import json, math, os, random, sys
from sudodem import _superellipse_utils as se

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "superellipse_packing_2d")
eps = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
n_steps = int(sys.argv[3]) if len(sys.argv) > 3 else 12000
poly = len(sys.argv) > 4 and sys.argv[4] == "poly"
os.makedirs(out, exist_ok=True)
se.setSeed(11)
rng = random.Random(11)
W = 20.0

mat = SuperellipseMat(Kn=1e7, Ks=5e6, frictionAngle=math.atan(0.5), density=1000, betan=0.3, betas=0.3, label="grains")
O.materials.append(mat)
O.bodies.append([utils.wall(0, axis=1, sense=1, material=mat),
                 utils.wall(0, axis=0, sense=1, material=mat), utils.wall(W, axis=0, sense=-1, material=mat)])
grains = []
for layer in range(16):
    for i in range(12):
        if poly:
            b = se.NewPolySuperellipse(eps, [0.75, 0.45, 0.5, 0.35], mat, rotate=True)
        else:
            b = se.NewSuperellipse(0.75, 0.5, eps, mat, rotate=True)
        b.state.pos = (0.85 + 1.6 * i + rng.uniform(-0.05, 0.05), 1.0 + 1.6 * layer)
        grains.append(O.bodies.append(b))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Superellipse_Aabb(), Bo1_Wall_Aabb()], verletDist=0.1),
    InteractionLoop([Ig2_Wall_Superellipse_SuperellipseGeom(), Ig2_Superellipse_Superellipse_SuperellipseGeom()],
                    [Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys()], [SuperellipseLaw()]),
    NewtonIntegrator(damping=0.3, gravity=(0, -9.81), isSuperellipse=True),
]
O.dt = 0.2 * utils.PWaveTimeStep()
O.run(n_steps, True)

bodies = [O.bodies[i] for i in grains]
tops = sorted(b.state.pos[1] for b in bodies)
top = tops[int(0.9 * len(tops))]
# Packing fraction of the band 1 < y < top - 1 (away from the floor and the free surface): the
# shapes' area inside it, by sampling each shape's boundary polygon (clipped by the band).
lo, hi = 1.0, top - 1.0
def polygon(b, n=96):
    s = b.shape
    c = s.getCentroid()
    a = b.state.ori
    ca, sa = math.cos(a), math.sin(a)
    pts = []
    for k in range(n):
        t = 2 * math.pi * k / n
        p = s.support((math.cos(t), math.sin(t)))
        x, y = p[0] - c[0], p[1] - c[1]
        pts.append((b.state.pos[0] + ca * x - sa * y, b.state.pos[1] + sa * x + ca * y))
    return pts
def clipped_area(pts, y0, y1):
    def clip(poly, keep, inter):
        res = []
        for i in range(len(poly)):
            p, q = poly[i], poly[(i + 1) % len(poly)]
            if keep(p):
                res.append(p)
                if not keep(q):
                    res.append(inter(p, q))
            elif keep(q):
                res.append(inter(p, q))
        return res
    def at(yc):
        return lambda p, q: (p[0] + (q[0] - p[0]) * (yc - p[1]) / (q[1] - p[1]), yc)
    poly = clip(pts, lambda p: p[1] >= y0, at(y0))
    poly = clip(poly, lambda p: p[1] <= y1, at(y1)) if poly else []
    return 0.5 * abs(sum(poly[i][0] * poly[(i + 1) % len(poly)][1] - poly[(i + 1) % len(poly)][0] * poly[i][1]
                         for i in range(len(poly)))) if len(poly) > 2 else 0.0
polys = [polygon(b) for b in bodies]
solid = sum(clipped_area(p, lo, hi) for p in polys)
phi = solid / (W * (hi - lo))
contacts = O.interactions.countReal()
gg = sum(1 for i in O.interactions if i.isReal and i.id1 >= 3 and i.id2 >= 3)
summary = dict(eps=eps, poly=poly, n=len(bodies), steps=O.iter, time=O.time, dt=O.dt, kinetic_energy=utils.kineticEnergy(),
               bed_top_90pct=top, packing_fraction_band=phi, band=[lo, hi], contacts=contacts,
               mean_coordination=2.0 * gg / len(bodies))
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
with open(os.path.join(out, "particles.txt"), "w") as f:
    f.write("# rx+ rx- ry+ ry- eps x y angle\n")
    for b in bodies:
        f.write("%g %g %g %g %g %.9g %.9g %.9g\n" % (*b.shape.rxy, b.shape.eps, b.state.pos[0], b.state.pos[1], b.state.ori))
print(json.dumps(summary))
print("wrote", vtk.export(os.path.join(out, "vtk", "packing"), resolution=12))
print("wrote", snapshot(os.path.join(out, "snapshot.png"), forceChains=True))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon
    fig, ax = plt.subplots(figsize=(9, 6))
    for p in polys:
        ax.add_patch(Polygon(p, closed=True, fc="#c9a86a", ec="k", lw=0.4))
    ax.axhspan(lo, hi, color="tab:blue", alpha=0.06, label="band of the packing fraction")
    ax.set_xlim(0, W)
    ax.set_ylim(0, top + 1.5)
    ax.set_aspect("equal")
    ax.set_title("%d superellipses (0.75 × 0.5, ε = %g): packing fraction %.3f" % (len(bodies), eps, phi))
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "packing.png"), dpi=110)
    print("wrote", os.path.join(out, "packing.png"))
except ImportError:
    print("matplotlib not installed: no packing.png")
