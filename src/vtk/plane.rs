//! VTK output of 2D scenes, in the plane z = 0: particles as polygons of their outline (`.vtu`),
//! walls and finite walls as line cells (`.vtu`); contacts by the generic
//! [`super::write_contacts`]. The data arrays are those of the 3D files
//! ([`super::write_particles`], [`super::write_boundaries`]) with vectors padded by z = 0; the
//! angular velocity is a scalar.

use super::{check_resolution, export, scalar_f, scalar_i, unstructured, vector, VtkScene};
use crate::contact::pcn2d::Placed2;
use crate::error::SimError;
use crate::math::{Real, Vec2, Vec3, D2};
use crate::scene::Scene;
use crate::shape::{Shape2, ShapeGeometry, ShapeSet};
use crate::state::State;
use std::path::Path;
use vtkio::model::CellType;

/// Number of outline vertices of a 2D particle at `resolution`: `4·resolution`.
pub fn vertices_per_body(resolution: usize) -> usize {
    4 * resolution
}

fn lift(v: &Vec2) -> Vec3 {
    Vec3::new(v.x, v.y, 0.0)
}

/// The outline of a 2D particle (disk or superellipse) as a counter-clockwise convex polygon of
/// `n` vertices: the support points along `n` equally spaced directions (on a shape with
/// corners the vertices gather at the corners, which is where the outline turns). `None` for
/// walls and finite walls.
pub fn outline(shape: &Shape2, state: &State<D2>, n: usize) -> Option<Vec<Vec2>> {
    if matches!(shape, Shape2::Wall(_) | Shape2::Fwall(_)) {
        return None;
    }
    let placed = Placed2::of(shape, state)?;
    Some(
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as Real / n as Real;
                placed.support(&Vec2::new(t.cos(), t.sin()))
            })
            .collect(),
    )
}

/// Write every 2D particle (disks, superellipses; erased bodies skipped) as a polygon of
/// [`vertices_per_body`] vertices ([`outline`]) in the plane z = 0 to an XML UnstructuredGrid
/// (`.vtu`). Point data, each value repeated over its body's vertices: `id`, `velocity`,
/// `angVel` (scalar, rad/s), `displacement`, `shapeKind`, `color`, `mass`.
pub fn write_particles(scene: &Scene<D2>, path: impl AsRef<Path>, resolution: usize) -> Result<(), SimError> {
    check_resolution(resolution)?;
    let n = vertices_per_body(resolution);
    let mut points = vec![];
    let mut cells = vec![];
    let (mut id, mut vel, mut angvel, mut displ, mut kind, mut color, mut mass) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for b in scene.bodies.iter().filter(|b| !b.erased) {
        let st = &b.state;
        let Some(poly) = outline(&b.shape, st, n) else { continue };
        let base = points.len();
        let wrap = scene.wrap_offset(&st.pos);
        points.extend(poly.iter().map(|p| lift(&(p + wrap))));
        cells.push((base..base + n).collect());
        let c = b.shape.color();
        for _ in 0..n {
            id.push(b.id as i32);
            vel.push(lift(&st.vel));
            angvel.push(st.ang_vel);
            displ.push(lift(&(st.pos - st.ref_pos)));
            kind.push(b.shape.kind().index() as i32);
            color.push(Vec3::new(c[0], c[1], c[2]));
            mass.push(st.mass);
        }
    }
    let point = vec![
        scalar_i("id", id),
        vector("velocity", &vel),
        scalar_f("angVel", angvel),
        vector("displacement", &displ),
        scalar_i("shapeKind", kind),
        vector("color", &color),
        scalar_f("mass", mass),
    ];
    export(unstructured(&points, cells, CellType::Polygon, point, vec![]), path.as_ref())
}

/// Write the 2D boundaries as line cells to an XML UnstructuredGrid (`.vtu`): each finite wall
/// (`fwall`) between its two vertices, each infinite wall on its line across the box of the other
/// bodies enlarged by 20 % (a unit length about the wall's position when there are none); in a
/// periodic scene also the cell's 4 edges (`id`, `shapeKind` −1), particles and contacts being
/// drawn wrapped into the cell. Cell data: `id`, `shapeKind`, `color`.
pub fn write_boundaries(scene: &Scene<D2>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let bx = super::bodies_box(scene);
    let mut points = vec![];
    let mut cells = vec![];
    let (mut id, mut kind, mut color) = (vec![], vec![], vec![]);
    for b in scene.bodies.iter().filter(|b| !b.erased) {
        let (p, q) = match &b.shape {
            Shape2::Fwall(f) => {
                let [p, q] = f.vertices(&b.state.pos, &b.state.ori);
                (p, q)
            }
            Shape2::Wall(w) => {
                let (lo, hi) = super::wall_span(&bx, &b.state.pos);
                let u = 1 - w.axis;
                let (mut p, mut q) = (Vec2::zeros(), Vec2::zeros());
                p[w.axis] = b.state.pos[w.axis];
                q[w.axis] = b.state.pos[w.axis];
                p[u] = lo[u];
                q[u] = hi[u];
                (p, q)
            }
            _ => continue,
        };
        let base = points.len();
        points.push(lift(&p));
        points.push(lift(&q));
        cells.push(vec![base, base + 1]);
        let c = b.shape.color();
        id.push(b.id as i32);
        kind.push(b.shape.kind().index() as i32);
        color.push(Vec3::new(c[0], c[1], c[2]));
    }
    if scene.periodic {
        // The periodic cell: its 4 edges (id −1, shapeKind −1).
        let h = scene.cell.h;
        let c = |a: Real, b: Real| Vec3::new(h[(0, 0)] * a + h[(0, 1)] * b, h[(1, 0)] * a + h[(1, 1)] * b, 0.0);
        for (p, q) in
            [((0.0, 0.0), (1.0, 0.0)), ((1.0, 0.0), (1.0, 1.0)), ((1.0, 1.0), (0.0, 1.0)), ((0.0, 1.0), (0.0, 0.0))]
        {
            let base = points.len();
            points.push(c(p.0, p.1));
            points.push(c(q.0, q.1));
            cells.push(vec![base, base + 1]);
            id.push(-1);
            kind.push(-1);
            color.push(Vec3::new(0.5, 0.5, 0.5));
        }
    }
    let cell = vec![scalar_i("id", id), scalar_i("shapeKind", kind), vector("color", &color)];
    export(unstructured(&points, cells, CellType::Line, vec![], cell), path.as_ref())
}

impl VtkScene for Scene<D2> {
    fn particles(&self, path: &Path, resolution: usize) -> Result<(), SimError> {
        write_particles(self, path, resolution)
    }
    fn contacts(&self, path: &Path) -> Result<(), SimError> {
        super::write_contacts(self, path)
    }
    fn boundaries(&self, path: &Path) -> Result<(), SimError> {
        write_boundaries(self, path)
    }
    fn membranes(&self, _: &Path) -> Result<(), SimError> {
        Err(SimError::Invalid("recorders: 'membranes' is 3D only (a 2D scene has no membranes)".into()))
    }
}
