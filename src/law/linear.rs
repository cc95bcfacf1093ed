//! The linear contact law with Coulomb friction, viscous damping and rolling resistance.
//!
//! - Normal force, Eq. (3a): Fn = kn·d along the normal, plus the normal viscous force of
//!   Eq. (2b) −cn·vn with cn = 2βn√(m̄ kn); the total normal force is never tensile.
//! - Shear force, Eq. (3b): Ft = rot(F't) − ks·Δu, F't carried into the new tangent plane;
//!   Coulomb cap |Ft| ≤ μ·kn·d; the viscous shear force −cs·vt (cs = 2βs√(m̄ ks)) is added
//!   only while the contact sticks.
//! - Rolling and twisting moments, Eq. (5): incremental elastic moments from the relative
//!   rotation, capped by 0.25ξβ·fn·r and 0.65βμ·fn·r.

use crate::interaction::{ContactGeom, ContactKinematics, ContactPhys};
use crate::math::{Linear, Real};
use crate::space::Space;

/// Forces and torques produced by the law on a contact.
#[derive(Clone, Copy, Debug)]
pub struct LawOutput<D: Space> {
    /// Total force on body 2 (body 1 gets the opposite).
    pub force: D::V,
    /// Torque on body 1 about its mass centre.
    pub torque1: D::A,
    /// Torque on body 2 about its mass centre.
    pub torque2: D::A,
    /// Energy dissipated by Coulomb sliding in this step: `(|Fs_trial| − |Fs_max|)·|Fs_max|/ks`
    /// (plus, for a Hertz–Mindlin contact being unloaded, the shear energy Thornton's rule releases).
    pub friction_dissipation: Real,
}

/// Apply the law to a touching pair. `pos1`, `pos2` are the mass centres, `m_eff` the
/// equivalent mass m1 m2/(m1+m2) (the dynamic body's mass against a fixed one).
pub fn apply<D: Space>(
    g: &ContactGeom<D>,
    k: &ContactKinematics<D>,
    p: &mut ContactPhys<D>,
    pos1: &D::V,
    pos2: &D::V,
    m_eff: Real,
    rolling: bool,
) -> LawOutput<D> {
    let normal =
        NormalTerms { elastic: p.kn * g.depth, damping_stiffness: p.kn, shear_scale: 1.0, cap_on_total: false };
    forces(g, k, p, pos1, pos2, m_eff, rolling, normal)
}

/// What a normal force–overlap relation gives the common part of the laws ([`forces`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct NormalTerms {
    /// Elastic normal force (≥ 0 when overlapping).
    pub elastic: Real,
    /// The stiffness of the normal viscous damping `cn = 2 βn √(m̄ k)` (the tangent stiffness).
    pub damping_stiffness: Real,
    /// Factor on the carried elastic shear force before the increment (1, or the decrease of the
    /// tangential stiffness of a Hertz–Mindlin contact being unloaded).
    pub shear_scale: Real,
    /// Cap the shear force at μ times the total (elastic + viscous, non-tensile) normal force
    /// rather than the elastic one (the Hertz–Mindlin law: a sliding impact then transfers the
    /// tangential impulse μ m(1+e)vn of rigid-body theory).
    pub cap_on_total: bool,
}

/// The part common to the laws: normal viscous force, incremental shear force with its Coulomb
/// cap and viscous part, torques, rolling and twisting moments. `p.kn` and `p.ks` are the
/// current secant normal and tangent shear stiffnesses.
#[allow(clippy::too_many_arguments)]
pub(crate) fn forces<D: Space>(
    g: &ContactGeom<D>,
    k: &ContactKinematics<D>,
    p: &mut ContactPhys<D>,
    pos1: &D::V,
    pos2: &D::V,
    m_eff: Real,
    rolling: bool,
    normal: NormalTerms,
) -> LawOutput<D> {
    let n = g.normal;
    // Normal: elastic + viscous, never tensile.
    let fn_el = normal.elastic;
    let vn = k.rel_vel.dot(&n);
    let cn = if p.betan > 0.0 { 2.0 * p.betan * (m_eff * normal.damping_stiffness).sqrt() } else { 0.0 };
    let mut fn_visc = -cn * vn;
    if fn_el + fn_visc < 0.0 {
        fn_visc = -fn_el;
    }
    p.normal_viscous = fn_visc;

    // Shear: rotate the previous elastic shear force, add the increment, cap.
    let mut fs = D::rotate_tangential(&p.shear_force, &k.prev_normal, &n, k.twist_angle);
    let mut friction_dissipation = 0.0;
    if normal.shear_scale != 1.0 {
        // The elastic shear energy ½|Fs|²/ks_old, ks_old = ks/s, falls to s times itself: the
        // released part counts as dissipated (Thornton's unloading, micro-slip).
        let s = normal.shear_scale;
        if p.ks > 0.0 {
            friction_dissipation = 0.5 * fs.norm2() * s * (1.0 - s) / p.ks;
        }
        fs = fs * s;
    }
    fs -= g.shear_inc * p.ks;
    let max_fs = p.tan_phi * if normal.cap_on_total { fn_el + fn_visc } else { fn_el };
    let fs2 = fs.norm2();
    p.sliding = fs2 > max_fs * max_fs;
    if p.sliding {
        if p.ks > 0.0 {
            friction_dissipation += (fs2.sqrt() - max_fs.max(0.0)) * max_fs.max(0.0) / p.ks;
        }
        fs = if fs2 > 0.0 { fs * (max_fs / fs2.sqrt()) } else { fs };
        p.shear_viscous = D::V::zero();
    } else if p.betas > 0.0 {
        let vt = k.rel_vel - n * vn;
        let cs = 2.0 * p.betas * (m_eff * p.ks).sqrt();
        p.shear_viscous = vt * (-cs);
    } else {
        p.shear_viscous = D::V::zero();
    }
    p.shear_force = fs;
    let force = n * (fn_el + fn_visc) + fs + p.shear_viscous;
    let c = g.contact_point;
    let mut torque1 = D::cross(&(c - *pos1), &(-force));
    let mut torque2 = D::cross(&(c - *pos2), &force);

    // Rolling and twisting resistance, Eq. (5).
    if rolling {
        if let Some(rs) = p.rolling.as_deref_mut() {
            let rp = &rs.params;
            let fn_abs = fn_el;
            let dtw = D::ang_along(&k.rel_rot, &n);
            let droll = k.rel_rot - dtw;
            let mut mr = D::rotate_ang_frame(&rs.moment_bending, &k.prev_normal, &n) - droll * rp.kr;
            // Keep only the part normal to n (round-off of the frame rotation).
            mr = mr - D::ang_along(&mr, &n);
            if let Some(cap) = rp.roll_cap {
                let lim = cap * fn_abs;
                let m = mr.norm();
                if m > lim {
                    mr = mr * (lim / m);
                }
            }
            let mut mt = D::ang_along(&rs.moment_twist, &n) - dtw * rp.ktw;
            let lim_t = rp.twist_cap * fn_abs;
            let m = mt.norm();
            if m > lim_t {
                mt = mt * (lim_t / m);
            }
            rs.moment_bending = mr;
            rs.moment_twist = mt;
            let mtot = mr + mt;
            torque2 += mtot;
            torque1 -= mtot;
        }
    }
    LawOutput { force, torque1, torque2, friction_dissipation }
}
