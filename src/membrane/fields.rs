//! Post-processing of a deformed membrane model, for any law: displacements, principal stretches,
//! thickness, stresses and the law's own state variables, as VTK fields — triangles
//! ([`membrane_fields`]) as a surface, frusta ([`meridian_fields`]) as the meridian polyline in
//! the (x = R, z = Z) plane. Both take a model's plain data (reference positions, elements,
//! connectivity, law), so this module needs nothing of `model` or `assemble`.
//!
//! Every stress comes from the law itself, σ = `law.response(e, state, 0)` at the strain of the
//! deformed state and the *committed* history `state` (the records that `Assembler::advance`
//! returned for the step that ended there; an empty history is the virgin one): for J2
//! plasticity that is the stress of the converged return mapping, for Prony the hereditary
//! stress D̂ (E_∞ e + Σ Eᵢ hᵢ). A Voigt solid's viscous stress B ė needs the rate of the step, which
//! the committed state (the strain alone) no longer holds: its fields show the elastic part, the
//! equilibrium the creep tends to (`material::voigt`, Δt = 0).
//!
//! The cell data of a law with history include its internal variables, as the law names them
//! ([`ConstitutiveLaw::state_variables`]: the equivalent and the full plastic strain for
//! `J2Plastic`, the last step's strain for `Voigt`, the strain and each hereditary integral for
//! `Prony`). A user's own law adds its variables by implementing that one method; nothing here
//! lists the laws. The history is laid out as the assembler keeps it: for a law with state, one
//! record per triangle and two per frustum (its Gauss points, whose cell values are their
//! mean); none for a law without.
//!
//! Thickness and Cauchy stress take the membrane as volume-preserving through the thickness
//! (λ₃ = 1/(λ₁λ₂), J = 1), as the rubber laws are exactly and plastic flow is; for a
//! compressible elastic law at small strain the difference is of the order of the strain.
use crate::material::{ConstitutiveLaw, StateVariable};
use crate::membrane::axisym2::gauss2;
use crate::membrane::{Axisym2, Tri3};
use crate::report::vtk::{CellMesh, Field, LineMesh, TriangleMesh};
use nalgebra::{Matrix2, SVector};

/// Why fields could not be formed for a model's state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldsError {
    /// The positions do not have one entry per reference dof.
    #[error("positions have {got} entries, the reference {expected}")]
    Positions { expected: usize, got: usize },
    /// The history is neither empty (virgin) nor one record per quadrature point of the model.
    #[error("history has {got} records, the model {expected}")]
    History { expected: usize, got: usize },
    /// The elements and their connectivity differ in number.
    #[error("{elements} elements but {connectivity} connectivity rows")]
    Elements {
        elements: usize,
        connectivity: usize,
    },
    /// An element's dofs are not whole nodes (consecutive dofs of one node, in range).
    #[error("element {element}: dofs {dofs:?} are not whole nodes of {per_node} dofs")]
    Connectivity {
        element: usize,
        dofs: Vec<usize>,
        per_node: usize,
    },
    /// The law named different state variables for two records.
    #[error("element {element}: the law's state variables differ from the first element's")]
    StateVariables { element: usize },
}

/// Principal values (descending) of the symmetric 2 × 2 matrix `a`.
fn principal(a: &Matrix2<f64>) -> [f64; 2] {
    let m = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let d = (0.25 * (a[(0, 0)] - a[(1, 1)]).powi(2) + a[(0, 1)] * a[(1, 0)])
        .max(0.0)
        .sqrt();
    [m + d, m - d]
}

/// The cell fields of one mesh, filled cell by cell in a fixed order of names.
struct CellFields {
    fields: Vec<Field>,
    /// Index in `fields` of the first state variable.
    states: usize,
    cells: usize,
}

impl CellFields {
    fn new(names: &[(&str, usize)]) -> Self {
        Self {
            fields: names
                .iter()
                .map(|&(n, c)| Field::new(n, c, Vec::new()))
                .collect(),
            states: names.len(),
            cells: 0,
        }
    }

    /// One cell: the kinematic and stress values in the order of `new`, and the law's state
    /// variables (the first cell names them; every later one must match).
    fn push(&mut self, values: &[&[f64]], states: Vec<StateVariable>) -> Result<(), FieldsError> {
        for (f, v) in self.fields.iter_mut().zip(values) {
            f.values.extend_from_slice(v);
        }
        if self.cells == 0 {
            for s in &states {
                self.fields
                    .push(Field::new(s.name.clone(), s.values.len(), Vec::new()));
            }
        }
        let own = &mut self.fields[self.states..];
        if own.len() != states.len()
            || own
                .iter()
                .zip(&states)
                .any(|(f, s)| f.name != s.name || f.components != s.values.len())
        {
            return Err(FieldsError::StateVariables {
                element: self.cells,
            });
        }
        for (f, s) in own.iter_mut().zip(states) {
            f.values.extend(s.values);
        }
        self.cells += 1;
        Ok(())
    }
}

