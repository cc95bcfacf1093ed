//! VTK output for ParaView: particles as closed triangulated surfaces (`.vtu`), contacts as
//! lines (`.vtp`), boundaries (facets and walls, `.vtu`) and `.pvd` collections of a run.
//!
//! Every particle is tessellated by one generic function over its support map
//! ([`crate::contact::support::Placed::support`]): the support points along a latitude ×
//! longitude grid of unit directions, neighbouring directions joined into triangles. For a
//! smooth shape (sphere, superellipsoid, poly-superellipsoid) the support point along `n` is the
//! surface point whose outward normal is `n`; for a GJK particle it is the kernel's support plus
//! the margin. A new shape with a support map is therefore drawn with no further code.
//!
//! 2D scenes ([`plane`]) are written in the plane z = 0: particles as polygons of their outline
//! (the same support-map sampling), contacts as lines, walls and finite walls as line cells.
//!
//! The XML files are laid out by the `vtkio` crate (inline base64-encoded binary arrays, a
//! `UInt64` size header); the `.pvd` collection is plain XML written here.

use crate::bounding_volume::Aabb;
use crate::cell::to3;
use crate::contact::support::Placed;
use crate::error::SimError;
use crate::math::{Linear, Real, Vec3, D3};
use crate::scene::Scene;
use crate::shape::{Shape3, ShapeGeometry, ShapeSet};
use crate::space::Space;
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, PolyDataPiece, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

mod membrane;
pub mod plane;

pub use membrane::write_membranes;

fn io_err(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Invalid(format!("VTK: cannot write '{}': {e}", path.display()))
}

/// A closed triangulated surface: points and triangles (indices into `points`), outward
/// oriented (counter-clockwise seen from outside).
#[derive(Clone, Debug, Default)]
pub struct SurfaceMesh {
    /// Vertices (world coordinates).
    pub points: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[usize; 3]>,
}

/// Number of points of a body's surface at `resolution` (≥ 2): the two poles and
/// `resolution − 1` rings of `2·resolution` points.
pub fn points_per_body(resolution: usize) -> usize {
    2 + (resolution - 1) * 2 * resolution
}

/// Number of triangles of a body's surface at `resolution` (≥ 2): `4·r·(r − 1)`.
pub fn triangles_per_body(resolution: usize) -> usize {
    4 * resolution * (resolution - 1)
}

/// Unit directions of the tessellation grid, in the order of the mesh points: the north pole
/// (+z), rings `i = 1..resolution` at polar angle `π i/resolution` with `2·resolution`
/// longitudes each, the south pole (−z).
pub fn directions(resolution: usize) -> Vec<Vec3> {
    let r = resolution;
    let mut d = Vec::with_capacity(points_per_body(r));
    d.push(Vec3::new(0.0, 0.0, 1.0));
    for i in 1..r {
        let th = std::f64::consts::PI * i as Real / r as Real;
        let (st, ct) = th.sin_cos();
        for j in 0..2 * r {
            let ph = std::f64::consts::PI * j as Real / r as Real;
            let (sp, cp) = ph.sin_cos();
            d.push(Vec3::new(st * cp, st * sp, ct));
        }
    }
    d.push(Vec3::new(0.0, 0.0, -1.0));
    d
}

