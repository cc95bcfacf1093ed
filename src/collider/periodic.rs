//! The periodic broad phase: which pairs of bodies overlap through which periodic image.
//!
//! Each body's (Verlet-enlarged) world box is taken to reduced cell coordinates u = H⁻¹ x (the
//! bounding box of its image there, so sheared cells are handled conservatively), wrapped by the
//! integer part w of its centre into the unit cell, and copied once per face it crosses (ghost
//! images at offsets o ∈ {−1, 0, 1}ᴰ). One sort-and-sweep over all boxes along the first axis
//! finds the overlapping boxes; a pair of boxes (a, oₐ), (b, o_b) says that body b's image at
//! x_b + H s, s = wₐ − w_b + o_b − oₐ, overlaps body a. A body whose box spans half the cell or
//! more along an axis is an error naming it (it could meet its own image or two images of a
//! neighbour, which one shift per pair cannot describe).

use crate::cell::{Cell, CellShift};
use crate::error::SimError;
use crate::math::Real;
use rustc_hash::FxHashMap;

/// The wrap counts of the bodies (indexed by id; zero for the bodies not in `finite`), and the
/// overlapping pairs `(a, b, shift of b)`.
pub type ImagePairs = (Vec<[i32; 3]>, Vec<(u32, u32, CellShift)>);

/// A body's wrapped box in reduced coordinates.
struct RBox {
    body: u32,
    offset: [i8; 3],
    lo: [Real; 3],
    hi: [Real; 3],
}

/// The wrap counts `w` (integer part of the reduced centre) of the bodies of `finite` (by id), and every
/// pair `(a, b, s)` (a < b) whose boxes overlap through the image shift `s` of b. `lo`, `hi` are
/// the world boxes (`dim` values per body, indexed by body id); `accept(a, b)` filters the pairs
/// (masks, dynamic). Pairs come sorted by `(a, b)`.
pub fn image_pairs(
    finite: &[u32],
    lo: &[Real],
    hi: &[Real],
    cell: &Cell,
    accept: impl Fn(u32, u32) -> bool,
) -> Result<ImagePairs, SimError> {
    let n = cell.dim;
    let hinv = cell
        .h
        .try_inverse()
        .ok_or_else(|| SimError::Invalid("the periodic cell is degenerate (hSize has no inverse)".into()))?;
    let mut boxes: Vec<RBox> = Vec::with_capacity(finite.len() + finite.len() / 4);
    let nb = finite.iter().map(|&b| b as usize + 1).max().unwrap_or(0);
    let mut wraps = vec![[0i32; 3]; nb];
    for &b in finite {
        let bi = b as usize;
        let mut c = [0.0; 3];
        let mut e = [0.0; 3];
        for k in 0..n {
            c[k] = 0.5 * (lo[bi * n + k] + hi[bi * n + k]);
            e[k] = 0.5 * (hi[bi * n + k] - lo[bi * n + k]);
        }
        let mut uc = [0.0; 3];
        let mut ue = [0.0; 3];
        for k in 0..n {
            for j in 0..n {
                uc[k] += hinv[(k, j)] * c[j];
                ue[k] += hinv[(k, j)].abs() * e[j];
            }
            if !(uc[k].is_finite() && ue[k].is_finite()) {
                return Err(SimError::NonFinite(format!("body #{b} has a non-finite position in the periodic cell")));
            }
            if 2.0 * ue[k] >= 0.5 {
                return Err(SimError::Invalid(format!(
                    "body #{b} is too large for the periodic cell: its box (enlarged by the Verlet distance) spans {:.3} of the cell along axis {k}, which must stay below 0.5; enlarge the cell or reduce verletDist",
                    2.0 * ue[k]
                )));
            }
        }
        let mut w = [0i32; 3];
        let mut opts: [[i8; 2]; 3] = [[0, 0]; 3];
        let mut nopt = [1usize; 3];
        let mut blo = [0.0; 3];
        let mut bhi = [0.0; 3];
        for k in 0..n {
            let f = uc[k].floor();
            if f.abs() > i32::MAX as Real / 2.0 {
                return Err(SimError::Invalid(format!("body #{b} is too far from the periodic cell ({f} periods)")));
            }
            w[k] = f as i32;
            let cw = uc[k] - f;
            blo[k] = cw - ue[k];
            bhi[k] = cw + ue[k];
            if blo[k] < 0.0 {
                opts[k][1] = 1;
                nopt[k] = 2;
            } else if bhi[k] > 1.0 {
                opts[k][1] = -1;
                nopt[k] = 2;
            }
        }
        wraps[bi] = w;
        for i0 in 0..nopt[0] {
            for i1 in 0..nopt[1] {
                for i2 in 0..nopt[2] {
                    let o = [opts[0][i0], opts[1][i1], opts[2][i2]];
                    let mut l = blo;
                    let mut h = bhi;
                    for k in 0..n {
                        l[k] += o[k] as Real;
                        h[k] += o[k] as Real;
                    }
                    boxes.push(RBox { body: b, offset: o, lo: l, hi: h });
                }
            }
        }
    }
    boxes.sort_by(|a, b| a.lo[0].total_cmp(&b.lo[0]).then(a.body.cmp(&b.body)));
    let mut found: FxHashMap<(u32, u32), CellShift> = FxHashMap::default();
    let mut active: Vec<usize> = Vec::new();
    for (i, bx) in boxes.iter().enumerate() {
        active.retain(|&j| boxes[j].hi[0] >= bx.lo[0]);
        for &j in &active {
            let o = &boxes[j];
            if o.body == bx.body || !(1..n).all(|k| o.lo[k] <= bx.hi[k] && bx.lo[k] <= o.hi[k]) {
                continue;
            }
            let (a, b) = if o.body < bx.body { (o, bx) } else { (bx, o) };
            let (wa, wb) = (wraps[a.body as usize], wraps[b.body as usize]);
            let mut s: CellShift = [0; 3];
            for k in 0..n {
                let v = wa[k] as i64 - wb[k] as i64 + b.offset[k] as i64 - a.offset[k] as i64;
                s[k] = i16::try_from(v).map_err(|_| {
                    SimError::Invalid(format!(
                        "bodies #{} and #{} are {v} periods apart along axis {k}: more than the 32767 an interaction can record",
                        a.body, b.body
                    ))
                })?;
            }
            if accept(a.body, b.body) {
                found.entry((a.body, b.body)).or_insert(s);
            }
        }
        active.push(i);
    }
    let mut pairs: Vec<(u32, u32, CellShift)> = found.into_iter().map(|((a, b), s)| (a, b, s)).collect();
    pairs.sort_unstable_by_key(|p| (p.0, p.1));
    Ok((wraps, pairs))
}
