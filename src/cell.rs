//! The periodic cell (YADE/SudoDEM's `Cell`, `O.periodic = True`).
//!
//! The cell is the parallelepiped spanned by the columns of `hSize` (H). Space is tiled by its
//! images: a body at x has images at x + H s for every integer vector s. Positions are **not
//! wrapped** (a body leaving through one face keeps moving; the collider finds its images), so
//! displacements and trajectories stay continuous; [`Cell::wrap_pt`] gives the wrapped point.
//!
//! **Homogeneous deformation.** The cell moves with the velocity gradient L (`velGrad`): each step
//! H ← E H and `trsf` ← E `trsf` with E = exp(L Δt), so for a constant L the cell is exactly
//! H(t) = exp(t L) H(0) (to round-off). With `homoDeform` > 0 the bodies follow the cell:
//! their velocity is split into the mean field L x and a fluctuation u = v − L x; the fluctuation
//! is integrated by the forces (and damped), the position follows x ← E x + u Δt, and the stored
//! velocity is v = u + L x at the new position. A contact-free body at rest in the mean field
//! (u = 0) therefore moves exactly affinely with the cell, and a change of L keeps every body's
//! fluctuation (its velocity jumps by ΔL x, as YADE's `homoDeform`). `homoDeform = 0`: bodies are
//! integrated as without a cell (only the cell and the images move).
//!
//! The same code serves 2D and 3D: matrices are 3 × 3, a 2D cell uses the upper-left 2 × 2 block
//! (the third column of H is the unit z vector and L has no z row or column).

use crate::error::SimError;
use crate::math::{Linear, Real, Vec3};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// 3 × 3 matrix of the cell.
pub type Mat3 = Matrix3<Real>;

/// Integer shift of a periodic image: body 2 of an interaction is seen at x₂ + H·s.
pub type CellShift = [i16; 3];

/// The periodic cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Dimension (2 or 3).
    pub dim: usize,
    /// `hSize`: the cell's base vectors as columns.
    pub h: Mat3,
    /// `trsf`: the transformation accumulated since it was last reset (the deformation gradient F).
    pub trsf: Mat3,
    /// `velGrad`: the velocity gradient L deforming the cell.
    pub vel_grad: Mat3,
    /// `nextVelGrad`: when set, becomes `velGrad` at the start of the next step.
    pub next_vel_grad: Option<Mat3>,
    /// The velocity gradient of the last step (the mean field the stored velocities include).
    pub prev_vel_grad: Mat3,
    /// `refSize`: the box size given to `setBox`.
    pub ref_size: Vec3,
    /// `homoDeform`: > 0 bodies follow the cell's deformation (module docs), 0 they do not.
    pub homo_deform: i32,
    /// `hSize` when the contact forces were last computed (the interaction loop records it): a
    /// controller running after the integrator knows how much strain its measurement has not seen.
    pub h_at_forces: Mat3,
}

