//! The periodic broad phase: which pairs of bodies overlap through which periodic image.
//!
//! Each body's (Verlet-enlarged) world box is taken to reduced cell coordinates u = H⁻¹ x (the
//! bounding box of its image there, so sheared cells are handled conservatively), wrapped by the
//! integer part w of its centre into the unit cell, and copied once per face it crosses (ghost
//! images at offsets o ∈ {−1, 0, 1}ᴰ). A uniform grid in cell coordinates (spacing ≥ the largest
//! box span) finds the overlapping boxes in O(N); a pair of boxes (a, oₐ), (b, o_b) says that body b's image at
//! x_b + H s, s = wₐ − w_b + o_b − oₐ, overlaps body a. A body whose box spans half the cell or
//! more along an axis is an error naming it (it could meet its own image or two images of a
//! neighbour, which one shift per pair cannot describe).

use crate::cell::{Cell, CellShift};
use crate::error::SimError;
use crate::math::Real;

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
    let (wraps, boxes) = wrapped_boxes(finite, lo, hi, cell)?;
    let pairs = grid_pairs(&boxes, &wraps, cell.dim, &accept)?;
    Ok((wraps, pairs))
}

/// The wrap counts of the bodies and their boxes wrapped into the cell, with their ghost copies
/// (module docs).
fn wrapped_boxes(
    finite: &[u32],
    lo: &[Real],
    hi: &[Real],
    cell: &Cell,
) -> Result<(Vec<[i32; 3]>, Vec<RBox>), SimError> {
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
    Ok((wraps, boxes))
}

/// The image shift of body b relative to body a for two overlapping boxes.
fn shift_of(a: &RBox, b: &RBox, wraps: &[[i32; 3]], n: usize) -> Result<CellShift, SimError> {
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
    Ok(s)
}

#[inline]
fn boxes_overlap(a: &RBox, b: &RBox, n: usize) -> bool {
    (0..n).all(|k| a.lo[k] <= b.hi[k] && b.lo[k] <= a.hi[k])
}

