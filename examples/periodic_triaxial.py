# A triaxial test of spheres in a 3D periodic cell (no walls), with PeriTriaxController:
#   sudodem -x examples/periodic_triaxial.py [outdir] [n_spheres] [final_strain]
# defaults: out/periodic_triaxial, 1000 spheres, axial strain 0.25.
# 1. A gas of spheres (radii 0.8-1.2 mm, rho = 2650, kn = E R with E = 2e8 Pa, i.e. a stiffness
#    number kn/(p0 d) ~ 1000, ks/kn = 0.5) is consolidated isotropically to p0 = 100 kPa with
#    friction 0 (a dense specimen).
# 2. Friction 0.5; axial compression along z at the strain rate of inertia number 5e-3 while the
#    lateral stresses stay at -p0 (stressMask = 3; compression negative as in YADE/SudoDEM).
# Writes <outdir>/triax.txt (ez ev sx sy sz p q q/p phi Z), triax.png (q/p and ev against ez) and
# summary.json (peak and final q/p, dilatancy).
import json, math, os, random, sys
import sudodem

out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "periodic_triaxial"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
final = float(sys.argv[3]) if len(sys.argv) > 3 else 0.25
os.makedirs(out, exist_ok=True)
random.seed(7)
p0, rho, young, mu = 1e5, 2650.0, 2e8, 0.5
radii = [random.uniform(0.8e-3, 1.2e-3) for _ in range(n)]
vol = sum(4 / 3 * math.pi * r ** 3 for r in radii)
side = (vol / 0.2) ** (1 / 3)                    # a gas at solid fraction 0.2
O.periodic = True
O.cell.setBox(side, side, side)
O.materials.append(FrictMat(young=young, poisson=0.5, frictionAngle=0.0, density=rho, label="grains"))
for r in radii:
    O.bodies.append(utils.sphere((random.uniform(0, side), random.uniform(0, side), random.uniform(0, side)), r,
                                 material="grains"))
d_mean = 2 * sum(radii) / n
done = {"consolidated": False}


def consolidated():
    done["consolidated"] = True
    O.pause()


PT = PeriTriaxController(goal=(-p0, -p0, -p0), stressMask=7, maxStrainRate=(10, 10, 10), relStressTol=1e-3,
                         maxUnbalanced=1e-2, doneHook="consolidated()", label="PT")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * 0.8e-3),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.2),
    PT,
]
m_min = rho * 4 / 3 * math.pi * 0.8e-3 ** 3
O.dt = 0.2 * math.sqrt(m_min / (young * 0.8e-3))
O.run(3000000, True)
if not done["consolidated"]:
    raise SystemExit("the specimen did not consolidate")
phi0 = vol / O.cell.volume
print(f"consolidated at iter {O.iter}: stress {list(PT.stress)} Pa, solid fraction {phi0:.4f}")

utils.setContactFriction(math.atan(mu))
O.materials[0].frictionAngle = math.atan(mu)
rate = 5e-3 / (d_mean * math.sqrt(rho / p0))
O.cell.trsf = Matrix3.Identity
PT.stressMask = 3
PT.goal = (-p0, -p0, -2 * final)          # beyond the end: the rate stays constant to the last record
PT.maxStrainRate = (rate, rate, rate)
PT.maxUnbalanced = 10.0
PT.relStressTol = 1e-2
PT.doneHook = ""
rows = []
steps = max(1, int(0.005 / (rate * O.dt)))
while -math.log(O.cell.trsf[2, 2]) < final:
    O.run(steps, True)
    s = PT.stress
    p = -(s[0] + s[1] + s[2]) / 3
    q = -(s[2] - 0.5 * (s[0] + s[1]))
    ev = -(PT.strain[0] + PT.strain[1] + PT.strain[2])      # contraction positive
    rows.append([-PT.strain[2], ev, s[0], s[1], s[2], p, q, q / p, vol / O.cell.volume,
                 utils.avgNumInteractions()])
with open(os.path.join(out, "triax.txt"), "w") as f:
    f.write("# ez ev sx sy sz p q q/p phi Z   (ez, ev: true strains, compression positive; stresses compression negative)\n")
    for r in rows:
        f.write(" ".join("%.8g" % x for x in r) + "\n")
qp = [r[7] for r in rows]
summary = dict(n=n, p0=p0, mu=mu, inertia_number=5e-3, strain_rate=rate, dt=O.dt, phi_consolidated=phi0,
               peak_q_over_p=max(qp), peak_at_ez=rows[qp.index(max(qp))][0], final_q_over_p=qp[-1],
               final_ev=rows[-1][1], min_ev=min(r[1] for r in rows),
               lateral_stress_max_error=max(abs(r[2] + p0) + abs(r[3] + p0) for r in rows) / (2 * p0))
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    ez = [r[0] for r in rows]
    a1.plot(ez, qp)
    a1.set_ylabel("q/p")
    a2.plot(ez, [r[1] for r in rows])
    a2.set_ylabel("εv (contraction +)")
    a2.set_xlabel("εz")
    fig.suptitle(f"periodic triaxial test, {n} spheres, μ = {mu}, p0 = {p0 / 1e3:.0f} kPa")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "triax.png"), dpi=110)
except ImportError:
    print("matplotlib not installed: no triax.png")
