"""The Chung & Ooi (2011) benchmark of contact laws (Granular Matter 13:643-656, "Benchmark tests
for verifying discrete element modelling codes at particle impact level"), all eight tests, with
sudodem's Hertz–Mindlin law (Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin).

Run:  PYTHONPATH=... python examples/validation/chung_ooi.py      (about a minute)
Writes into examples/output/validation/: testN*.csv (one row per impact: inputs, simulated
outputs, the analytic / rigid-body values they are compared with) and testN.png (the simulated
points next to the analytic curve), and prints a summary.

Inputs as in the md file (/work/shared/validation/chung-ooi.md). Set-up details (shared with
tests/python/test_chung_ooi.py, in chung_ooi_cases.py):

- Rigid plane (tests 2-6): a wall with a material of young = 1e30, ν = 0; the law treats such a
  modulus as adding no compliance, so E* = E/(1-ν²), G* = G/(2-ν) of the sphere and R* = R.
- Tests 7 and 8 are sphere-sphere impacts (no wall). Test 8: the large sphere (R2 = 0.5 m, at
  rest) has ρ2 = 1000 ρ1; case A: both spheres with E doubled (aluminium 1.4e11 as in the md
  file, nylon 5e9 by the same rule), which gives the pair the E* and G* of the sphere on a rigid
  plane; case B: both spheres of the material itself (the same shear modulus).
- Damping: en = e (the law's exact e→βn map), no tangential damping (es not given).
- Gravity off, NewtonIntegrator(damping=0).
- Frame: normal z, tangential +y, spin about +x; the contact point of the projectile moves at
  vt + R ω (vt = vel[1], ω = angVel[0]), which is the paper's convention. Outputs as in the md
  file: test 4 e_t = vt'/vt, ω', rebound angle atan((vt' + Rω')/vn'); test 5 ψ1 = vt/(μ vn),
  ψ2 = (vt' + Rω')/(μ vn'), -Rω'/(μ vn); tests 6/8 β = -(vt' + Rω')/(Rω0) and the rebound angle
  (vt' + Rω')/vn' vs Rω0/vn; test 7 ω' and vt' of each sphere.
- Two sign slips of the md file are corrected (see chung_ooi_cases.t5_limits / t6_limits): the
  sliding-limit rebound spin of test 5 is -Rω'/(μ vn) = +5 in the convention of its own ψ2 and of
  test 4's ω' formula, and the rebound-angle limit of test 6 is (Rω0/vn - 3.5μ(1+e))/e.
- Parameter sets: test 4 θ = 5°…85° step 5° (17); test 5 vt = linspace(0.1, 21, 21); tests 6-8
  ω0 = geomspace(0.175, 21, 20) (log-spaced: the sticking regime ω0 < ~4.2 rad/s gets points).
"""
import csv
import math
import os
import sys
import time

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chung_ooi_cases as C  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "output", "validation")
OUT = os.path.normpath(OUT)

THETAS = list(range(5, 90, 5))
VTS5 = [float(x) for x in np.linspace(0.1, 21.0, 21)]
W0S = [float(x) for x in np.geomspace(0.175, 21.0, 20)]


def write_csv(name, rows, cols):
    path = os.path.join(OUT, name)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], str) else f"{r[c]:.10g}" for c in cols])
    return path


def rel(a, b):
    return abs(a - b) / abs(b)


SUMMARY = []


def summary(test, what, sim, ref, note=""):
    SUMMARY.append((test, what, sim, ref, rel(sim, ref) if ref != 0 else float("nan"), note))