/// The overlapping pairs of the wrapped boxes by a uniform grid in cell coordinates: the grid's
/// spacing along each axis is at least the largest box span there, so two overlapping boxes have
/// the cells of their lower corners at most one apart along every axis; each box is tested
/// against the boxes of the 3ᴰ cells around its own. Pairs sorted by `(a, b)`, each once (the same
/// image can be found through two ghost copies).
fn grid_pairs(
    boxes: &[RBox],
    wraps: &[[i32; 3]],
    n: usize,
    accept: &impl Fn(u32, u32) -> bool,
) -> Result<Vec<(u32, u32, CellShift)>, SimError> {
    if boxes.is_empty() {
        return Ok(vec![]);
    }
    // cells per axis: the spacing 1/m ≥ the largest span (spans are below ½, so m ≥ 2)
    let mut m = [1i64; 3];
    let mut lo0 = [0.0; 3];
    for k in 0..n {
        let span = boxes.iter().fold(0.0_f64, |a, b| a.max(b.hi[k] - b.lo[k]));
        m[k] = ((1.0 / span.max(1e-9)).floor() as i64).clamp(1, 1 << 20);
        lo0[k] = boxes.iter().fold(Real::INFINITY, |a, b| a.min(b.lo[k]));
    }
    // at most ~4 cells per box (a dilute gas in a large cell would otherwise ask for a huge
    // grid): coarser cells stay correct, the spacing only has to exceed the spans
    let cap = (4 * boxes.len()).max(64) as Real;
    let total: Real = m[..n].iter().map(|&x| x as Real).product();
    if total > cap {
        let f = (cap / total).powf(1.0 / n as Real);
        for mk in m[..n].iter_mut() {
            *mk = ((*mk as Real * f).floor() as i64).max(1);
        }
    }
    // integer cell coordinates of the lower corners, from the lowest box (ghosts reach below 0)
    let cell_of = |b: &RBox| -> [i64; 3] {
        let mut c = [0i64; 3];
        for k in 0..n {
            c[k] = ((b.lo[k] - lo0[k]) * m[k] as Real).floor() as i64;
        }
        c
    };
    let mut dims = [1i64; 3];
    let cells: Vec<[i64; 3]> = boxes.iter().map(cell_of).collect();
    for c in &cells {
        for k in 0..n {
            dims[k] = dims[k].max(c[k] + 1);
        }
    }
    let linear = |c: &[i64; 3]| -> usize { ((c[2] * dims[1] + c[1]) * dims[0] + c[0]) as usize };
    let ncells = (dims[0] * dims[1] * dims[2]) as usize;
    // boxes grouped by cell (counting sort; within a cell in box order)
    let mut start = vec![0u32; ncells + 1];
    for c in &cells {
        start[linear(c) + 1] += 1;
    }
    for i in 0..ncells {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut order = vec![0u32; boxes.len()];
    for (i, c) in cells.iter().enumerate() {
        let l = linear(c);
        order[fill[l] as usize] = i as u32;
        fill[l] += 1;
    }
    let mut found: Vec<(u32, u32, CellShift)> = Vec::with_capacity(boxes.len() * 4);
    let r = |k: usize| if k < n { -1i64..=1 } else { 0i64..=0 };
    for (i, bx) in boxes.iter().enumerate() {
        let c = cells[i];
        let own = linear(&c);
        for dz in r(2) {
            for dy in r(1) {
                for dx in r(0) {
                    let q = [c[0] + dx, c[1] + dy, c[2] + dz];
                    if (0..3).any(|k| q[k] < 0 || q[k] >= dims[k]) {
                        continue;
                    }
                    // each pair of cells once (from the lower one), each pair in a cell once
                    let l = linear(&q);
                    if l < own {
                        continue;
                    }
                    for &j in &order[start[l] as usize..start[l + 1] as usize] {
                        let j = j as usize;
                        if l == own && j <= i {
                            continue;
                        }
                        let o = &boxes[j];
                        if o.body == bx.body || !boxes_overlap(bx, o, n) {
                            continue;
                        }
                        let (a, b) = if bx.body < o.body { (bx, o) } else { (o, bx) };
                        if accept(a.body, b.body) {
                            found.push((a.body, b.body, shift_of(a, b, wraps, n)?));
                        }
                    }
                }
            }
        }
    }
    found.sort_unstable_by_key(|p| (p.0, p.1));
    found.dedup_by_key(|p| (p.0, p.1));
    Ok(found)
}

/// The reference implementation the grid replaced: one sort-and-sweep along the first axis
/// (kept to test the grid against).
#[cfg(test)]
fn sweep_pairs(
    mut boxes: Vec<RBox>,
    wraps: &[[i32; 3]],
    n: usize,
    accept: &impl Fn(u32, u32) -> bool,
) -> Result<Vec<(u32, u32, CellShift)>, SimError> {
    boxes.sort_by(|a, b| a.lo[0].total_cmp(&b.lo[0]).then(a.body.cmp(&b.body)));
    let mut found: rustc_hash::FxHashMap<(u32, u32), CellShift> = Default::default();
    let mut active: Vec<usize> = Vec::new();
    for (i, bx) in boxes.iter().enumerate() {
        active.retain(|&j| boxes[j].hi[0] >= bx.lo[0]);
        for &j in &active {
            let o = &boxes[j];
            if o.body == bx.body || !(1..n).all(|k| o.lo[k] <= bx.hi[k] && bx.lo[k] <= o.hi[k]) {
                continue;
            }
            let (a, b) = if o.body < bx.body { (o, bx) } else { (bx, o) };
            let s = shift_of(a, b, wraps, n)?;
            if accept(a.body, b.body) {
                found.entry((a.body, b.body)).or_insert(s);
            }
        }
        active.push(i);
    }
    let mut pairs: Vec<(u32, u32, CellShift)> = found.into_iter().map(|((a, b), s)| (a, b, s)).collect();
    pairs.sort_unstable_by_key(|p| (p.0, p.1));
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[allow(clippy::needless_range_loop)]
    /// The grid finds exactly the pairs (and shifts) of the sort-and-sweep, in 2D and 3D, in
    /// orthogonal and sheared cells, dense and dilute, with bodies far outside the cell.
    #[test]
    fn grid_equals_sweep() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let (mut total, mut shifted) = (0, 0);
        for case in 0..40 {
            let dim = if case % 2 == 0 { 3 } else { 2 };
            let mut cell = Cell::new(dim);
            let size: Vec<Real> = (0..dim).map(|_| rng.random_range(1.0..2.0)).collect();
            cell.set_box(&size).unwrap();
            if case % 4 >= 2 {
                cell.h[(0, 1)] = rng.random_range(-0.6..0.6);
                if dim == 3 {
                    cell.h[(1, 2)] = rng.random_range(-0.4..0.4);
                }
            }
            let nb = [5, 60, 400][case % 3];
            let r = [0.02, 0.05, 0.1][(case / 3) % 3];
            let mut lo = vec![];
            let mut hi = vec![];
            for _ in 0..nb {
                for k in 0..dim {
                    let c = rng.random_range(-3.0..3.0) * size[k];
                    let e = r * rng.random_range(0.5..1.0);
                    lo.push(c - e);
                    hi.push(c + e);
                }
            }
            let finite: Vec<u32> = (0..nb as u32).filter(|b| b % 7 != 3).collect();
            let accept = |a: u32, b: u32| (a + b) % 11 != 0;
            let (wraps, grid) = image_pairs(&finite, &lo, &hi, &cell, accept).unwrap();
            let (w2, boxes_again) = wrapped_boxes(&finite, &lo, &hi, &cell).unwrap();
            assert_eq!(w2, wraps);
            let sweep = sweep_pairs(boxes_again, &wraps, dim, &accept).unwrap();
            assert_eq!(grid, sweep, "case {case}: {} vs {} pairs", grid.len(), sweep.len());
            total += grid.len();
            shifted += grid.iter().filter(|p| p.2 != [0; 3]).count();
            if case % 3 == 2 && r >= 0.05 {
                assert!(!grid.is_empty(), "case {case} has pairs to find");
            }
        }
        eprintln!("{total} pairs, {shifted} through the faces");
        assert!(total > 1000 && shifted > 500);
    }
}
