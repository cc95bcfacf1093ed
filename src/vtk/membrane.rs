//! VTK output of the membranes: the nodes as points shared by the triangles (`.vtu`), with the
//! nodes' motion and forces as point data and each triangle's stress and strain as cell data.

use super::{export, scalar_f, scalar_i, unstructured, vector};
use crate::error::SimError;
use crate::math::{Vec3, D3};
use crate::scene::Scene;
use crate::shape::Shape3;
use std::path::Path;
use vtkio::model::{Attribute, CellType};

/// Write the membranes to an XML UnstructuredGrid file (`path` should end in `.vtu`): one point
/// per node (`O.nodes` order) and one triangle per `TriElement` (id order). Point data:
/// `displacement` (pos − refPos), `velocity`, `force` (the node's total force of the last step),
/// `mass`, `fixed` (1 when every direction is blocked). Cell data: `id`, `area`, `normal`,
/// `stress` (the Cauchy membrane stress tensor in world axes, Pa, 9 components row-major, with the
/// first `FEMdriver`'s constants; zero without a driver or before its first step),
/// `principalStrain` (the two principal Green–Lagrange strains, largest first), `surfLoad`.
pub fn write_membranes(scene: &Scene<D3>, path: impl AsRef<Path>) -> Result<(), SimError> {
    let fem = &scene.fem;
    let points: Vec<Vec3> = fem.nodes.iter().map(|n| n.pos).collect();
    let el = scene.engines.iter().find_map(|e| match &e.engine {
        crate::engine::Engine::Fem(d) => d.elasticity().ok(),
        _ => None,
    });
    let mut cells = vec![];
    let (mut id, mut area, mut normal, mut stress, mut strain, mut load) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for b in scene.bodies.iter().filter(|b| !b.erased) {
        let Shape3::TriElement(t) = &b.shape else { continue };
        if t.nodes.iter().any(|&n| n as usize >= fem.nodes.len()) {
            continue;
        }
        cells.push(t.nodes.iter().map(|&n| n as usize).collect());
        id.push(b.id as i32);
        area.push(t.area());
        normal.push(t.normal());
        load.push(t.surf_load);
        let x = t.nodes.map(|n| fem.nodes[n as usize].pos);
        match (&t.reference, &el) {
            (Some(r), Some(el)) => {
                let s = r.cauchy_stress(&x, el);
                stress.extend(s.transpose().iter().copied()); // row-major
                let e = r.green_strain(&x).symmetric_eigenvalues();
                strain.extend([e[0].max(e[1]), e[0].min(e[1])]);
            }
            _ => {
                stress.extend([0.0; 9]);
                strain.extend([0.0; 2]);
            }
        }
    }
    let point = vec![
        vector("displacement", &fem.nodes.iter().map(|n| n.pos - n.ref_pos).collect::<Vec<_>>()),
        vector("velocity", &fem.nodes.iter().map(|n| n.vel).collect::<Vec<_>>()),
        vector(
            "force",
            &(0..fem.nodes.len()).map(|k| fem.node_forces.get(k).copied().unwrap_or_default()).collect::<Vec<_>>(),
        ),
        scalar_f("mass", fem.nodes.iter().map(|n| n.mass).collect()),
        scalar_i("fixed", fem.nodes.iter().map(|n| (n.blocked == 0b111) as i32).collect()),
    ];
    let cell = vec![
        scalar_i("id", id),
        scalar_f("area", area),
        vector("normal", &normal),
        Attribute::generic("stress", 9).with_data(stress),
        Attribute::generic("principalStrain", 2).with_data(strain),
        scalar_f("surfLoad", load),
    ];
    export(unstructured(&points, cells, CellType::Triangle, point, cell), path.as_ref())
}