# ----------------------------------------------------------------------------------------------
def hertz_tests(num, mats, runner):
    rows = []
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for (name, mat), col in zip(mats, ("C0", "C3")):
        r = runner(mat, record=True)
        h = r["theory"]
        rows.append(dict(material=name, dmax_sim=r["dmax"], dmax_hertz=h["dmax"], fmax_sim=r["fmax"],
                         fmax_hertz=h["fmax"], tc_sim=r["tc"], tc_hertz=h["tc"],
                         restitution=r["vn"] / (r["v_rel"] if num == 2 else r["v_rel"] / 2)))
        for q, u in (("dmax", "δmax [m]"), ("fmax", "Fmax [N]"), ("tc", "tc [s]")):
            summary(num, f"{name} {u}", r[q], h[q])
        # force-time and force-overlap curves next to Hertz
        th, dh, fh = C.hertz_curve(h, r["v_rel"])
        t = np.array(r["t"])
        f = np.array(r["f"])
        d = np.array(r["d"])
        keep = d > -1e-12
        step = max(1, keep.sum() // 60)
        ax[0].plot(np.array(th) * 1e6, np.array(fh) / 1e3, "-", color=col, lw=1, label=f"{name}: Hertz")
        ax[0].plot(t[keep][::step] * 1e6, f[keep][::step] / 1e3, "o", mfc="none", color=col, ms=4,
                   label=f"{name}: sudodem")
        dd = np.linspace(0, h["dmax"], 200)
        ax[1].plot(dd * 1e6, h["kno"] * dd**1.5 / 1e3, "-", color=col, lw=1, label=f"{name}: Hertz")
        ax[1].plot(d[keep][::step] * 1e6, f[keep][::step] / 1e3, "o", mfc="none", color=col, ms=4,
                   label=f"{name}: sudodem")
        with open(os.path.join(OUT, f"test{num}_{name}_history.csv"), "w", newline="") as fh_:
            w = csv.writer(fh_)
            w.writerow(["t_from_contact_start", "overlap", "normal_force"])
            for a, b, c in zip(t, d, f):
                w.writerow([f"{a:.10g}", f"{b:.10g}", f"{c:.10g}"])
    ax[0].set_xlabel("time from contact start [µs]")
    ax[0].set_ylabel("normal force [kN]")
    ax[1].set_xlabel("overlap [µm]")
    ax[1].set_ylabel("normal force [kN]")
    for a in ax:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    title = {1: "Test 1: elastic normal impact of two identical spheres (20 m/s)",
             2: "Test 2: elastic normal impact of a sphere on a rigid plane (0.2 m/s)"}[num]
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, f"test{num}.png"), dpi=120)
    plt.close(fig)
    write_csv(f"test{num}.csv", rows, list(rows[0].keys()))


def test3():
    rows = []
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for (name, mat), mk in zip((("Al2O3", C.AL2O3), ("cast_iron", C.CAST_IRON)), ("o", "s")):
        es = [0.2, 0.4, 0.6, 0.8, 1.0]
        meas = []
        for e in es:
            r = C.run3(mat, e)
            meas.append(r["e_meas"])
            rows.append(dict(material=name, e_input=e, e_measured=r["e_meas"], tc=r["tc"],
                             dmax=r["dmax"]))
            summary(3, f"{name} e={e}", r["e_meas"], e)
        ax.plot(es, meas, mk, mfc="none", ms=8, label=f"{name}: sudodem")
    ax.plot([0, 1.05], [0, 1.05], "k-", lw=1, label="measured = input")
    ax.set_xlabel("input restitution e")
    ax.set_ylabel("measured restitution −v'/v")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("Test 3: restitution, sphere on rigid plane")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "test3.png"), dpi=120)
    plt.close(fig)
    write_csv("test3.csv", rows, list(rows[0].keys()))