impl Cell {
    /// A unit cell of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Cell {
            dim,
            h: Mat3::identity(),
            trsf: Mat3::identity(),
            vel_grad: Mat3::zeros(),
            next_vel_grad: None,
            prev_vel_grad: Mat3::zeros(),
            ref_size: Vec3::new(1.0, 1.0, 1.0),
            homo_deform: 2,
            h_at_forces: Mat3::identity(),
        }
    }

    /// `setBox(size)`: an axis-aligned box of the given edge lengths (the first `dim` entries
    /// are used); `trsf` is reset to the identity.
    pub fn set_box(&mut self, size: &[Real]) -> Result<(), SimError> {
        if size.len() != self.dim {
            return Err(SimError::range("size", size.len(), &format!("must have {} components", self.dim)));
        }
        for (k, &x) in size.iter().enumerate() {
            if !(x.is_finite() && x > 0.0) {
                return Err(SimError::range(&format!("size[{k}]"), x, "must be a finite number > 0"));
            }
        }
        let mut h = Mat3::identity();
        let mut r = Vec3::new(1.0, 1.0, 1.0);
        for k in 0..self.dim {
            h[(k, k)] = size[k];
            r[k] = size[k];
        }
        self.h = h;
        self.h_at_forces = h;
        self.ref_size = r;
        self.trsf = Mat3::identity();
        Ok(())
    }

    /// Set `hSize`, checking that it spans a cell of positive volume (2D: the z column and row
    /// are forced to the unit vector).
    pub fn set_h(&mut self, mut h: Mat3) -> Result<(), SimError> {
        if self.dim == 2 {
            h[(0, 2)] = 0.0;
            h[(1, 2)] = 0.0;
            h[(2, 0)] = 0.0;
            h[(2, 1)] = 0.0;
            h[(2, 2)] = 1.0;
        }
        if !(h.iter().all(|x| x.is_finite()) && h.determinant() > 0.0) {
            return Err(SimError::range("hSize", format!("{h:?}"), "must be finite with a positive determinant"));
        }
        self.h = h;
        self.h_at_forces = h;
        Ok(())
    }

    /// Set `velGrad` (2D: the z row and column are zeroed).
    pub fn set_vel_grad(&mut self, mut l: Mat3) -> Result<(), SimError> {
        if self.dim == 2 {
            for k in 0..3 {
                l[(2, k)] = 0.0;
                l[(k, 2)] = 0.0;
            }
        }
        if !l.iter().all(|x| x.is_finite()) {
            return Err(SimError::range("velGrad", format!("{l:?}"), "must be finite"));
        }
        self.vel_grad = l;
        Ok(())
    }

    /// `volume`: det H (the area in 2D).
    pub fn volume(&self) -> Real {
        self.h.determinant()
    }

    /// `size`: the lengths of the base vectors.
    pub fn size(&self) -> Vec3 {
        Vec3::new(self.h.column(0).norm(), self.h.column(1).norm(), self.h.column(2).norm())
    }

    /// `hSize0`: `trsf⁻¹ · hSize`, the cell before the transformation accumulated in `trsf`.
    pub fn h0(&self) -> Mat3 {
        self.trsf.try_inverse().unwrap_or_else(Mat3::identity) * self.h
    }

    /// Reduced (cell) coordinates of a point: H⁻¹ x.
    pub fn reduced(&self, x: &Vec3) -> Vec3 {
        self.h.try_inverse().unwrap_or_else(Mat3::identity) * x
    }

    /// `wrapPt`: the image of `x` inside the cell (reduced coordinates in [0, 1)).
    pub fn wrap_pt(&self, x: &Vec3) -> Vec3 {
        let u = self.reduced(x);
        let mut f = Vec3::zeros();
        for k in 0..self.dim {
            f[k] = u[k].floor();
        }
        x - self.h * f
    }

    /// The world translation H·s of an image shift.
    #[inline]
    pub fn shift_vector(&self, s: &CellShift) -> Vec3 {
        self.h * Vec3::new(s[0] as Real, s[1] as Real, s[2] as Real)
    }

    /// The velocity of an image displaced by H·s relative to the original: L·H·s with L the
    /// velocity gradient of the last step (`prev_vel_grad`: the one the cell moved with and the
    /// stored velocities include; a `velGrad` set since takes effect at the next integration).
    #[inline]
    pub fn shift_velocity(&self, s: &CellShift) -> Vec3 {
        self.prev_vel_grad * self.shift_vector(s)
    }

    /// The per-step map E = exp(L Δt) of the current velocity gradient.
    pub fn step_map(&self, dt: Real) -> Mat3 {
        (self.vel_grad * dt).exp()
    }

    /// Apply the `nextVelGrad` request, if any (start of a step).
    pub fn take_next_vel_grad(&mut self) {
        if let Some(l) = self.next_vel_grad.take() {
            self.vel_grad = l;
        }
    }

    /// Deform the cell by one step of `velGrad`: H ← E H, `trsf` ← E `trsf`; remembers the
    /// velocity gradient used (see the module docs).
    pub fn integrate(&mut self, e: &Mat3) {
        self.h = e * self.h;
        self.trsf = e * self.trsf;
        self.prev_vel_grad = self.vel_grad;
    }
}

/// An integer change of the cell's basis: H' = H·M (columns of M in the old base vectors).
pub type CellFlip = [[i32; 3]; 3];

/// The automatic flip is taken when it shrinks a body's largest span in cell coordinates at
/// least by this factor (the hysteresis keeps a shear oscillating about the break-even from
/// flipping back and forth at every step).
pub const AUTO_FLIP_GAIN: Real = 0.95;

impl Cell {
    /// The flip to the reduced basis (YADE's `flipCell` best fit): while some base vector h_j
    /// has a skew ratio r = h_j·h_i/|h_i|² along another with |r| > ½, h_j ← h_j − round(r)·h_i
    /// (Lagrange–Gauss reduction). None when the cell is already reduced. The lattice of periodic
    /// images, hence the physics, is the same in the flipped cell.
    pub fn reduction(&self) -> Option<CellFlip> {
        let n = self.dim;
        let mut h = self.h;
        let mut m = [[0i32; 3]; 3];
        for (k, row) in m.iter_mut().enumerate() {
            row[k] = 1;
        }
        let mut flipped = false;
        for _ in 0..64 {
            let mut any = false;
            for i in 0..n {
                for j in 0..n {
                    if i == j {
                        continue;
                    }
                    let hi = h.column(i).into_owned();
                    let ratio = h.column(j).dot(&hi) / hi.norm_squared();
                    if ratio.abs() > 0.5 + 1e-12 && ratio.is_finite() {
                        let k = ratio.round();
                        let hj = h.column(j) - hi * k;
                        h.set_column(j, &hj);
                        for row in m.iter_mut() {
                            row[j] -= k as i32 * row[i];
                        }
                        any = true;
                    }
                }
            }
            if !any {
                break;
            }
            flipped = true;
        }
        flipped.then_some(m)
    }