/// Triangles of the direction grid of [`directions`] (outward oriented).
pub fn grid_triangles(resolution: usize) -> Vec<[usize; 3]> {
    let r = resolution;
    let m = 2 * r;
    let ring = |i: usize, j: usize| 1 + (i - 1) * m + (j % m);
    let south = points_per_body(r) - 1;
    let mut t = Vec::with_capacity(triangles_per_body(r));
    for j in 0..m {
        t.push([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..r - 1 {
        for j in 0..m {
            let (a, b, c, d) = (ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
            t.push([a, d, c]);
            t.push([a, c, b]);
        }
    }
    for j in 0..m {
        t.push([ring(r - 1, j), south, ring(r - 1, j + 1)]);
    }
    t
}

/// The surface of any shape with a support map, tessellated at `resolution` (≥ 2): the
/// support points along [`directions`], joined by [`grid_triangles`].
pub fn tessellate(placed: &Placed<'_>, resolution: usize) -> SurfaceMesh {
    let points = directions(resolution).iter().map(|n| placed.support(n)).collect();
    SurfaceMesh { points, triangles: grid_triangles(resolution) }
}

pub(crate) fn check_resolution(resolution: usize) -> Result<(), SimError> {
    if !(2..=1000).contains(&resolution) {
        return Err(SimError::range("resolution", resolution, "must be 2..1000"));
    }
    Ok(())
}

fn is_particle(s: &Shape3) -> bool {
    !matches!(s, Shape3::Wall(_) | Shape3::Facet(_) | Shape3::Clump(_) | Shape3::TriElement(_))
}

pub(crate) fn flat(v: &[Vec3]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

pub(crate) fn export(data: DataSet, path: &Path) -> Result<(), SimError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| io_err(path, e))?;
        }
    }
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data,
    };
    let mut buf = Vec::new();
    vtk.write_xml(&mut buf).map_err(|e| io_err(path, e))?;
    let mut text = String::from_utf8(buf).map_err(|e| io_err(path, e))?;
    // vtkio 0.6 leaves out `NumberOfCells` when it is 0, which VTK's UnstructuredGrid reader
    // (ParaView, meshio) requires: put it back.
    if text.contains("type=\"UnstructuredGrid\"") && !text.contains("NumberOfCells=") {
        text = text.replacen("<Piece NumberOfPoints=", "<Piece NumberOfCells=\"0\" NumberOfPoints=", 1);
    }
    std::fs::write(path, text).map_err(|e| io_err(path, e))
}

pub(crate) fn unstructured(
    points: &[Vec3],
    cells: Vec<Vec<usize>>,
    cell_type: CellType,
    point: Vec<Attribute>,
    cell: Vec<Attribute>,
) -> DataSet {
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(cells.len());
    for c in &cells {
        connectivity.extend(c.iter().map(|&k| k as u64));
        offsets.push(connectivity.len() as u64);
    }
    DataSet::inline(UnstructuredGridPiece {
        points: flat(points).into(),
        cells: Cells { cell_verts: VertexNumbers::XML { connectivity, offsets }, types: vec![cell_type; cells.len()] },
        data: Attributes { point, cell },
    })
}

pub(crate) fn scalar_f(name: &str, v: Vec<f64>) -> Attribute {
    Attribute::scalars(name, 1).with_data(v)
}
pub(crate) fn scalar_i(name: &str, v: Vec<i32>) -> Attribute {
    Attribute::scalars(name, 1).with_data(v)
}
pub(crate) fn vector(name: &str, v: &[Vec3]) -> Attribute {
    Attribute::generic(name, 3).with_data(flat(v))
}

/// Write every particle (bodies other than walls and facets, erased ones skipped) as a closed
/// triangulated surface in world coordinates to an XML UnstructuredGrid file (`path` should
/// end in `.vtu`), [`points_per_body`] points and [`triangles_per_body`] triangles per body, in
/// the order of the ids. Point data, each value repeated over the points of its body: `id`,
/// `velocity`, `angVel`, `displacement` (position − reference position), `shapeKind`
/// ([`crate::shape::ShapeKind::index`]), `color`, `mass`.
pub fn write_particles(scene: &Scene<D3>, path: impl AsRef<Path>, resolution: usize) -> Result<(), SimError> {
    check_resolution(resolution)?;
    let dirs = directions(resolution);
    let tri = grid_triangles(resolution);
    let npb = dirs.len();
    let mut points = vec![];
    let mut cells = vec![];
    let (mut id, mut vel, mut angvel, mut displ, mut kind, mut color, mut mass) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for b in scene.bodies.iter().filter(|b| !b.erased && is_particle(&b.shape)) {
        let st = &b.state;
        let Some(placed) = Placed::new(&b.shape, &st.pos, &st.ori) else { continue };
        let base = points.len();
        let wrap = scene.wrap_offset(&st.pos);
        points.extend(dirs.iter().map(|n| placed.support(n) + wrap));
        cells.extend(tri.iter().map(|t| vec![base + t[0], base + t[1], base + t[2]]));
        let c = b.shape.color();
        for _ in 0..npb {
            id.push(b.id as i32);
            vel.push(st.vel);
            angvel.push(st.ang_vel);
            displ.push(st.pos - st.ref_pos);
            kind.push(b.shape.kind().index() as i32);
            color.push(Vec3::new(c[0], c[1], c[2]));
            mass.push(st.mass);
        }
    }
    let point = vec![
        scalar_i("id", id),
        vector("velocity", &vel),
        vector("angVel", &angvel),
        vector("displacement", &displ),
        scalar_i("shapeKind", kind),
        vector("color", &color),
        scalar_f("mass", mass),
    ];
    export(unstructured(&points, cells, CellType::Triangle, point, vec![]), path.as_ref())
}

