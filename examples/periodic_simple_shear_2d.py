# Simple shear of frictional disks in a periodic cell (our own script, in the style of SudoDEM2D's
# periConsol_disk.py + periSimpleShear_disk.py):
#   sudodem2d -x examples/periodic_simple_shear_2d.py [outdir] [n_disks] [strain] [inertia_number] [mode]
# defaults: out/periodic_simple_shear_2d, 1000 disks, shear strain 2, I = 5e-3, mode "shear";
# mode "biax": a biaxial test instead of step 2 (see below), to the axial strain given as [strain].
# 1. A gas of polydisperse disks (radii 4-6 mm, z_dim = 1 cm, kn = ks = 1e6 N/m, i.e. a stiffness
#    number kn/(p0 z_dim) = 1000, rho = 2650) in a
#    square periodic cell is consolidated isotropically to p0 = 100 kPa by a PeriTriaxController
#    with friction 0 (a dense packing).
# 2. Friction is raised to mu = 0.5 and the packing is sheared by the cell's velocity gradient
#    L = [[0, g], [0, Lyy]]: g the shear rate of inertia number I = g <d> sqrt(rho/p0), and
#    Lyy servoing the cell height so that the normal stress sigma_yy stays at -p0 (a
#    PeriTriaxController on the y axis: the shear is at constant normal stress).
# Mode "biax" (SudoDEM2D's periBiax_disk.py set-up): friction 0.5, the cell compressed along y at the
#    true strain rate of inertia number I while sigma_xx stays at -p0 (stressMask = 1). Writes
#    <outdir>/biax.txt (ey ev sxx syy q/p phi Z; strains compression positive, q/p = (s1 - s3)/(s1 + s3)
#    of the compressive stresses, i.e. the mobilised sin(phi)), biax.png, summary.json.
# Mode "shear" writes <outdir>/shear.txt (gamma, tau/sigma_n = -sigma_xy/sigma_yy, sigma_xx, sigma_yy, sigma_xy,
# packing fraction, coordination), shear.png (tau/sigma and the packing fraction against gamma),
# summary.json (the steady macroscopic friction: mean and standard deviation of tau/sigma over
# gamma in [1, strain], or over the second half of a shorter run) and a VTK series (sudodem.dim2.vtk) of the last state.
import json, math, os, random, sys
from minieigen import Matrix2

out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "periodic_simple_shear_2d"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
gamma_max = float(sys.argv[3]) if len(sys.argv) > 3 else 2.0
inertia = float(sys.argv[4]) if len(sys.argv) > 4 else 5e-3
mode = sys.argv[5] if len(sys.argv) > 5 else "shear"
if mode not in ("shear", "biax"):
    raise SystemExit("mode must be shear or biax")
os.makedirs(out, exist_ok=True)
random.seed(13)
p0, rho, z_dim, mu = 1e5, 2650.0, 0.01, 0.5
radii = [random.uniform(0.004, 0.006) for _ in range(n)]
area = sum(math.pi * r * r for r in radii)
side = math.sqrt(area / 0.3)                     # a gas at packing fraction 0.3
O.periodic = True
O.cell.setBox(side, side)
mat = FrictMat(label="grains", Kn=1e6, Ks=1e6, frictionAngle=0.0, density=rho)
O.materials.append(mat)
for r in radii:
    O.bodies.append(utils.disk((random.uniform(0, side), random.uniform(0, side)), r, z_dim=z_dim, material="grains"))
d_mean = 2 * sum(radii) / n

state = {"consolidated": False}


def consolidated():
    state["consolidated"] = True
    O.pause()


PT = PeriTriaxController(goal=(-p0, -p0), stressMask=3, z_dim=z_dim, maxStrainRate=(1.0, 1.0),
                         relStressTol=1e-3, maxUnbalanced=1e-3, doneHook="consolidated()", label="PT")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Disk_Aabb()], verletDist=0.1 * 0.004),
    InteractionLoop([Ig2_Disk_Disk_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.2, gravity=(0, 0)),
    PT,
]
m_min = rho * z_dim * math.pi * 0.004 ** 2
O.dt = 0.2 * math.sqrt(m_min / 1e6)
O.run(2000000, True)
if not state["consolidated"]:
    raise SystemExit("the packing did not consolidate")
phi0 = area / O.cell.volume
print(f"consolidated at iter {O.iter}: stress {PT.stress[0]:.1f}, {PT.stress[1]:.1f} Pa, packing fraction {phi0:.4f}")