/// Mean of the state variables of several records (same names, same lengths: checked by
/// [`CellFields::push`] through the first record's names).
fn mean_states(records: Vec<Vec<StateVariable>>) -> Result<Vec<StateVariable>, usize> {
    let n = records.len() as f64;
    let mut it = records.into_iter();
    let Some(mut sum) = it.next() else {
        return Ok(Vec::new());
    };
    for r in it {
        if r.len() != sum.len() {
            return Err(0);
        }
        for (s, v) in sum.iter_mut().zip(r) {
            if s.name != v.name || s.values.len() != v.values.len() {
                return Err(0);
            }
            for (a, b) in s.values.iter_mut().zip(v.values) {
                *a += b;
            }
        }
    }
    for s in &mut sum {
        for a in &mut s.values {
            *a /= n;
        }
    }
    Ok(sum)
}

/// The nodes of an element from its dofs, `per_node` consecutive dofs per node.
fn nodes<const D: usize, const P: usize>(
    element: usize,
    dofs: &[usize; D],
    per_node: usize,
    ndof: usize,
) -> Result<[usize; P], FieldsError> {
    let bad = || FieldsError::Connectivity {
        element,
        dofs: dofs.to_vec(),
        per_node,
    };
    let mut out = [0; P];
    for (p, node) in out.iter_mut().enumerate() {
        let first = dofs[per_node * p];
        if !first.is_multiple_of(per_node)
            || first + per_node > ndof
            || (0..per_node).any(|k| dofs[per_node * p + k] != first + k)
        {
            return Err(bad());
        }
        *node = first / per_node;
    }
    Ok(out)
}

/// Length checks shared by both element kinds; the history records of element `e` are
/// `history[records·e..records·(e + 1)]` (`records` per element for a law with state, none for
/// a law without), or none (virgin) for an empty history. Returns the records per element.
fn layout<S>(
    x_ref: usize,
    positions: usize,
    elements: usize,
    connectivity: usize,
    records: usize,
    history: usize,
) -> Result<usize, FieldsError> {
    if positions != x_ref {
        return Err(FieldsError::Positions {
            expected: x_ref,
            got: positions,
        });
    }
    if elements != connectivity {
        return Err(FieldsError::Elements {
            elements,
            connectivity,
        });
    }
    let records = if std::mem::size_of::<S>() == 0 {
        0
    } else {
        records
    };
    let expected = records * elements;
    if history != 0 && history != expected {
        return Err(FieldsError::History {
            expected,
            got: history,
        });
    }
    Ok(records)
}

/// Record `k` of element `e` with `records` per element: committed, or virgin for an empty
/// history.
fn record<'h, S>(history: &'h [S], records: usize, e: usize, k: usize, virgin: &'h S) -> &'h S {
    history.get(records * e + k).unwrap_or(virgin)
}