/// Write every real interaction as a line cell to an XML PolyData file (`path` should end in
/// `.vtp`), 3D or 2D (2D in the plane z = 0). The line joins the two bodies' positions; a wall,
/// facet or finite-wall end is the contact point instead; in a periodic scene the line starts
/// where body 1 is drawn (wrapped into the cell) and ends at body 2's periodic image. Cell data:
/// `id1`, `id2`, `normalForce` (elastic plus viscous, along the normal), `shearForce` (3),
/// `depth`, `normal` (3, from body 1 to body 2).
pub fn write_contacts<D: Space>(scene: &Scene<D>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let mut points = vec![];
    let (mut id1, mut id2, mut fnorm, mut fs, mut depth, mut normal) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    for i in &scene.interactions.list {
        let Some(c) = i.contact.as_deref() else { continue };
        let (b1, b2) = (&scene.bodies[i.id1 as usize], &scene.bodies[i.id2 as usize]);
        let particle = |b: &crate::body::Body<D>| !b.shape.kind().is_boundary();
        let wrap = scene.wrap_offset(if particle(b1) { &b1.state.pos } else { &b2.state.pos });
        let end = |b: &crate::body::Body<D>, shift: D::V| {
            to3(&(if particle(b) { b.state.pos + shift } else { c.geom.contact_point } + wrap))
        };
        points.push(end(b1, D::V::zero()));
        points.push(end(b2, scene.image_shift(i)));
        id1.push(i.id1 as i32);
        id2.push(i.id2 as i32);
        fnorm.push(c.phys.kn * c.geom.depth + c.phys.normal_viscous);
        fs.push(to3(&c.phys.shear_force));
        depth.push(c.geom.depth);
        normal.push(to3(&c.geom.normal));
    }
    let n = id1.len() as u64;
    let cell = vec![
        scalar_i("id1", id1),
        scalar_i("id2", id2),
        scalar_f("normalForce", fnorm),
        vector("shearForce", &fs),
        scalar_f("depth", depth),
        vector("normal", &normal),
    ];
    let lines = VertexNumbers::XML { connectivity: (0..2 * n).collect(), offsets: (1..=n).map(|k| 2 * k).collect() };
    let piece = PolyDataPiece {
        points: flat(&points).into(),
        verts: None,
        lines: Some(lines),
        polys: None,
        strips: None,
        data: Attributes { point: vec![], cell },
    };
    export(DataSet::inline(piece), path.as_ref())
}

/// The box of the bodies other than infinite walls (`None` when there are none).
pub(crate) fn bodies_box<D: Space>(scene: &Scene<D>) -> Option<Aabb<D>> {
    let mut bx: Option<Aabb<D>> = None;
    for b in scene.bodies.iter().filter(|b| !b.erased && b.shape.as_wall().is_none()) {
        let a = b.shape.aabb(&b.state.pos, &b.state.ori);
        if !(0..D::N).all(|k| a.min.get(k).is_finite() && a.max.get(k).is_finite()) {
            continue;
        }
        bx = Some(match bx {
            None => a,
            Some(o) => {
                let (mut lo, mut hi) = (o.min, o.max);
                for k in 0..D::N {
                    lo.set(k, lo.get(k).min(a.min.get(k)));
                    hi.set(k, hi.get(k).max(a.max.get(k)));
                }
                Aabb { min: lo, max: hi }
            }
        });
    }
    bx
}