def test4():
    rows = []
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.3))
    dense = np.linspace(1, 89, 400)
    lim = [C.t4_limits(t, C.T4_MU, C.T4_E, C.T4_V, C.T4_R) for t in dense]
    rig = [C.rigid4(t, C.T4_MU, C.T4_E, C.T4_V, C.T4_R) for t in dense]
    for (name, mat), mk in zip((("Al2O3", C.AL2O3), ("Al_alloy", C.AL)), ("o", "s")):
        res = [C.run4(mat, th) for th in THETAS]
        for r in res:
            L = r["limit"]
            rows.append(dict(material=name, theta_deg=r["theta"], vn_in=r["vn_in"], vt_in=r["vt_in"],
                             vn_out=r["vn"], vt_out=r["vt"], w_out=r["w"], et=r["et"],
                             et_sliding=L["et"], w_sliding=L["w"], angle_deg=r["angle"],
                             angle_sliding_deg=L["angle"], sliding_fraction=r["slide_frac"]))
            if r["slide_frac"] == 1.0 and r["theta"] in (45, 85):
                summary(4, f"{name} θ={r['theta']} e_t", r["et"], L["et"], "sliding")
                summary(4, f"{name} θ={r['theta']} ω'", r["w"], L["w"], "sliding")
                summary(4, f"{name} θ={r['theta']} angle", r["angle"], L["angle"], "sliding")
        x = [r["theta"] for r in res]
        ax[0].plot(x, [r["et"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
        ax[1].plot(x, [r["w"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
        ax[2].plot(x, [r["angle"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
    for k, a, yl in ((0, "et", "tangential COR e_t = vt'/vt"), (1, "w", "rebound spin ω' [rad/s]"),
                     (2, "angle", "rebound angle atan((vt'+Rω')/vn') [°]")):
        ax[k].plot(dense, [l[a] for l in lim], "k--", lw=1, label="rigid-body sliding limit")
        ax[k].plot(dense, [l[a] for l in rig], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
        ax[k].set_xlabel("incident angle θ [°]")
        ax[k].set_ylabel(yl)
        ax[k].grid(alpha=0.3)
        ax[k].legend(fontsize=8)
    ax[0].set_ylim(0.0, 1.05)
    ax[1].set_ylim(-800, 0)
    ax[2].set_ylim(-35, 90)
    fig.suptitle("Test 4: oblique impact on a rigid plane, |v| = 3.9 m/s, μ = 0.092, e = 0.98")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "test4.png"), dpi=120)
    plt.close(fig)
    write_csv("test4.csv", rows, list(rows[0].keys()))


def test5():
    rows = []
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    dense = np.linspace(0, 14.2, 300)
    for (name, mat), mk in zip((("steel", C.STEEL), ("polyethylene", C.PE)), ("o", "s")):
        res = [C.run5(mat, vt) for vt in VTS5]
        for r in res:
            L = r["limit"]
            rows.append(dict(material=name, vt_in=r["vt_in"], psi1=r["psi1"], vn_out=r["vn"],
                             vt_out=r["vt"], w_out=r["w"], psi2=r["psi2"], psi2_sliding=L["psi2"],
                             spin=r["spin"], spin_sliding=L["spin"], sliding_fraction=r["slide_frac"]))
        r = res[-1]
        summary(5, f"{name} ψ1={r['psi1']:.2f} ψ1-ψ2", r["psi1"] - r["psi2"], 7.0, "sliding")
        summary(5, f"{name} ψ1={r['psi1']:.2f} -Rω'/(μvn)", r["spin"], 5.0, "sliding")
        ax[0].plot([r["psi1"] for r in res], [r["psi2"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
        ax[1].plot([r["psi1"] for r in res], [r["spin"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
    ax[0].plot(dense, dense - 7, "k--", lw=1, label="sliding limit ψ2 = ψ1 − 7")
    ax[0].plot(dense, [C.rigid5(p)["psi2"] for p in dense], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[1].plot(dense, 5 + 0 * dense, "k--", lw=1, label="sliding limit 5")
    ax[1].plot(dense, [C.rigid5(p)["spin"] for p in dense], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[0].set_ylabel("ψ2 = (vt' + Rω')/(μ vn')")
    ax[1].set_ylabel("−Rω'/(μ vn)")
    for a in ax:
        a.set_xlabel("ψ1 = vt/(μ vn)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].set_ylim(-7.5, 7.5)
    fig.suptitle("Test 5: oblique impact on a plane, vn = 5 m/s, μ = 0.3, e = 1, R = 0.01 mm")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "test5.png"), dpi=120)
    plt.close(fig)
    write_csv("test5.csv", rows, list(rows[0].keys()))


def spin_plot(num, series, mu, e, vn, R, title):
    """β vs ω0 and rebound angle vs Rω0/vn (tests 6 and 8)."""
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    dense = np.geomspace(0.1, 22, 300)
    for label, res, mk in series:
        ax[0].plot([r["w0"] for r in res], [r["beta"] for r in res], mk, mfc="none", label=f"{label}: sudodem")
        ax[1].plot([r["x"] for r in res], [r["angle"] for r in res], mk, mfc="none", label=f"{label}: sudodem")
    sl = [C.t6_limits(w, mu, e, vn, R) for w in dense]
    rg = [C.rigid6(w, mu, e, vn, R) for w in dense]
    ax[0].plot(dense, [s["beta"] for s in sl], "k--", lw=1, label="sliding limit β_sl")
    ax[0].plot(dense, [s["beta"] for s in rg], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[1].plot(dense * R / vn, [s["angle"] for s in sl], "k--", lw=1, label="sliding limit")
    ax[1].plot(dense * R / vn, [s["angle"] for s in rg], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[0].set_xscale("log")
    ax[0].set_ylim(-1.2, 1.2)
    ax[0].set_xlabel("initial spin ω0 [rad/s]")
    ax[0].set_ylabel("β = −(vt' + Rω')/(Rω0)")
    ax[1].set_xlabel("Rω0/vn")
    ax[1].set_ylabel("rebound angle (vt' + Rω')/vn'")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, f"test{num}.png"), dpi=120)
    plt.close(fig)


def spin_rows(name, res, rows, num):
    for r in res:
        L = r["limit"]
        rows.append(dict(series=name, w0=r["w0"], R_w0_over_vn=r["x"], vn_out=r["vn"], vt_out=r["vt"],
                         w_out=r["w"], beta=r["beta"], beta_sliding=L["beta"], angle=r["angle"],
                         angle_sliding=L["angle"], sliding_fraction=r["slide_frac"]))
    r = res[-1]
    mu, e, vn = (C.T6_MU, C.T6_E, C.T6_VN) if num == 6 else (C.T8_MU, C.T8_E, C.T8_V)
    summary(num, f"{name} ω0={r['w0']:.3g} β", r["beta"], L["beta"], "sliding")
    summary(num, f"{name} ω0={r['w0']:.3g} vt'", r["vt"], -mu * (1 + e) * vn, "sliding")
    mid = [x for x in res if abs(x["w0"] - 8.0) < 1.6][0]
    summary(num, f"{name} ω0={mid['w0']:.3g} β", mid["beta"], mid["limit"]["beta"], "sliding")


def test6():
    rows, series = [], []
    for (name, mat), mk in zip((("Al_alloy", C.AL), ("nylon", C.NYLON)), ("o", "s")):
        res = [C.run6(mat, w0) for w0 in W0S]
        spin_rows(name, res, rows, 6)
        series.append((name, res, mk))
    spin_plot(6, series, C.T6_MU, C.T6_E, C.T6_VN, C.T6_R,
              "Test 6: spinning sphere on a rigid plane, vn = 0.2 m/s, μ = 0.4, e = 0.5, R = 0.1 m")
    write_csv("test6.csv", rows, list(rows[0].keys()))


def test7():
    rows = []
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    dense = np.geomspace(0.1, 22, 300)
    for (name, mat), mk in zip((("Al_alloy", C.AL), ("copper", C.COPPER)), ("o", "s")):
        res = [C.run7(mat, w0) for w0 in W0S]
        for r in res:
            L = r["limit"]
            rows.append(dict(material=name, w0=r["w0"], w1_out=r["w"], w2_out=r["w2"], vt1_out=r["vt"],
                             vt2_out=r["vt2"], vn1_out=r["vn"], vn2_out=r["vn2"], w_rigid=L["w"],
                             vt_rigid=L["vt"], rigid_sliding=str(L["sliding"]),
                             sliding_fraction=r["slide_frac"]))
        r = res[-1]
        a = C.T7_MU * (1 + C.T7_E) * C.T7_V
        summary(7, f"{name} ω0={r['w0']:.3g} ω'", r["w"], r["limit"]["w"], "sliding")
        summary(7, f"{name} ω0={r['w0']:.3g} |vt'|", -r["vt"], a, "sliding")
        ax[0].plot([r["w0"] for r in res], [r["w"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
        ax[1].plot([r["w0"] for r in res], [-r["vt"] for r in res], mk, mfc="none", label=f"{name}: sudodem")
    lim = [C.t7_limits(w, C.T7_MU, C.T7_E, C.T7_V, C.T7_R) for w in dense]
    a = C.T7_MU * (1 + C.T7_E) * C.T7_V
    ax[0].plot(dense, dense - 2.5 * a / C.T7_R, "k--", lw=1, label="sliding limit ω0 − 2.5μ(1+e)v/R")
    ax[0].plot(dense, [l["w"] for l in lim], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[1].plot(dense, a + 0 * dense, "k--", lw=1, label="sliding limit μ(1+e)v")
    ax[1].plot(dense, [l["vt"] for l in lim], "k-", lw=0.8, alpha=0.5, label="rigid body (slide/roll)")
    ax[0].set_ylabel("rebound spin ω' [rad/s] (both spheres)")
    ax[1].set_ylabel("tangential COM speed |vt'| [m/s] (both spheres)")
    for x in ax:
        x.set_xlabel("initial spin ω0 [rad/s]")
        x.set_xscale("log")
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
    ax[0].set_ylim(-3.5, 19)
    fig.suptitle("Test 7: two identical spheres, v = ∓0.2 m/s, surfaces at ±Rω0, μ = 0.4, e = 0.5")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "test7.png"), dpi=120)
    plt.close(fig)
    write_csv("test7.csv", rows, list(rows[0].keys()))


def test8():
    rows, series = [], []
    for (name, mat, case), mk in zip((("Al_alloy", C.AL, "A"), ("Al_alloy", C.AL, "B"),
                                      ("nylon", C.NYLON, "A"), ("nylon", C.NYLON, "B")),
                                     ("o", "s", "^", "v")):
        res = [C.run8(mat, w0, case) for w0 in W0S]
        spin_rows(f"{name}_case{case}", res, rows, 8)
        series.append((f"{name} case {case}", res, mk))
    spin_plot(8, series, C.T8_MU, C.T8_E, C.T8_V, C.T8_R1,
              "Test 8: sphere (R = 0.1 m) on a quasi-rigid sphere (R = 0.5 m, ρ×1000), μ = 0.4, e = 0.5")
    write_csv("test8.csv", rows, list(rows[0].keys()))


def main():
    os.makedirs(OUT, exist_ok=True)
    t00 = time.time()
    steps = [
        ("1", lambda: hertz_tests(1, (("glass", C.GLASS), ("limestone", C.LIMESTONE)), C.run1)),
        ("2", lambda: hertz_tests(2, (("Al_alloy", C.AL_T2), ("Mg_alloy", C.MG)), C.run2)),
        ("3", test3), ("4", test4), ("5", test5), ("6", test6), ("7", test7), ("8", test8),
    ]
    for name, fn in steps:
        t0 = time.time()
        fn()
        print(f"test {name}: {time.time() - t0:.1f} s", flush=True)
    print(f"total {time.time() - t00:.1f} s; output in {OUT}\n")
    print(f"{'test':>4}  {'quantity':<34} {'sudodem':>13} {'expected':>13} {'rel.err':>9}")
    for test, what, sim, ref, err, note in SUMMARY:
        print(f"{test:>4}  {what:<34} {sim:13.6g} {ref:13.6g} {100 * err:8.3f}%  {note}")
    with open(os.path.join(OUT, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["test", "quantity", "sudodem", "expected", "rel_error", "regime"])
        for row in SUMMARY:
            w.writerow([row[0], row[1], f"{row[2]:.10g}", f"{row[3]:.10g}", f"{row[4]:.6g}", row[5]])


if __name__ == "__main__":
    main()
