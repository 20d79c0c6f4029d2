//! Inflation of an initially flat, clamped circular rubber membrane — Oden & Kubitza §6.4
//! (Fig. 11, Hart-Smith & Crisp's synthetic rubber) and §6.5 (Fig. 14, natural rubber).
//!
//! Two models of the same disk: the axisymmetric reduced model (frusta along a radius) and a
//! sector of flat triangles between two symmetry planes — a 30° segment as the paper used (its far
//! plane is skew: those nodes are given a rotated frame), or a quarter. Both
//! start flat — no transverse stiffness — through the damped first Newton solve (see
//! `solve::newton`) and then follow the path by arc length in the pressure.
use crate::assemble::Assembler;
use crate::material::Mooney;
use crate::membrane::mesh::{Meridian, TriMesh};
use crate::model::{ElementError, Model};
use crate::scalar::Float;
use crate::scenes::SceneError;
use crate::solve::{
    arc_length, locate_where, ArcLengthOptions, Equilibrium, NewtonOptions, Path, Step,
};

/// Disk parameters (kg, cm).
#[derive(Debug, Clone)]
pub struct Params {
    /// Radius a, cm.
    pub radius: f64,
    /// Thickness H, cm.
    pub thickness: f64,
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Trace until the pole stretch reaches this.
    pub max_pole_stretch: f64,
    /// The pressure at which the profile is reported, kg/cm².
    pub profile_pressure: f64,
    /// The pole stretch at which pressures are compared.
    pub compare_stretch: f64,
}

impl Params {
    /// §6.4: 50.8 mm diameter, 0.2 mm thick, C₁ = 9.5 C₂ = 1.75 kg/cm²; profile at 0.097 kg/cm².
    pub fn hart_smith_crisp() -> Self {
        Self {
            radius: 2.54,
            thickness: 0.02,
            c1: 1.75,
            c2: 1.75 / 9.5,
            max_pole_stretch: 6.0,
            profile_pressure: 0.097,
            compare_stretch: 5.5,
        }
    }
    /// §6.5: 38.1 cm diameter, 0.0173 cm thick, C₁ = 1.14, C₂ = 0.14 kg/cm²; 61 mm of water
    /// = 6.1 g/cm² = 0.0061 kg/cm².
    pub fn natural_rubber() -> Self {
        Self {
            radius: 19.05,
            thickness: 0.0173,
            c1: 1.14,
            c2: 0.14,
            max_pole_stretch: 4.0,
            profile_pressure: 0.0061,
            compare_stretch: 3.0,
        }
    }
}

/// The discretisation of a disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Discretization {
    /// `n` frusta along the radius.
    Axisym(usize),
    /// A sector of `degrees` (90 or 30, say: 360/degrees copies make the disk) with `rings` rings
    /// and `m` node steps per ring (see [`TriMesh::sector`]). The symmetry plane at the sector's
    /// far edge is skew unless degrees = 90: its nodes get a rotated frame (see
    /// [`Assembler::with_frames`]).
    Sector {
        degrees: f64,
        rings: usize,
        m: usize,
    },
    /// A 30° segment cut by its two radial spokes with `rings` nodes along each (the paper's
    /// §6.5 network: 8 triangles per 30° segment for 4 rings, 96 in the whole disk).
    Spokes { rings: usize },
}

impl Discretization {
    /// The models of the §6.4 convergence and cost study: the axisymmetric reduced model and the
    /// triangle sectors (a quarter, and the paper's 30° segment at three ring counts).
    pub fn study() -> [Discretization; 8] {
        [
            Discretization::Axisym(12),
            Discretization::Axisym(25),
            Discretization::Axisym(100),
            Discretization::Axisym(400),
            Discretization::Sector {
                degrees: 90.0,
                rings: 8,
                m: 2,
            },
            Discretization::Sector {
                degrees: 30.0,
                rings: 8,
                m: 1,
            },
            Discretization::Sector {
                degrees: 30.0,
                rings: 16,
                m: 1,
            },
            Discretization::Sector {
                degrees: 30.0,
                rings: 32,
                m: 1,
            },
        ]
    }
}