/// The extent over which an infinite wall at `pos` is drawn: the bodies' box `bx` enlarged by 20 %
/// (each half-width at least 1e-3 of the largest), or a unit box about `pos` without bodies.
pub(crate) fn wall_span<D: Space>(bx: &Option<Aabb<D>>, pos: &D::V) -> (D::V, D::V) {
    let (mut lo, mut hi) = (D::V::zero(), D::V::zero());
    match bx {
        Some(a) => {
            let h: Vec<Real> = (0..D::N).map(|k| 0.6 * (a.max.get(k) - a.min.get(k))).collect();
            let hmax = h.iter().fold(0.0 as Real, |m, x| m.max(*x));
            for (k, hk) in h.iter().enumerate() {
                let c = 0.5 * (a.min.get(k) + a.max.get(k));
                let hk = hk.max(1e-3 * hmax).max(1e-12);
                lo.set(k, c - hk);
                hi.set(k, c + hk);
            }
        }
        None => {
            for k in 0..D::N {
                lo.set(k, pos.get(k) - 0.5);
                hi.set(k, pos.get(k) + 0.5);
            }
        }
    }
    (lo, hi)
}

/// Write the boundaries to an XML UnstructuredGrid file (`path` should end in `.vtu`): each
/// facet and membrane triangle as a triangle, each infinite wall as a square-cornered quad on its plane covering the
/// box of the other bodies enlarged by 20 % (a unit square about the wall's position when there
/// are no other bodies); in a periodic scene also the cell's 12 edges as lines (`id` and
/// `shapeKind` −1), particles and contacts being drawn wrapped into the cell. Cell data: `id`,
/// `shapeKind`, `color`.
pub fn write_boundaries(scene: &Scene<D3>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let bx = bodies_box(scene);
    let mut points: Vec<Vec3> = vec![];
    let mut cells = vec![];
    let mut types = vec![];
    let (mut id, mut kind, mut color) = (vec![], vec![], vec![]);
    for b in scene.bodies.iter().filter(|b| !b.erased) {
        let base = points.len();
        match &b.shape {
            Shape3::Facet(_) | Shape3::TriElement(_) => {
                let f = b.shape.facet_geometry().expect("a facet or a membrane triangle");
                let r = b.state.ori.to_rotation_matrix();
                points.extend(f.vertices().iter().map(|v| b.state.pos + r * v));
                cells.push(vec![base, base + 1, base + 2]);
                types.push(CellType::Triangle);
            }
            Shape3::Wall(w) => {
                let (lo, hi) = wall_span(&bx, &b.state.pos);
                let (u, v) = ((w.axis + 1) % 3, (w.axis + 2) % 3);
                for (su, sv) in [(false, false), (true, false), (true, true), (false, true)] {
                    let mut p = Vec3::zeros();
                    p[w.axis] = b.state.pos[w.axis];
                    p[u] = if su { hi[u] } else { lo[u] };
                    p[v] = if sv { hi[v] } else { lo[v] };
                    points.push(p);
                }
                cells.push(vec![base, base + 1, base + 2, base + 3]);
                types.push(CellType::Quad);
            }
            _ => continue,
        }
        let c = b.shape.color();
        id.push(b.id as i32);
        kind.push(b.shape.kind().index() as i32);
        color.push(Vec3::new(c[0], c[1], c[2]));
    }
    if scene.periodic {
        // The periodic cell: its 12 edges (id −1, shapeKind −1).
        let h = scene.cell.h;
        let corner = |a: usize, b: usize, c: usize| h * Vec3::new(a as Real, b as Real, c as Real);
        for (p, q) in cell_edges() {
            let base = points.len();
            points.push(corner(p[0], p[1], p[2]));
            points.push(corner(q[0], q[1], q[2]));
            cells.push(vec![base, base + 1]);
            types.push(CellType::Line);
            id.push(-1);
            kind.push(-1);
            color.push(Vec3::new(0.5, 0.5, 0.5));
        }
    }
    let cell = vec![scalar_i("id", id), scalar_i("shapeKind", kind), vector("color", &color)];
    let mut ds = unstructured(&points, cells, CellType::Triangle, vec![], cell);
    if let DataSet::UnstructuredGrid { pieces, .. } = &mut ds {
        if let Some(vtkio::model::Piece::Inline(p)) = pieces.first_mut() {
            p.cells.types = types;
        }
    }
    export(ds, path.as_ref())
}