    /// How far a body of unit extent along every axis reaches in cell coordinates with base `h`:
    /// max_k Σ_j |H⁻¹_kj| (the periodic collider needs a body's span there below ½).
    pub fn span_factor(&self, h: &Mat3) -> Real {
        let Some(inv) = h.try_inverse() else { return Real::INFINITY };
        (0..self.dim).map(|k| (0..self.dim).map(|j| inv[(k, j)].abs()).sum::<Real>()).fold(0.0, Real::max)
    }

    /// The automatic flip of a sheared cell: the reduced basis when it shrinks the bodies' spans
    /// in cell coordinates ([`Self::span_factor`]) by [`AUTO_FLIP_GAIN`] or more (a 1:1 simple
    /// shear flips at γ ≈ 0.54, 1.54, …; an elongated cell sheared along its long side later).
    pub fn auto_flip(&self) -> Option<CellFlip> {
        let m = self.reduction()?;
        let mf = Mat3::from_fn(|r, c| m[r][c] as Real);
        (self.span_factor(&(self.h * mf)) < AUTO_FLIP_GAIN * self.span_factor(&self.h)).then_some(m)
    }

    /// Apply a flip `m` (unimodular): H ← H·M (and the `hSize` of the last force computation);
    /// `trsf` (the deformation) is unchanged. Returns M⁻¹, which maps an image shift s in the
    /// old basis to the shift M⁻¹·s in the new one. Errors when `m` is not an integer matrix of
    /// determinant 1 (−1 would turn the cell inside out: a negative volume) with the third row
    /// and column of the identity in 2D.
    pub fn apply_flip(&mut self, m: &CellFlip) -> Result<CellFlip, SimError> {
        let mf = Mat3::from_fn(|r, c| m[r][c] as Real);
        let ok2d = self.dim == 3 || (m[2] == [0, 0, 1] && m[0][2] == 0 && m[1][2] == 0);
        let det = mf.determinant();
        if !ok2d || (det - 1.0).abs() > 1e-9 {
            return Err(SimError::range(
                "flip",
                format!("{m:?}"),
                "must be an integer matrix of determinant 1 (in 2D acting on the first two axes only)",
            ));
        }
        let inv = mf.try_inverse().expect("unimodular");
        let mut minv = [[0i32; 3]; 3];
        for (r, row) in minv.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = inv[(r, c)].round() as i32;
            }
        }
        self.h *= mf;
        self.h_at_forces *= mf;
        Ok(minv)
    }
}

/// An image shift in a flipped basis: M⁻¹·s (`minv` from [`Cell::apply_flip`]); None when it
/// leaves the range of a shift.
pub fn flip_shift(minv: &CellFlip, s: &CellShift) -> Option<CellShift> {
    let mut o = [0i16; 3];
    for r in 0..3 {
        let v: i64 = (0..3).map(|c| minv[r][c] as i64 * s[c] as i64).sum();
        o[r] = i16::try_from(v).ok()?;
    }
    Some(o)
}

/// A body vector of dimension `D` as a 3-vector (z = 0 in 2D).
#[inline]
pub fn to3<V: Linear>(v: &V) -> Vec3 {
    let mut o = Vec3::zeros();
    for k in 0..V::LEN.min(3) {
        o[k] = v.get(k);
    }
    o
}

/// The first `V::LEN` components of a 3-vector as a body vector.
#[inline]
pub fn from3<V: Linear>(v: &Vec3) -> V {
    let mut o = V::zero();
    for k in 0..V::LEN.min(3) {
        o.set(k, v[k]);
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_velocity_gradient_gives_the_exponential() {
        let mut c = Cell::new(3);
        c.set_box(&[1.0, 2.0, 3.0]).unwrap();
        let l = Mat3::new(0.1, 0.3, 0.0, -0.2, 0.05, 0.1, 0.0, 0.4, -0.15);
        c.set_vel_grad(l).unwrap();
        let h0 = c.h;
        let dt = 1e-3;
        let e = c.step_map(dt);
        for _ in 0..1000 {
            c.integrate(&e);
        }
        let exact = (l * 1.0).exp() * h0;
        assert!((c.h - exact).norm() < 1e-12 * exact.norm(), "{}", (c.h - exact).norm());
        assert!((c.trsf * h0 - c.h).norm() < 1e-13);
        assert!((c.h0() - h0).norm() < 1e-12);
    }

    #[test]
    fn wrap_into_a_sheared_cell() {
        let mut c = Cell::new(2);
        c.set_h(Mat3::new(2.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)).unwrap();
        let x = Vec3::new(5.3, -0.4, 0.0);
        let w = c.wrap_pt(&x);
        let u = c.reduced(&w);
        assert!((0.0..1.0).contains(&u[0]) && (0.0..1.0).contains(&u[1]), "{u:?}");
        let d = c.reduced(&(x - w));
        assert!((d[0] - d[0].round()).abs() < 1e-12 && (d[1] - d[1].round()).abs() < 1e-12);
        assert!(c.set_box(&[1.0, -1.0]).is_err());
        assert!(c.set_box(&[1.0, 1.0, 1.0]).is_err());
    }
}
