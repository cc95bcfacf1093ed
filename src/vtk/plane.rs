//! VTK output of 2D scenes, in the plane z = 0: particles as polygons of their outline (`.vtu`),
//! contacts as lines (`.vtp`), walls and finite walls as line cells (`.vtu`). The data arrays
//! are those of the 3D files ([`super::write_particles`], [`super::write_contacts`],
//! [`super::write_boundaries`]) with vectors padded by z = 0; the angular velocity is a scalar.

use super::{check_resolution, export, scalar_f, scalar_i, unstructured, vector, VtkScene};
use crate::bounding_volume::Aabb;
use crate::contact::pcn2d::Placed2;
use crate::error::SimError;
use crate::math::{Real, Vec2, Vec3, D2};
use crate::scene::Scene;
use crate::shape::{Shape2, ShapeGeometry, ShapeSet};
use crate::state::State;
use std::path::Path;
use vtkio::model::{Attribute, Attributes, CellType, DataSet, PolyDataPiece, VertexNumbers};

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
        points.extend(poly.iter().map(lift));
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

fn is_particle(s: &Shape2) -> bool {
    !matches!(s, Shape2::Wall(_) | Shape2::Fwall(_))
}

/// Write every real 2D interaction as a line cell to an XML PolyData file (`.vtp`), as
/// [`super::write_contacts`] (a wall or finite-wall end is the contact point).
pub fn write_contacts(scene: &Scene<D2>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let mut points = vec![];
    let (mut id1, mut id2, mut fnorm, mut fs, mut depth, mut normal) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    for i in &scene.interactions.list {
        let Some(c) = i.contact.as_deref() else { continue };
        let end = |id: u32, shift: Vec2| {
            let b = &scene.bodies[id as usize];
            lift(&if is_particle(&b.shape) { b.state.pos + shift } else { c.geom.contact_point })
        };
        points.push(end(i.id1, Vec2::zeros()));
        points.push(end(i.id2, scene.image_shift(i)));
        id1.push(i.id1 as i32);
        id2.push(i.id2 as i32);
        fnorm.push(c.phys.kn * c.geom.depth + c.phys.normal_viscous);
        fs.push(lift(&c.phys.shear_force));
        depth.push(c.geom.depth);
        normal.push(lift(&c.geom.normal));
    }
    let n = id1.len() as u64;
    let cell: Vec<Attribute> = vec![
        scalar_i("id1", id1),
        scalar_i("id2", id2),
        scalar_f("normalForce", fnorm),
        vector("shearForce", &fs),
        scalar_f("depth", depth),
        vector("normal", &normal),
    ];
    let lines = VertexNumbers::XML { connectivity: (0..2 * n).collect(), offsets: (1..=n).map(|k| 2 * k).collect() };
    let piece = PolyDataPiece {
        points: super::flat(&points).into(),
        verts: None,
        lines: Some(lines),
        polys: None,
        strips: None,
        data: Attributes { point: vec![], cell },
    };
    export(DataSet::inline(piece), path.as_ref())
}

/// The box of the particles and finite walls (`None` when there are none).
fn bodies_box(scene: &Scene<D2>) -> Option<Aabb<D2>> {
    let mut bx: Option<Aabb<D2>> = None;
    for b in scene.bodies.iter().filter(|b| !b.erased && !matches!(b.shape, Shape2::Wall(_))) {
        let a = b.shape.aabb(&b.state.pos, &b.state.ori);
        if !(a.min.iter().chain(a.max.iter()).all(|x| x.is_finite())) {
            continue;
        }
        bx = Some(match bx {
            None => a,
            Some(o) => Aabb { min: o.min.inf(&a.min), max: o.max.sup(&a.max) },
        });
    }
    bx
}

/// Write the 2D boundaries as line cells to an XML UnstructuredGrid (`.vtu`): each finite wall
/// (`fwall`) between its two vertices, each infinite wall on its line across the box of the other
/// bodies enlarged by 20 % (a unit length about the wall's position when there are none). Cell
/// data: `id`, `shapeKind`, `color`.
pub fn write_boundaries(scene: &Scene<D2>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let bx = bodies_box(scene);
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
                let (lo, hi) = match &bx {
                    Some(a) => {
                        let c = (a.min + a.max) * 0.5;
                        let h = (a.max - a.min) * 0.6;
                        let h = h.map(|x| x.max(1e-3 * h.max()).max(1e-12));
                        (c - h, c + h)
                    }
                    None => (b.state.pos - Vec2::repeat(0.5), b.state.pos + Vec2::repeat(0.5)),
                };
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
    let cell = vec![scalar_i("id", id), scalar_i("shapeKind", kind), vector("color", &color)];
    export(unstructured(&points, cells, CellType::Line, vec![], cell), path.as_ref())
}

impl VtkScene for Scene<D2> {
    fn particles(&self, path: &Path, resolution: usize) -> Result<(), SimError> {
        write_particles(self, path, resolution)
    }
    fn contacts(&self, path: &Path) -> Result<(), SimError> {
        write_contacts(self, path)
    }
    fn boundaries(&self, path: &Path) -> Result<(), SimError> {
        write_boundaries(self, path)
    }
}