/// One traced disk.
#[derive(Debug, Clone)]
pub struct DiskPath {
    /// Model name, e.g. `axisym-200`, `sector-384` (element count in the model as built).
    pub model: String,
    /// Elements in the model as built (for sector models: one sector; the name counts the disk).
    pub elements: usize,
    /// Free unknowns.
    pub unknowns: usize,
    /// (pressure kg/cm², pole stretch, pole height cm) along the path.
    pub points: Vec<(f64, f64, f64)>,
    /// Pressure at the comparison pole stretch, kg/cm².
    pub pressure_at_compare: Option<f64>,
    /// Deformed profile (r, z) in cm along a radius at the profile pressure (first crossing).
    pub profile: Vec<(f64, f64)>,
    /// Total corrector iterations.
    pub iterations: usize,
}

fn trace_path<F: Float, S: Equilibrium<F, Error = ElementError>>(
    sys: &S,
    first: F,
    pole_stretch: &dyn Fn(&[F]) -> f64,
    max_stretch: f64,
) -> Result<Path<F>, SceneError> {
    let stop = |s: &Step<F>| pole_stretch(&s.u) >= max_stretch;
    let mut opts = ArcLengthOptions::new(first, F::of(1e6), &stop);
    opts.max_step_ratio = 4.0;
    arc_length(sys, &opts).map_err(SceneError::from)
}

