//! Post-processing of a deformed membrane: principal stretches, thickness and stresses per
//! triangle, as VTK fields.
use crate::material::MembraneEnergy;
use crate::membrane::mesh::TriMesh;
use crate::membrane::Tri3;
use crate::report::vtk::{Field, TriangleMesh};
use nalgebra::{Matrix2, SVector};
use num_dual::Dual2SVec;

/// Principal values (descending) of the symmetric 2 × 2 matrix `a`.
fn principal(a: &Matrix2<f64>) -> [f64; 2] {
    let m = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let d = (0.25 * (a[(0, 0)] - a[(1, 1)]).powi(2) + a[(0, 1)] * a[(1, 0)])
        .max(0.0)
        .sqrt();
    [m + d, m - d]
}

/// The deformed membrane with its fields: displacement (points); principal stretches, thickness,
/// principal Cauchy stresses (incompressible, J = 1: eigenvalues of S C) and the second
/// Piola–Kirchhoff stress S = 2 ∂W/∂C in the element frame (cells). Membranes carry no history
/// variables; a law with history would add its records as further cell fields.
pub fn membrane_fields<M: MembraneEnergy<f64>>(
    mesh: &TriMesh<f64>,
    elements: &[Tri3<f64>],
    material: &M,
    positions: &[f64],
) -> TriangleMesh {
    let np = mesh.nodes.len();
    let points: Vec<[f64; 3]> = (0..np)
        .map(|i| [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]])
        .collect();
    let displacement: Vec<f64> = (0..np)
        .flat_map(|i| {
            let x = mesh.nodes[i];
            [
                positions[3 * i] - x.x,
                positions[3 * i + 1] - x.y,
                positions[3 * i + 2] - x.z,
            ]
        })
        .collect();
    let ne = elements.len();
    let (mut stretch, mut thickness, mut cauchy, mut pk2) = (
        Vec::with_capacity(2 * ne),
        Vec::with_capacity(ne),
        Vec::with_capacity(2 * ne),
        Vec::with_capacity(3 * ne),
    );
    let x_ref_all = mesh.x_ref();
    for (e, t) in elements.iter().zip(&mesh.triangles) {
        let dof = |k: usize| 3 * t[k / 3] + k % 3;
        let x_ref = SVector::<f64, 9>::from_fn(|k, _| x_ref_all[dof(k)]);
        let u = SVector::<f64, 9>::from_fn(|k, _| displacement[dof(k)]);
        let c = e.right_cauchy_green(&x_ref, &u);
        let v = SVector::<f64, 3>::new(c[(0, 0)], c[(1, 1)], c[(0, 1)]);
        let (_, dw, _) = crate::ad::material_hessian(
            |v: SVector<Dual2SVec<f64, 3>, 3>| {
                material.energy(&Matrix2::new(v[0], v[2], v[2], v[1]))
            },
            &v,
        );
        // v₃ = C₁₂ enters both off-diagonal entries: ∂W/∂C₁₂ = dw₂/2, S = 2 ∂W/∂C
        let s = Matrix2::new(2.0 * dw[0], dw[2], dw[2], 2.0 * dw[1]);
        let [c1, c2] = principal(&c);
        let (l1, l2) = (c1.max(0.0).sqrt(), c2.max(0.0).sqrt());
        stretch.extend([l1, l2]);
        thickness.push(e.thickness / (l1 * l2));
        // S C is similar to F S Fᵀ (the Cauchy stress for J = 1); S and C are coaxial
        let sc = s * c;
        let sym = 0.5 * (sc + sc.transpose());
        cauchy.extend(principal(&sym));
        pk2.extend([s[(0, 0)], s[(1, 1)], s[(0, 1)]]);
    }
    TriangleMesh {
        points,
        cells: mesh.triangles.clone(),
        point_fields: vec![Field::new("displacement_cm", 3, displacement)],
        cell_fields: vec![
            Field::new("principal_stretch", 2, stretch),
            Field::new("thickness_cm", 1, thickness),
            Field::new("principal_cauchy_stress_kg_per_cm2", 2, cauchy),
            Field::new("pk2_stress_11_22_12_kg_per_cm2", 3, pk2),
        ],
    }
}