/// The 12 edges of the unit cube, as pairs of corners (0/1 coordinates).
fn cell_edges() -> Vec<([usize; 3], [usize; 3])> {
    let mut e = vec![];
    for a in 0..3 {
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        for (u, v) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let mut p = [0; 3];
            p[b] = u;
            p[c] = v;
            let mut q = p;
            q[a] = 1;
            e.push((p, q));
        }
    }
    e
}

/// A `.pvd` collection (ParaView opens the series in one click): data sets by time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pvd {
    /// `(time, file name relative to the .pvd's folder)`, in increasing time.
    pub entries: Vec<(Real, String)>,
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;").replace('>', "&gt;")
}

fn xml_unescape(s: &str) -> String {
    s.replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
}

fn attr<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = line.find(&key)? + key.len();
    let len = line[start..].find('"')?;
    Some(&line[start..start + len])
}

impl Pvd {
    /// Read a collection written by [`Pvd::write`] (empty when the file does not exist).
    pub fn load(path: impl AsRef<Path>) -> Pvd {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        let mut entries = vec![];
        for line in text.lines().filter(|l| l.trim_start().starts_with("<DataSet")) {
            if let (Some(t), Some(f)) = (attr(line, "timestep"), attr(line, "file")) {
                if let Ok(t) = t.parse::<Real>() {
                    entries.push((t, xml_unescape(f)));
                }
            }
        }
        Pvd { entries }
    }

    /// Add a data set at `time`; entries at this time or later (left by an earlier run with
    /// the same file names) are dropped first.
    pub fn add(&mut self, time: Real, file: impl Into<String>) {
        let file = file.into();
        self.entries.retain(|(t, f)| *t < time && *f != file);
        self.entries.push((time, file));
    }

    /// Write the collection (plain XML).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), SimError> {
        let path = path.as_ref();
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                xml_escape(f)
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        let tmp = path.with_extension("pvd.tmp");
        std::fs::write(&tmp, s).map_err(|e| io_err(path, e))?;
        std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))
    }
}

/// What [`record`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recorder {
    /// Particles: `<prefix>particles.<iter>.vtu`.
    Particles,
    /// Contacts: `<prefix>contacts.<iter>.vtp`.
    Contacts,
    /// Boundaries: `<prefix>boundaries.<iter>.vtu`.
    Boundaries,
    /// Membranes (3D): `<prefix>membranes.<iter>.vtu` ([`write_membranes`]).
    Membranes,
}

impl Recorder {
    /// From SudoDEM's recorder names: `spheres` or `particles`, `contacts` (or `intr`),
    /// `boundaries` (or `facets`, `walls`).
    pub fn parse(name: &str) -> Result<Recorder, SimError> {
        Ok(match name {
            "spheres" | "particles" => Recorder::Particles,
            "contacts" | "intr" => Recorder::Contacts,
            "boundaries" | "facets" | "walls" => Recorder::Boundaries,
            "membranes" | "fem" => Recorder::Membranes,
            _ => {
                return Err(SimError::range(
                    "recorders",
                    format!("'{name}'"),
                    "must be among 'particles' ('spheres'), 'contacts', 'boundaries', 'membranes'",
                ))
            }
        })
    }
    fn stem(self) -> &'static str {
        match self {
            Recorder::Particles => "particles",
            Recorder::Contacts => "contacts",
            Recorder::Boundaries => "boundaries",
            Recorder::Membranes => "membranes",
        }
    }
    fn ext(self) -> &'static str {
        match self {
            Recorder::Contacts => "vtp",
            _ => "vtu",
        }
    }
}