/// Points (x = X + u, three dofs per node) and their displacement field.
fn points_and_displacement(
    x_ref: &[f64],
    positions: &[f64],
    per_node: usize,
    embed: impl Fn(&[f64]) -> [f64; 3],
) -> (Vec<[f64; 3]>, Field) {
    let points = positions.chunks_exact(per_node).map(&embed).collect();
    let displacement = positions
        .chunks_exact(per_node)
        .zip(x_ref.chunks_exact(per_node))
        .flat_map(|(x, x0)| {
            let (a, b) = (embed(x), embed(x0));
            [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
        })
        .collect();
    (points, Field::new("displacement_cm", 3, displacement))
}

/// The fields of a triangle membrane of any law at `positions` (x of every dof, three per node:
/// `Assembler::positions`) with the committed `history` (empty: virgin). Points carry the
/// displacement; each triangle its principal stretches, thickness h₀/(λ₁λ₂), principal Cauchy
/// stresses (eigenvalues of S C), the second Piola–Kirchhoff stress (S₁₁, S₂₂, S₁₂) in the
/// element frame, and the law's state variables.
pub fn membrane_fields<L: ConstitutiveLaw<f64, 3>>(
    x_ref: &[f64],
    elements: &[Tri3<f64>],
    connectivity: &[[usize; 9]],
    law: &L,
    positions: &[f64],
    history: &[L::State],
) -> Result<TriangleMesh, FieldsError> {
    let records = layout::<L::State>(
        x_ref.len(),
        positions.len(),
        elements.len(),
        connectivity.len(),
        1,
        history.len(),
    )?;
    let (points, displacement) =
        points_and_displacement(x_ref, positions, 3, |p| [p[0], p[1], p[2]]);
    let mut cells = Vec::with_capacity(elements.len());
    let mut out = CellFields::new(&[
        ("principal_stretch", 2),
        ("thickness_cm", 1),
        ("principal_cauchy_stress_kg_per_cm2", 2),
        ("pk2_stress_11_22_12_kg_per_cm2", 3),
    ]);
    let virgin = law.initial_state();
    for (i, (e, dofs)) in elements.iter().zip(connectivity).enumerate() {
        cells.push(nodes::<9, 3>(i, dofs, 3, x_ref.len())?);
        let xr = SVector::<f64, 9>::from_fn(|k, _| x_ref[dofs[k]]);
        let u = SVector::<f64, 9>::from_fn(|k, _| positions[dofs[k]] - x_ref[dofs[k]]);
        let strain = e.strain(&xr, &u);
        let state = record(history, records, i, 0, &virgin);
        let sigma = law.response(&strain, state, 0.0).1;
        // C = I + 2E; σ = (S₁₁, S₂₂, 2S₁₂) conjugate to the tensor-shear strain
        let c = Matrix2::new(
            1.0 + 2.0 * strain[0],
            2.0 * strain[2],
            2.0 * strain[2],
            1.0 + 2.0 * strain[1],
        );
        let s = Matrix2::new(sigma[0], 0.5 * sigma[2], 0.5 * sigma[2], sigma[1]);
        let [c1, c2] = principal(&c);
        let (l1, l2) = (c1.max(0.0).sqrt(), c2.max(0.0).sqrt());
        // S C is similar to F S Fᵀ (the Cauchy stress for J = 1)
        let sc = s * c;
        let cauchy = principal(&(0.5 * (sc + sc.transpose())));
        out.push(
            &[
                &[l1, l2],
                &[e.thickness / (l1 * l2)],
                &cauchy,
                &[s[(0, 0)], s[(1, 1)], s[(0, 1)]],
            ],
            {
                let mut v = law.state_variables(state);
                v.extend(law.strain_variables(&strain, state));
                v
            },
        )
        .map_err(|_| FieldsError::StateVariables { element: i })?;
    }
    Ok(CellMesh {
        points,
        cells,
        point_fields: vec![displacement],
        cell_fields: out.fields,
    })
}

/// The fields of a meridian of frusta of any law at `positions` ((r, z) of every node) with
/// the committed `history` (empty: virgin), as line segments in the (x = R, z = Z) plane.
/// Points carry the displacement; each frustum the mean over its two Gauss points of the
/// stretches (λ_s, λ_θ), thickness h₀/(λ_s λ_θ), Cauchy stresses (σ_s, σ_θ) = (λ_s² S_ss, λ_θ² S_θθ),
/// second Piola–Kirchhoff stresses (S_ss, S_θθ) and the law's state variables.
pub fn meridian_fields<L: ConstitutiveLaw<f64, 3>>(
    x_ref: &[f64],
    elements: &[Axisym2<f64>],
    connectivity: &[[usize; 4]],
    law: &L,
    positions: &[f64],
    history: &[L::State],
) -> Result<LineMesh, FieldsError> {
    let records = layout::<L::State>(
        x_ref.len(),
        positions.len(),
        elements.len(),
        connectivity.len(),
        gauss2::<f64>().len(),
        history.len(),
    )?;
    let (points, displacement) =
        points_and_displacement(x_ref, positions, 2, |p| [p[0], 0.0, p[1]]);
    let mut cells = Vec::with_capacity(elements.len());
    let mut out = CellFields::new(&[
        ("stretch_meridional_circumferential", 2),
        ("thickness_cm", 1),
        ("cauchy_stress_meridional_circumferential_kg_per_cm2", 2),
        ("pk2_stress_meridional_circumferential_kg_per_cm2", 2),
    ]);
    let virgin = law.initial_state();
    for (i, (e, dofs)) in elements.iter().zip(connectivity).enumerate() {
        cells.push(nodes::<4, 2>(i, dofs, 2, x_ref.len())?);
        let u = SVector::<f64, 4>::from_fn(|k, _| positions[dofs[k]] - x_ref[dofs[k]]);
        let (mut stretch, mut thickness, mut cauchy, mut pk2) =
            ([0.0; 2], [0.0], [0.0; 2], [0.0; 2]);
        let mut states = Vec::new();
        for (k, (xi, _)) in gauss2::<f64>().into_iter().enumerate() {
            let strain = e.strain(&u, xi);
            let (ls, lt) = e.stretches(&u, xi);
            let state = record(history, records, i, k, &virgin);
            let sigma = law.response(&strain, state, 0.0).1;
            for (acc, v) in [
                (&mut stretch[..], [ls, lt].as_slice()),
                (&mut thickness[..], &[e.thickness / (ls * lt)]),
                (&mut cauchy[..], &[ls * ls * sigma[0], lt * lt * sigma[1]]),
                (&mut pk2[..], &[sigma[0], sigma[1]]),
            ] {
                for (a, b) in acc.iter_mut().zip(v) {
                    *a += 0.5 * b;
                }
            }
            states.push(law.state_variables(state));
        }
        let states = mean_states(states).map_err(|_| FieldsError::StateVariables { element: i })?;
        out.push(&[&stretch, &thickness, &cauchy, &pk2], states)
            .map_err(|_| FieldsError::StateVariables { element: i })?;
    }
    Ok(CellMesh {
        points,
        cells,
        point_fields: vec![displacement],
        cell_fields: out.fields,
    })
}
