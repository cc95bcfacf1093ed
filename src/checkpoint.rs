//! Checkpoints: the whole scene (bodies, materials, interactions with their shear history and
//! warm-start normals, engines with their state and labels, collider lists, time, iteration) in a
//! versioned, compressed, checksummed binary format, so that a run saved at step k, loaded and run
//! to step n gives bit-identical positions and velocities to the straight run to n.
//!
//! Layout: the magic `SUDODEM\0`, the format version (u32, little endian), the dimension (u8),
//! the CRC-32 of the payload (u32), the payload length (u64), then the payload: the scene
//! serialised with postcard and compressed with DEFLATE (zlib), followed by an optional caller
//! section (e.g. the Python driver's own state) stored the same way. A file from a newer format,
//! of the other dimension, truncated or corrupted gives an error and no scene.

use crate::error::SimError;
use crate::scene::Scene;
use crate::space::Space;
use flate2::read::ZlibDecoder;
use flate2::write::ZlibEncoder;
use flate2::{Compression, Crc};
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};

/// First bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"SUDODEM\0";
/// Version of the format written by this build. Version 2 added the bodies' display flags,
/// `stop_at_time` and the given (outer) shape of GJK particles (the dimensions users give became
/// the outer ones); version 3 the interaction loops' narrow-phase tolerances
/// ([`crate::contact::NarrowPhaseSettings`]) and the capsule shape; version 4 the periodic cell
/// (`Scene::periodic`, `Scene::cell`, `Interaction::cell_dist`, the collider's periodic state, the
/// periodic controllers) and SudoDEM2D's `FrictMat(Kn, Ks)` (the Hertz–Mindlin state and the 2D
/// superellipses had already changed the layout of version-3 files without a new number: files of
/// those builds are refused as version 3 like the older ones); version 5 `Peri3dController` and
/// the energy `velGradWork`, clumps (`Body::clump`, the `Clump` shape, `Scene::clumps`); version 6 the membranes
/// (`Scene::fem`, the `TriElement` shape, `FEMdriver`); version 7 the interactions' separation hint
/// (`Interaction::sep_hint`). Older files cannot be read by
/// this build (postcard is not self-describing, so a changed layout is a new version).
pub const FORMAT_VERSION: u32 = 7;
/// Oldest format version this build reads.
pub const OLDEST_READABLE_VERSION: u32 = 7;
const HEADER: usize = 8 + 4 + 1 + 4 + 8;

#[derive(Serialize)]
#[serde(bound = "")]
struct Out<'a, D: Space> {
    scene: &'a Scene<D>,
    extra: &'a [u8],
}

#[derive(Deserialize)]
#[serde(bound = "")]
struct In<D: Space> {
    scene: Scene<D>,
    extra: Vec<u8>,
}

fn corrupt(why: &str) -> SimError {
    SimError::Invalid(format!("checkpoint is corrupted or truncated ({why}); nothing was loaded"))
}