/// Trace one disk model.
pub fn run<F: Float>(p: &Params, d: Discretization) -> Result<DiskPath, SceneError> {
    let m = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    // reference pressure: natural scale of a membrane of this size, p₀ = 4 C₁ H / a
    let p_ref = 4.0 * p.c1 * p.thickness / p.radius;
    let first = F::of(0.02);
    let h = F::of(p.thickness);
    match d {
        Discretization::Axisym(n) => {
            let pts: Vec<(F, F)> = (0..=n)
                .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
                .collect();
            let mer = Meridian::new(pts, h)?;
            let model = Model {
                x_ref: mer.x_ref(),
                elements: mer.elements,
                connectivity: mer.connectivity,
                material: m,
                pressure: F::of(p_ref),
                constraints: vec![(0, F::zero()), (2 * n, F::zero()), (2 * n + 1, F::zero())],
            };
            let asm = Assembler::new(&model)?;
            let eq = |d: usize| asm.dofs.equation[d];
            let (z0, r1, z1) = (
                eq(1).expect("free"),
                eq(2).expect("free"),
                eq(3).expect("free"),
            );
            let l0 = p.radius / n as f64;
            let pole_stretch = move |u: &[F]| {
                let (dr, dz) = (l0 + u[r1].as_f64(), u[z1].as_f64() - u[z0].as_f64());
                (dr * dr + dz * dz).sqrt() / l0
            };
            let path = trace_path(&asm, first, &pole_stretch, p.max_pole_stretch)?;
            let profile_of = |u: &[F], lam: F| {
                let x = asm.positions(u, lam);
                (0..=n)
                    .map(|i| (x[2 * i].as_f64(), x[2 * i + 1].as_f64()))
                    .collect()
            };
            finish(
                format!("axisym-{n}"),
                n,
                &asm,
                &path,
                p,
                p_ref,
                &pole_stretch,
                &|u: &[F]| u[z0].as_f64(),
                &profile_of,
            )
        }
        Discretization::Sector { .. } | Discretization::Spokes { .. } => {
            let (mesh, degrees) = match d {
                Discretization::Sector { degrees, rings, m } => (
                    TriMesh::sector(F::of(p.radius), F::of(degrees.to_radians()), rings, m)?,
                    degrees,
                ),
                Discretization::Spokes { rings } => {
                    (TriMesh::spokes(F::of(p.radius), 1, rings)?, 30.0)
                }
                Discretization::Axisym(_) => unreachable!(),
            };
            let beta = degrees.to_radians();
            let copies = (360.0 / degrees).round() as usize;
            let (elements, connectivity) = mesh
                .elements(h)
                .map_err(|(e, err)| SceneError::Tri(e, err))?;
            let ne = elements.len();
            let tol = crate::scalar::node_tolerance::<F>(p.radius);
            let mut constraints = Vec::new();
            let mut ring1 = Vec::new();
            let r1 = mesh
                .nodes
                .iter()
                .skip(1)
                .map(|x| x.x.hypot(x.y).as_f64())
                .fold(f64::INFINITY, f64::min);
            let mut radial = Vec::new();
            let mut frames = Vec::new();
            for (i, x) in mesh.nodes.iter().enumerate() {
                let (xx, yy) = (x.x.as_f64(), x.y.as_f64());
                let r = xx.hypot(yy);
                if r <= tol {
                    // the pole: on both planes
                    constraints.extend([(3 * i, F::zero()), (3 * i + 1, F::zero())]);
                    continue;
                }
                if r >= p.radius - tol {
                    constraints.extend([
                        (3 * i, F::zero()),
                        (3 * i + 1, F::zero()),
                        (3 * i + 2, F::zero()),
                    ]);
                    continue;
                }
                if yy.abs() <= tol {
                    constraints.push((3 * i + 1, F::zero()));
                    radial.push((r, i));
                }
                if (yy.atan2(xx) - beta).abs() * r <= tol {
                    // the far symmetry plane at angle β: no displacement normal to it
                    frames.push((3 * i, 3 * i + 1, F::of(beta)));
                    constraints.push((3 * i + 1, F::zero()));
                }
                if (r - r1).abs() <= tol.max(1e-6 * p.radius) {
                    ring1.push(i);
                }
            }
            radial.sort_by(|a, b| a.0.total_cmp(&b.0));
            let model = Model {
                x_ref: mesh.x_ref(),
                elements,
                connectivity,
                material: m,
                pressure: F::of(p_ref),
                constraints,
            };
            let asm = Assembler::with_frames(&model, &frames)?;
            let pole_z = asm.dofs.equation[2].expect("pole height is free");
            let nodes = &mesh.nodes;
            let pole_stretch = |u: &[F]| {
                let x = asm.positions(u, F::zero());
                let pole = [x[0].as_f64(), x[1].as_f64(), x[2].as_f64()];
                let mut s = 0.0;
                for &i in &ring1 {
                    let d: f64 = (0..3)
                        .map(|c| (x[3 * i + c].as_f64() - pole[c]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    s += d / nodes[i].x.hypot(nodes[i].y).as_f64();
                }
                s / ring1.len() as f64
            };
            let path = trace_path(&asm, first, &pole_stretch, p.max_pole_stretch)?;
            let profile_of = |u: &[F], lam: F| {
                let x = asm.positions(u, lam);
                let mut prof = vec![(0.0, x[2].as_f64())];
                prof.extend(radial.iter().filter(|(r, _)| *r > 0.0).map(|&(_, i)| {
                    (
                        x[3 * i].as_f64().hypot(x[3 * i + 1].as_f64()),
                        x[3 * i + 2].as_f64(),
                    )
                }));
                prof.push((p.radius, 0.0));
                prof
            };
            let name = match d {
                Discretization::Spokes { .. } => format!("spokes-{}", copies * ne),
                _ => format!("sector{}-{}", degrees.round(), copies * ne),
            };
            finish(
                name,
                ne,
                &asm,
                &path,
                p,
                p_ref,
                &pole_stretch,
                &|u: &[F]| u[pole_z].as_f64(),
                &profile_of,
            )
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn finish<F: Float, S: Equilibrium<F>>(
    model: String,
    elements: usize,
    sys: &S,
    path: &Path<F>,
    p: &Params,
    p_ref: f64,
    pole_stretch: &dyn Fn(&[F]) -> f64,
    pole_height: &dyn Fn(&[F]) -> f64,
    profile_of: &dyn Fn(&[F], F) -> Vec<(f64, f64)>,
) -> Result<DiskPath, SceneError> {
    let opts = NewtonOptions::for_precision::<F>();
    let points = std::iter::once((0.0, 1.0, 0.0))
        .chain(path.steps.iter().map(|s| {
            (
                s.lambda.as_f64() * p_ref,
                pole_stretch(&s.u),
                pole_height(&s.u),
            )
        }))
        .collect();
    let at = locate_where(sys, path, &|u, _| pole_stretch(u), p.compare_stretch, &opts);
    let pressure_at_compare = at.map(|s| s.lambda.as_f64() * p_ref);
    let lam_profile = p.profile_pressure / p_ref;
    let prof = locate_where(sys, path, &|_, l| l.as_f64(), lam_profile, &opts);
    let profile = prof.map(|s| profile_of(&s.u, s.lambda)).unwrap_or_default();
    Ok(DiskPath {
        model,
        elements,
        unknowns: sys.n(),
        points,
        pressure_at_compare,
        profile,
        iterations: path.steps.iter().map(|s| s.iterations).sum(),
    })
}
