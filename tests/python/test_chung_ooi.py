"""Chung & Ooi (2011) benchmark of the Hertz–Mindlin law (Granular Matter 13:643-656), tests 1-8,
on subsets of the parameter sets (the full sets: examples/validation/chung_ooi.py). Scene set-up,
materials, time steps and conventions: examples/validation/chung_ooi_cases.py (rigid plane = wall
with young = 1e30; normal z, tangential +y, spin about +x, contact-point slip velocity vt + Rω;
en = e, no tangential damping; gravity off).

- Tests 1-3 vs Hertz theory (the md file's formulas): δmax, Fmax, tc within 1 %; restitution
  −v'/v within 1 % of the input e. Time steps: test 1 dt = 1e-7 s (≈ 400 steps per contact),
  test 2 dt = 2e-7 s (≈ 3700), test 3 dt = 1e-8 s (≈ 600-1300).
- Tests 4-8 vs the rigid-body sliding limits within 2 % where the contact slides throughout (large
  angles / spins, checked with the contact's isSliding flag at every contact step). There the
  tangential impulse is μ times the normal impulse m(1+e)vn: with a = μ(1+e)vn the COM's
  tangential velocity changes by a and Rω by 2.5a (I = 0.4 m R²), whatever the stiffness. Both
  these changes and the md file's outputs (e_t, ω', rebound angle, ψ2, β, …) are checked.
- Sticking regime (small angles / spins): only Coulomb bounds, which hold for any tangential
  stiffness: |tangential impulse| ≤ μ × normal impulse, hence |Δvt| ≤ a, |RΔω| ≤ 2.5a, e_t ≤ 1;
  and that the contact does not slide throughout.
"""
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "validation"))
import chung_ooi_cases as C  # noqa: E402

HERTZ_TOL = 0.01
SLIDE_TOL = 0.02
BOUND_TOL = 1e-3  # slack on the Coulomb bounds for time discretisation


def rel(a, b):
    return abs(a - b) / abs(b)


def check(label, sim, ref, tol):
    assert rel(sim, ref) <= tol, f"{label}: sudodem {sim:.6g}, expected {ref:.6g} ({100 * rel(sim, ref):.2f} % > {100 * tol:g} %)"


# ------------------------------------------------------------------------------------ formulas
def test_md_computed_values_follow_from_the_formulas():
    """The md file's "(computed)" Hertz values agree with its formulas (to their rounding)."""
    cases = [
        (C.hertz_pair(C.GLASS, 0.010, 20.0), 274e-6, 10.7e3, 40e-6),
        (C.hertz_pair(C.LIMESTONE, 0.010, 20.0), 368e-6, 7.1e3, 54e-6),
        (C.hertz_plane(C.AL_T2, 0.10, 0.2), 49.7e-6, 11.4e3, 0.73e-3),
        (C.hertz_plane(C.MG, 0.10, 0.2), 52.1e-6, 7.2e3, 0.77e-3),
    ]
    for h, d, f, t in cases:
        assert rel(h["dmax"], d) < 0.005 and rel(h["fmax"], f) < 0.01 and rel(h["tc"], t) < 0.01, (h, d, f, t)


# ------------------------------------------------------------------------------ tests 1 and 2
def _hertz_checks(r, label):
    h = r["theory"]
    check(f"{label} δmax", r["dmax"], h["dmax"], HERTZ_TOL)
    check(f"{label} Fmax", r["fmax"], h["fmax"], HERTZ_TOL)
    check(f"{label} tc", r["tc"], h["tc"], HERTZ_TOL)


@pytest.mark.parametrize("name", ["glass", "limestone"])
def test1_two_identical_spheres_hertz(name):
    mat = {"glass": C.GLASS, "limestone": C.LIMESTONE}[name]
    r = C.run1(mat)
    _hertz_checks(r, f"test 1 {name}")
    # elastic (e = 1, no damping): both spheres rebound at 10 m/s, no tangential motion
    check("test 1 rebound speed 1", r["vn"], 10.0, 1e-3)
    check("test 1 rebound speed 2", r["vn2"], 10.0, 1e-3)
    assert abs(r["vt"]) < 1e-9 and abs(r["w"]) < 1e-9


@pytest.mark.parametrize("name", ["Al", "Mg"])
def test2_sphere_on_rigid_plane_hertz(name):
    mat = {"Al": C.AL_T2, "Mg": C.MG}[name]
    r = C.run2(mat)
    _hertz_checks(r, f"test 2 {name}")
    check("test 2 rebound speed", r["vn"], 0.2, 1e-3)