/// Serialise `scene` (plus the caller's `extra` bytes) into checkpoint bytes.
pub fn save<D: Space>(scene: &Scene<D>, extra: &[u8]) -> Result<Vec<u8>, SimError> {
    let raw = postcard::to_allocvec(&Out { scene, extra })
        .map_err(|e| SimError::Invalid(format!("cannot serialise the scene: {e}")))?;
    let mut enc = ZlibEncoder::new(Vec::with_capacity(raw.len() / 3 + 64), Compression::fast());
    enc.write_all(&raw).map_err(|e| SimError::Invalid(format!("cannot compress the checkpoint: {e}")))?;
    let payload = enc.finish().map_err(|e| SimError::Invalid(format!("cannot compress the checkpoint: {e}")))?;
    let mut crc = Crc::new();
    crc.update(&payload);
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.push(D::N as u8);
    out.extend_from_slice(&crc.sum().to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Read checkpoint bytes: the scene and the caller's extra bytes. Every check happens before
/// anything is returned, so a failed load leaves the caller's scene untouched.
pub fn load<D: Space>(bytes: &[u8]) -> Result<(Scene<D>, Vec<u8>), SimError> {
    if bytes.len() < HEADER || &bytes[..8] != MAGIC {
        return Err(SimError::Invalid("not a sudodem checkpoint (missing the SUDODEM header)".into()));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version > FORMAT_VERSION {
        return Err(SimError::Invalid(format!(
            "checkpoint format version {version} was written by a newer sudodem; this one reads versions up to \
             {FORMAT_VERSION}: upgrade sudodem"
        )));
    }
    if version == 0 {
        return Err(corrupt("format version 0"));
    }
    if version < OLDEST_READABLE_VERSION {
        return Err(SimError::Invalid(format!(
            "checkpoint format version {version} was written by an older sudodem; this one reads versions \
             {OLDEST_READABLE_VERSION} to {FORMAT_VERSION}: rebuild the scene with its script and save it again"
        )));
    }
    let dim = bytes[12] as usize;
    if dim != D::N {
        return Err(SimError::Invalid(format!(
            "checkpoint holds a {dim}D scene, not a {}D one: load it into the {dim}D simulation",
            D::N
        )));
    }
    let crc_stored = u32::from_le_bytes(bytes[13..17].try_into().expect("4 bytes"));
    let len = u64::from_le_bytes(bytes[17..25].try_into().expect("8 bytes")) as usize;
    let payload = &bytes[HEADER..];
    if payload.len() != len {
        return Err(corrupt(&format!("payload of {} bytes, the header says {len}", payload.len())));
    }
    let mut crc = Crc::new();
    crc.update(payload);
    if crc.sum() != crc_stored {
        return Err(corrupt("checksum mismatch"));
    }
    let mut raw = Vec::new();
    ZlibDecoder::new(payload).read_to_end(&mut raw).map_err(|e| corrupt(&format!("decompression: {e}")))?;
    let mut v: In<D> = postcard::from_bytes(&raw).map_err(|e| corrupt(&format!("decoding: {e}")))?;
    validate_loaded(&v.scene).map_err(|e| corrupt(&format!("invalid content: {e}")))?;
    // membrane triangles name existing nodes (placing them again gives the saved geometry)
    let s = &mut v.scene;
    D::place_elements(&mut s.bodies, &s.fem).map_err(|e| corrupt(&format!("invalid content: {e}")))?;
    Ok((v.scene, v.extra))
}

/// Check a decoded scene with the rules that construction applies (a file that decodes can still
/// hold values no constructor accepts: a negative radius, a NaN time step, an interaction with a
/// body that does not exist): time step and time, materials, every body's state, material, mass,
/// orientation and shape (finite positive size, finite box), and the interactions' body ids.
fn validate_loaded<D: Space>(s: &Scene<D>) -> Result<(), SimError> {
    use crate::shape::{ShapeGeometry, ShapeSet};
    if !(s.dt.is_finite() && s.dt > 0.0) {
        return Err(SimError::range("dt", s.dt, "must be a finite number > 0"));
    }
    if !(s.time.is_finite() && s.time >= 0.0) {
        return Err(SimError::range("time", s.time, "must be a finite number >= 0"));
    }
    if !(s.stop_at_time.is_finite() && s.stop_at_time >= 0.0) {
        return Err(SimError::range("stopAtTime", s.stop_at_time, "must be a finite number >= 0"));
    }
    if s.material_labels.len() != s.materials.len() {
        return Err(SimError::Invalid("material labels do not match the materials".into()));
    }
    for (k, m) in s.materials.iter().enumerate() {
        m.validate().map_err(|e| SimError::Invalid(format!("material #{k}: {e}")))?;
    }
    // clumps: every listed clump is a clump body whose members exist and name it, and back
    for &c in &s.clumps {
        let cl = s.bodies.get(c as usize).and_then(|b| b.shape.as_clump());
        let Some(cl) = cl else { return Err(SimError::Invalid(format!("clump #{c} is not a clump body"))) };
        if cl.members.len() != cl.rel_pos.len() || cl.members.len() != cl.rel_ori.len() {
            return Err(SimError::Invalid(format!("clump #{c}: member poses do not match its members")));
        }
        if cl.members.iter().any(|&m| s.bodies.get(m as usize).map(|b| b.clump) != Some(Some(c))) {
            return Err(SimError::Invalid(format!("clump #{c}: a member is missing or names another clump")));
        }
    }
    for (k, b) in s.bodies.iter().enumerate() {
        let bad = |what: String| SimError::Invalid(format!("body #{k}: {what}"));
        if b.id != k {
            return Err(bad(format!("stored id {}", b.id)));
        }
        if let Some(c) = b.clump {
            if !s.clumps.contains(&c) {
                return Err(bad(format!("member of #{c}, which is not a clump")));
            }
        }
        if b.erased {
            continue;
        }
        s.validate_body(b).map_err(|e| bad(e.to_string()))?;
        if !(b.state.mass.is_finite() && b.state.mass >= 0.0) {
            return Err(bad(format!("mass {} must be finite and >= 0", b.state.mass)));
        }
        let q = D::rot_to_arr(&b.state.ori);
        let n2: f64 = q.iter().map(|x| x * x).sum();
        if !(D::rot_is_finite(&b.state.ori) && (n2 - 1.0).abs() < 1e-6) {
            return Err(bad("orientation is not a finite unit rotation".into()));
        }
        if let Some(w) = b.shape.as_wall() {
            if w.axis >= D::N || !(-1..=1).contains(&w.sense) {
                return Err(bad(format!("wall axis {} / sense {} out of range", w.axis, w.sense)));
            }
            continue;
        }
        for (what, r) in [("radius", b.shape.equivalent_radius()), ("bounding radius", b.shape.bounding_radius())] {
            if let Some(r) = r {
                if !(r.is_finite() && r > 0.0) {
                    return Err(bad(format!("shape {what} {r} must be a finite number > 0")));
                }
            }
        }
        let bb = b.shape.aabb(&b.state.pos, &b.state.ori);
        let ok = (0..D::N).all(|i| bb.min[i].is_finite() && bb.max[i].is_finite() && bb.min[i] <= bb.max[i]);
        if !ok {
            return Err(bad("shape has no finite bounding box".into()));
        }
        if !b.shape.color().iter().all(|c| c.is_finite()) {
            return Err(bad("colour is not finite".into()));
        }
    }
    let n = s.bodies.len() as u32;
    for i in &s.interactions.list {
        if i.id1 >= n || i.id2 >= n || i.id1 == i.id2 {
            return Err(SimError::Invalid(format!(
                "interaction ({}, {}) names bodies that do not exist",
                i.id1, i.id2
            )));
        }
    }
    Ok(())
}

impl<D: Space> Scene<D> {
    /// Checkpoint bytes of the scene ([`save`]).
    pub fn to_checkpoint(&self) -> Result<Vec<u8>, SimError> {
        save(self, &[])
    }
    /// The scene of checkpoint bytes ([`load`]).
    pub fn from_checkpoint(bytes: &[u8]) -> Result<Self, SimError> {
        load(bytes).map(|(s, _)| s)
    }
}