utils.setContactFriction(math.atan(mu))
O.materials[0].frictionAngle = math.atan(mu)
rate = inertia / (d_mean * math.sqrt(rho / p0))
O.cell.trsf = Matrix2.Identity
if mode == "biax":
    O.cell.velGrad = Matrix2.Zero
    PT.goal = (-p0, -2 * gamma_max)                # y: beyond the end, so the rate stays constant
    PT.stressMask = 1
    PT.maxStrainRate = (10 * rate, rate)        # x free to dilate faster than y is compressed
    PT.maxUnbalanced = 10.0
    PT.relStressTol = 1e-2
    PT.doneHook = ""
    O.engines = O.engines[:4] + [PT]
    steps_per_record = max(1, int(0.002 / (rate * O.dt)))
    rows = []
    while -math.log(O.cell.trsf[1, 1]) < gamma_max:
        O.run(steps_per_record, True)
        sx, sy = PT.stress[0], PT.stress[1]
        ev = -(PT.strain[0] + PT.strain[1])
        rows.append([-PT.strain[1], ev, sx, sy, -(sx - sy) / (sx + sy), area / O.cell.volume, utils.avgNumInteractions()])
    with open(os.path.join(out, "biax.txt"), "w") as f:
        f.write("# ey ev sxx syy q/p phi Z   (strains compression positive, stresses compression negative)\n")
        for r in rows:
            f.write(" ".join("%.8g" % x for x in r) + "\n")
    qp = [r[4] for r in rows]
    tail = [r[4] for r in rows if r[0] >= 0.6 * gamma_max]
    summary = dict(mode=mode, n=n, p0=p0, mu=mu, inertia_number=inertia, strain_rate=rate, dt=O.dt,
                   phi_consolidated=phi0, peak_q_over_p=max(qp), peak_at_ey=rows[qp.index(max(qp))][0],
                   residual_q_over_p=sum(tail) / len(tail), final_ev=rows[-1][1],
                   lateral_stress_max_error=max(abs(r[2] + p0) for r in rows) / p0)
    json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
    print(json.dumps(summary))
    vtk.export(os.path.join(out, "vtk", "biax"))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
        ey = [r[0] for r in rows]
        a1.plot(ey, qp)
        a1.set_ylabel("q/p (mobilised sin φ)")
        a2.plot(ey, [r[1] for r in rows])
        a2.set_ylabel("εv (contraction +)")
        a2.set_xlabel("εy")
        fig.suptitle(f"periodic biaxial test, {n} disks, μ = {mu}, σx = {p0 / 1e3:.0f} kPa, I = {inertia:g}")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "biax.png"), dpi=110)
    except ImportError:
        print("matplotlib not installed: no biax.png")
    raise SystemExit(0)

# Shear at constant normal stress.
O.cell.velGrad = Matrix2(0, rate, 0, 0)
PT.goal = (0.0, -p0)
PT.stressMask = 2                                 # x: strain 0 (held), y: stress -p0
PT.maxStrainRate = (0.0, 0.1 * rate)
PT.maxUnbalanced = 10.0
PT.doneHook = ""
O.engines = O.engines[:4] + [PT]
steps_per_record = max(1, int(0.02 / (rate * O.dt)))
rows = []
gamma = 0.0
while gamma < gamma_max:
    O.run(steps_per_record, True)
    gamma = O.cell.trsf[0, 1] / O.cell.trsf[1, 1]  # shear strain of the cell
    s = PT.stressTensor
    z = utils.avgNumInteractions()
    rows.append([gamma, -s[0, 1] / s[1, 1], s[0, 0], s[1, 1], s[0, 1], area / O.cell.volume, z])
with open(os.path.join(out, "shear.txt"), "w") as f:
    f.write("# gamma tau/sigma sxx syy sxy phi Z\n")
    for r in rows:
        f.write(" ".join("%.8g" % x for x in r) + "\n")
g_steady = min(1.0, 0.5 * gamma_max)              # the steady part: gamma >= 1 (or the second half)
steady = [r[1] for r in rows if r[0] >= g_steady]
mean = sum(steady) / len(steady)
sd = math.sqrt(sum((x - mean) ** 2 for x in steady) / len(steady))
summary = dict(n=n, p0=p0, mu=mu, inertia_number=inertia, stiffness_number=1e6 / (p0 * z_dim), shear_rate=rate, dt=O.dt, phi_consolidated=phi0,
               gamma_max=rows[-1][0], macroscopic_friction_mean=mean, macroscopic_friction_sd=sd,
               phi_steady=sum(r[5] for r in rows if r[0] >= g_steady) / len(steady),
               coordination_steady=sum(r[6] for r in rows if r[0] >= g_steady) / len(steady))
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
vtk.export(os.path.join(out, "vtk", "shear"))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    g = [r[0] for r in rows]
    a1.plot(g, [r[1] for r in rows], lw=1)
    a1.axhline(mean, color="k", ls="--", lw=0.8, label=f"steady {mean:.3f} ± {sd:.3f}")
    a1.set_ylabel("τ/σ")
    a1.legend()
    a2.plot(g, [r[5] for r in rows], lw=1)
    a2.set_ylabel("packing fraction")
    a2.set_xlabel("shear strain γ")
    fig.suptitle(f"simple shear of {n} disks, μ = {mu}, I = {inertia:g}, σn = {p0 / 1e3:.0f} kPa")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "shear.png"), dpi=110)
except ImportError:
    print("matplotlib not installed: no shear.png")