# ------------------------------------------------------------------------------------- test 3
@pytest.mark.parametrize("name", ["Al2O3", "cast_iron"])
def test3_restitution_equals_input(name):
    mat = {"Al2O3": C.AL2O3, "cast_iron": C.CAST_IRON}[name]
    for e in (0.2, 0.4, 0.6, 0.8, 1.0):
        r = C.run3(mat, e)
        check(f"test 3 {name} e={e}", r["e_meas"], e, HERTZ_TOL)


# ------------------------------------------------------------------------------------- test 4
@pytest.mark.parametrize("theta", [45, 65, 85])
def test4_oblique_sliding_limit(theta):
    r = C.run4(C.AL2O3, theta)
    mu, e, v, R = C.T4_MU, C.T4_E, C.T4_V, C.T4_R
    th = math.radians(theta)
    vn, vt = v * math.cos(th), v * math.sin(th)
    a = mu * (1 + e) * vn
    assert r["slide_frac"] == 1.0, f"θ={theta}: expected sliding throughout, {r['slide_frac']:.3f}"
    check(f"θ={theta} restitution", r["vn"] / vn, e, HERTZ_TOL)
    check(f"θ={theta} Δvt", vt - r["vt"], a, SLIDE_TOL)
    check(f"θ={theta} RΔω", -R * r["w"], 2.5 * a, SLIDE_TOL)
    L = C.t4_limits(theta, mu, e, v, R)
    check(f"θ={theta} e_t", r["et"], 1 - mu * (1 + e) / math.tan(th), SLIDE_TOL)
    check(f"θ={theta} 1 - e_t", 1 - r["et"], 1 - L["et"], SLIDE_TOL)
    check(f"θ={theta} ω'", r["w"], L["w"], SLIDE_TOL)
    check(f"θ={theta} rebound angle", r["angle"], L["angle"], SLIDE_TOL)


@pytest.mark.parametrize("theta", [5, 25])
def test4_oblique_sticking_bounds(theta):
    r = C.run4(C.AL2O3, theta)
    mu, e, v, R = C.T4_MU, C.T4_E, C.T4_V, C.T4_R
    vn = v * math.cos(math.radians(theta))
    L = C.t4_limits(theta, mu, e, v, R)
    assert r["slide_frac"] < 1.0, "small angle: the contact must stick for part of the impact"
    assert r["et"] <= 1.0 + BOUND_TOL
    assert abs(r["w"]) <= abs(L["w"]) * (1 + BOUND_TOL)  # |RΔω| ≤ 2.5 μ(1+e) vn
    assert r["angle"] >= L["angle"] - BOUND_TOL * abs(L["angle"])
    check(f"θ={theta} restitution", r["vn"] / vn, e, HERTZ_TOL)


# ------------------------------------------------------------------------------------- test 5
@pytest.mark.parametrize("vt", [15.0, 21.0])
def test5_oblique_sliding_limit(vt):
    r = C.run5(C.STEEL, vt)
    assert r["slide_frac"] == 1.0
    check(f"vt={vt} ψ1 - ψ2", r["psi1"] - r["psi2"], 7.0, SLIDE_TOL)  # 3.5 μ(1+e) vn / (μ vn)
    check(f"vt={vt} ψ2", r["psi2"], r["psi1"] - 7.0, SLIDE_TOL)
    check(f"vt={vt} -Rω'/(μ vn)", r["spin"], 5.0, SLIDE_TOL)
    check(f"vt={vt} Δvt/(μ vn)", (vt - r["vt"]) / (C.T5_MU * C.T5_VN), 2.0, SLIDE_TOL)


@pytest.mark.parametrize("vt", [1.0, 5.0])
def test5_oblique_sticking_bounds(vt):
    r = C.run5(C.STEEL, vt)
    assert r["slide_frac"] < 1.0
    assert abs(r["psi2"] - r["psi1"]) <= 7.0 * (1 + BOUND_TOL)
    assert abs(r["spin"]) <= 5.0 * (1 + BOUND_TOL)
    assert abs(vt - r["vt"]) / (C.T5_MU * C.T5_VN) <= 2.0 * (1 + BOUND_TOL)