/// A scene that can be written as VTK files: one writer per [`Recorder`].
pub trait VtkScene {
    /// Write the particles (see [`write_particles`], [`plane::write_particles`]).
    fn particles(&self, path: &Path, resolution: usize) -> Result<(), SimError>;
    /// Write the contacts (see [`write_contacts`], generic over the dimension).
    fn contacts(&self, path: &Path) -> Result<(), SimError>;
    /// Write the boundaries (see [`write_boundaries`], [`plane::write_boundaries`]).
    fn boundaries(&self, path: &Path) -> Result<(), SimError>;
    /// Write the membranes (see [`write_membranes`]; an error in 2D).
    fn membranes(&self, path: &Path) -> Result<(), SimError>;
}

impl VtkScene for Scene<D3> {
    fn particles(&self, path: &Path, resolution: usize) -> Result<(), SimError> {
        write_particles(self, path, resolution)
    }
    fn contacts(&self, path: &Path) -> Result<(), SimError> {
        write_contacts(self, path)
    }
    fn boundaries(&self, path: &Path) -> Result<(), SimError> {
        write_boundaries(self, path)
    }
    fn membranes(&self, path: &Path) -> Result<(), SimError> {
        write_membranes(self, path)
    }
}

/// Write the given recorders' files of this state, `<prefix><stem>.<iteration>.<ext>`, and
/// add each to its collection `<prefix><stem>.pvd` at `time`. `prefix` is a path prefix
/// (`out/vtk/run` gives `out/vtk/runparticles.100.vtu`). Returns the files written.
pub fn record<S: VtkScene>(
    scene: &S,
    prefix: &str,
    iteration: u64,
    time: Real,
    recorders: &[Recorder],
    resolution: usize,
) -> Result<Vec<PathBuf>, SimError> {
    check_resolution(resolution)?;
    let mut out = vec![];
    for &r in recorders {
        let file = PathBuf::from(format!("{prefix}{}.{iteration}.{}", r.stem(), r.ext()));
        match r {
            Recorder::Particles => scene.particles(&file, resolution)?,
            Recorder::Contacts => scene.contacts(&file)?,
            Recorder::Boundaries => scene.boundaries(&file)?,
            Recorder::Membranes => scene.membranes(&file)?,
        }
        let pvd_path = PathBuf::from(format!("{prefix}{}.pvd", r.stem()));
        let mut pvd = Pvd::load(&pvd_path);
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        pvd.add(time, name);
        pvd.write(&pvd_path)?;
        out.push(file);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_a_closed_outward_surface() {
        for r in 2..7 {
            let d = directions(r);
            let t = grid_triangles(r);
            assert_eq!(d.len(), points_per_body(r));
            assert_eq!(t.len(), triangles_per_body(r));
            // Every edge is shared by exactly two triangles, in opposite directions.
            let mut edges = std::collections::HashMap::new();
            for tr in &t {
                for k in 0..3 {
                    *edges.entry((tr[k], tr[(k + 1) % 3])).or_insert(0) += 1;
                }
                let n = (d[tr[1]] - d[tr[0]]).cross(&(d[tr[2]] - d[tr[0]]));
                let c = (d[tr[0]] + d[tr[1]] + d[tr[2]]) / 3.0;
                assert!(n.dot(&c) > 0.0, "triangle {tr:?} points inwards at r = {r}");
            }
            for (&(a, b), &k) in &edges {
                assert_eq!(k, 1);
                assert_eq!(edges.get(&(b, a)), Some(&1));
            }
        }
    }

    #[test]
    fn pvd_roundtrip_and_restart() {
        let dir = std::env::temp_dir().join(format!("sudodem-pvd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.pvd");
        let _ = std::fs::remove_file(&p);
        for (t, f) in [(0.0, "a.0.vtu"), (0.5, "a.5.vtu"), (1.0, "a.10.vtu")] {
            let mut pvd = Pvd::load(&p);
            pvd.add(t, f);
            pvd.write(&p).unwrap();
        }
        assert_eq!(Pvd::load(&p).entries.len(), 3);
        let mut pvd = Pvd::load(&p);
        pvd.add(0.5, "a.5.vtu");
        assert_eq!(pvd.entries, vec![(0.0, "a.0.vtu".to_string()), (0.5, "a.5.vtu".to_string())]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
