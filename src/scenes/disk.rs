//! Inflation of an initially flat, clamped circular rubber membrane — Oden & Kubitza §6.4
//! (Fig. 11, Hart-Smith & Crisp's synthetic rubber) and §6.5 (Fig. 14, natural rubber).
//!
//! Two models of the same disk: the axisymmetric reduced model (frusta along a radius) and a
//! sector of flat triangles between two symmetry planes — a 30° segment as the paper used (its far
//! plane is skew: those nodes are given a rotated frame), or a quarter. Both
//! start flat — no transverse stiffness — through the damped first Newton solve (see
//! `solve::newton`) and then follow the path by arc length in the pressure.
use crate::material::Mooney;
use crate::mesh::Mesh;
use crate::model::{Dof, Model, Problem, XYZ};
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
    /// and `m` node steps per ring (see [`crate::mesh::Mesh::sector`]). The symmetry plane at the sector's
    /// far edge is skew unless degrees = 90: its nodes get a rotated frame (see
    /// [`crate::assemble::Assembler::with_frames`]).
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

fn trace_path<F: Float, S: Equilibrium<F>>(
    sys: &S,
    first: F,
    pole_stretch: &dyn Fn(&[F]) -> f64,
    max_stretch: f64,
) -> Result<Path<F>, SceneError>
where
    SceneError: From<crate::solve::PathError<F, S::Error>>,
{
    let stop = |s: &Step<F>| pole_stretch(&s.u) >= max_stretch;
    let mut opts = ArcLengthOptions::new(first, F::of(1e6), &stop);
    opts.max_step_ratio = 4.0;
    arc_length(sys, &opts).map_err(SceneError::from)
}

/// The reference pressure of the disk's paths: the natural scale of a membrane of this size,
/// p₀ = 4 C₁ H / a (kg/cm²); the load factor multiplies it.
pub fn reference_pressure(p: &Params) -> f64 {
    4.0 * p.c1 * p.thickness / p.radius
}

/// The axisymmetric disk of `n` frusta along a radius: the pole held radially (`axis`), the
/// rim (`end`) clamped, the follower pressure [`reference_pressure`] at λ = 1.
pub fn axisym_problem<F: Float, M>(p: &Params, n: usize, law: M) -> Result<Problem<F>, SceneError>
where
    M: crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
{
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
        .collect();
    let mesh = Mesh::meridian(&pts)?;
    Ok(Model::builder(&mesh)
        .membrane("disk", "all", law, F::of(p.thickness))
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::R, Dof::Z])
        .follower_pressure("all", reference_pressure(p))
        .build()?)
}

/// The triangulated sector of a disk discretization (a [`Discretization::Sector`] or
/// [`Discretization::Spokes`]) with its opening angle in degrees.
pub fn sector_mesh<F: Float>(p: &Params, d: Discretization) -> Result<(Mesh<F>, f64), SceneError> {
    Ok(match d {
        Discretization::Sector { degrees, rings, m } => (
            Mesh::sector(F::of(p.radius), F::of(degrees.to_radians()), rings, m)?,
            degrees,
        ),
        Discretization::Spokes { rings } => (Mesh::spokes(F::of(p.radius), 1, rings)?, 30.0),
        Discretization::Axisym(_) => {
            return Err(SceneError::Path(
                "an axisymmetric discretization has no sector mesh".to_string(),
            ))
        }
    })
}

/// The disk's sector supports, once for every scene that uses them: the pole held in its
/// plane, the rim clamped, the plane θ = 0 a symmetry plane, the far plane θ = `degrees` a
/// symmetry plane through the axis (its nodes in rotated frames).
pub fn sector_supports<'a, F: Float + 'static>(
    b: crate::model::ModelBuilder<'a, F>,
    degrees: f64,
) -> crate::model::ModelBuilder<'a, F> {
    b.fix("pole", &[Dof::X, Dof::Y])
        .fix("rim", &XYZ)
        .symmetry_plane("symmetry_0", [0.0, 1.0, 0.0])
        .vertical_symmetry("symmetry_1", degrees.to_radians())
}

/// The sector model of the disk on `mesh`: triangles of thickness H, the sector supports,
/// the follower pressure [`reference_pressure`] at λ = 1.
pub fn sector_problem<F: Float, M>(
    p: &Params,
    mesh: &Mesh<F>,
    degrees: f64,
    law: M,
) -> Result<Problem<F>, SceneError>
where
    M: crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
{
    let b = Model::builder(mesh).membrane("disk", "all", law, F::of(p.thickness));
    Ok(sector_supports(b, degrees)
        .follower_pressure("all", reference_pressure(p))
        .build()?)
}

/// Trace one disk model.
pub fn run<F: Float>(p: &Params, d: Discretization) -> Result<DiskPath, SceneError> {
    let m = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    let p_ref = reference_pressure(p);
    let first = F::of(0.02);
    match d {
        Discretization::Axisym(n) => {
            let problem = axisym_problem(p, n, m)?;
            let eq = |node: usize, dof: Dof| problem.equation(node, dof).expect("free");
            let (z0, r1, z1) = (eq(0, Dof::Z), eq(1, Dof::R), eq(1, Dof::Z));
            let l0 = p.radius / n as f64;
            let pole_stretch = move |u: &[F]| {
                let (dr, dz) = (l0 + u[r1].as_f64(), u[z1].as_f64() - u[z0].as_f64());
                (dr * dr + dz * dz).sqrt() / l0
            };
            let path = trace_path(&problem, first, &pole_stretch, p.max_pole_stretch)?;
            let profile_of = |u: &[F], lam: F| {
                let x = problem.positions(u, lam);
                (0..=n)
                    .map(|i| (x[2 * i].as_f64(), x[2 * i + 1].as_f64()))
                    .collect()
            };
            finish(
                format!("axisym-{n}"),
                n,
                &problem,
                &path,
                p,
                p_ref,
                &pole_stretch,
                &|u: &[F]| u[z0].as_f64(),
                &profile_of,
            )
        }
        Discretization::Sector { .. } | Discretization::Spokes { .. } => {
            let (mesh, degrees) = sector_mesh::<F>(p, d)?;
            let copies = (360.0 / degrees).round() as usize;
            let ne = mesh.triangles.len();
            let problem = sector_problem(p, &mesh, degrees, m)?;
            let tol = mesh.tolerance().max(1e-6 * p.radius);
            let r_of = |i: usize| mesh.position(i).x.hypot(mesh.position(i).y);
            let r1 = (1..mesh.nodes.len())
                .map(r_of)
                .fold(f64::INFINITY, f64::min);
            let ring1 = mesh.nodes_where(|x| (x.x.hypot(x.y) - r1).abs() <= tol);
            // the profile along θ = 0, pole and rim excluded, by radius
            let rim = mesh.node_set("rim")?;
            let mut radial: Vec<(f64, usize)> = mesh
                .node_set("symmetry_0")?
                .iter()
                .filter(|&&i| i != 0 && !rim.contains(&i))
                .map(|&i| (r_of(i), i))
                .collect();
            radial.sort_by(|a, b| a.0.total_cmp(&b.0));
            let pole_z = problem.equation(0, Dof::Z).expect("pole height is free");
            let nodes = &mesh.nodes;
            let pole_stretch = |u: &[F]| {
                let x = problem.positions(u, F::zero());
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
            let path = trace_path(&problem, first, &pole_stretch, p.max_pole_stretch)?;
            let profile_of = |u: &[F], lam: F| {
                let x = problem.positions(u, lam);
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
                &problem,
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