# --------------------------------------------------------------------------- tests 6 and 8
def _spin_sliding(r, w0, R, mu, e, vn, label):
    # With damping (e < 1) the first few steps of the contact stick: the cap μ(Fn_el + Fn_visc)
    # grows as δ^(1/4) at first contact, faster than the shear trial force ks(δ)Δu ∝ δ^(1/2).
    a = mu * (1 + e) * vn
    assert r["slide_frac"] > 0.95, f"{label}: expected sliding (nearly) throughout, {r['slide_frac']:.3f}"
    check(f"{label} restitution", r["vn"] / vn, e, HERTZ_TOL)
    check(f"{label} vt' (= -μ(1+e)vn)", -r["vt"], a, SLIDE_TOL)
    check(f"{label} R(ω0 - ω') (= 2.5μ(1+e)vn)", R * (w0 - r["w"]), 2.5 * a, SLIDE_TOL)
    L = C.t6_limits(w0, mu, e, vn, R)
    check(f"{label} β", r["beta"], 3.5 * a / (R * w0) - 1, SLIDE_TOL)
    check(f"{label} 1 + β", 1 + r["beta"], 1 + L["beta"], SLIDE_TOL)
    check(f"{label} rebound angle", r["angle"], L["angle"], SLIDE_TOL)


def _spin_sticking(r, w0, R, mu, e, vn):
    a = mu * (1 + e) * vn
    L = C.t6_limits(w0, mu, e, vn, R)
    assert r["slide_frac"] < 1.0
    assert abs(r["vt"]) <= a * (1 + BOUND_TOL)
    assert abs(R * (w0 - r["w"])) <= 2.5 * a * (1 + BOUND_TOL)
    # |tangential impulse| ≤ μ m(1+e)vn  ⇒  -2 - β_sl ≤ β ≤ β_sl
    assert -2 - L["beta"] - BOUND_TOL <= r["beta"] <= L["beta"] + BOUND_TOL


@pytest.mark.parametrize("w0", [8.0, 21.0])
def test6_spin_sliding_limit(w0):
    r = C.run6(C.AL, w0)
    _spin_sliding(r, w0, C.T6_R, C.T6_MU, C.T6_E, C.T6_VN, f"test 6 ω0={w0}")


@pytest.mark.parametrize("w0", [1.0, 3.0])
def test6_spin_sticking_bounds(w0):
    r = C.run6(C.AL, w0)
    _spin_sticking(r, w0, C.T6_R, C.T6_MU, C.T6_E, C.T6_VN)


@pytest.mark.parametrize("w0", [8.0, 21.0])
def test8_quasi_rigid_sphere_sliding_limit(w0):
    r = C.run8(C.AL, w0, "A")
    _spin_sliding(r, w0, C.T8_R1, C.T8_MU, C.T8_E, C.T8_V, f"test 8 ω0={w0}")


@pytest.mark.parametrize("w0", [1.0, 3.0])
def test8_quasi_rigid_sphere_sticking_bounds(w0):
    r = C.run8(C.AL, w0, "A")
    _spin_sticking(r, w0, C.T8_R1, C.T8_MU, C.T8_E, C.T8_V)


# ------------------------------------------------------------------------------------- test 7
def _t7(w0):
    r = C.run7(C.AL, w0)
    # mirror symmetry of the pair: opposite tangential velocities, the same spin vector
    assert abs(r["vt"] + r["vt2"]) <= 1e-6 * max(abs(r["vt"]), 1e-9)
    assert abs(r["w"] - r["w2"]) <= 1e-6 * max(abs(r["w"]), 1e-9)
    check(f"ω0={w0} restitution", r["vn"] / C.T7_V, C.T7_E, HERTZ_TOL)
    return r, C.T7_MU * (1 + C.T7_E) * C.T7_V


@pytest.mark.parametrize("w0", [8.0, 21.0])  # rigid-body sliding threshold: Rω0 = 3.5 μ(1+e) v, ω0 = 4.2
def test7_two_spinning_spheres_sliding_limit(w0):
    r, a = _t7(w0)
    R = C.T7_R
    assert r["slide_frac"] > 0.95  # see _spin_sliding
    check(f"ω0={w0} |vt'| (= μ(1+e)v)", -r["vt"], a, SLIDE_TOL)
    check(f"ω0={w0} R(ω0 - ω') (= 2.5μ(1+e)v)", R * (w0 - r["w"]), 2.5 * a, SLIDE_TOL)
    check(f"ω0={w0} ω'", r["w"], C.t7_limits(w0, C.T7_MU, C.T7_E, C.T7_V, R)["w"], SLIDE_TOL)


@pytest.mark.parametrize("w0", [1.0, 3.0])
def test7_two_spinning_spheres_sticking_bounds(w0):
    r, a = _t7(w0)
    assert r["slide_frac"] < 1.0
    assert abs(r["vt"]) <= a * (1 + BOUND_TOL)
    assert abs(C.T7_R * (w0 - r["w"])) <= 2.5 * a * (1 + BOUND_TOL)
