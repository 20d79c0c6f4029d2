//! Small oscillations about large deformations — Oden & Kubitza §3, Eqs. (31)–(33):
//!
//! - [`prestressed_disk`]: a flat Mooney disk stretched equibiaxially and clamped, its transverse
//!   frequencies against the Bessel-zero closed form ([`crate::exact::vibration`]), from the
//!   axisymmetric model and from a full-disk triangle model (modes named `m{m}n{n}`: m nodal
//!   diameters identified from the shape's angular harmonics, n-th radial);
//! - [`inflated_disk_axisym`], [`inflated_disk_sector`]: the §6.4 disk inflated to given gas
//!   pressures (held constant during the vibration: K includes the follower load stiffness), the
//!   lowest modes with the full K, without the load stiffness and with K symmetrised;
//! - [`balloon_breathing`]: the breathing mode of the spherical balloon under constant pressure
//!   along the inflation path, through the pressure maximum where ω² = 0;
//! - [`sudden_pressure_disk`], [`sudden_pressure_disk_runs`]: the inflated disk's response to a
//!   pressure step in time (Eq. 31, Newmark average acceleration), its period against 2π/ω₁.
use crate::assemble::PressureTangent;
use crate::dynamics::{m_product, modes, EigenOptions, ModeKind};
use crate::exact::vibration::{balloon_breathing_omega2, prestressed_disk_frequency};
use crate::material::{MembraneEnergy, Mooney, NeoHookean};
use crate::membrane::mesh::{MeshError, TriMesh};
use crate::mesh::Mesh;
use crate::model::{Dof, ModelBuilder, Problem};
use crate::scalar::Float;
use crate::scenes::{balloon, disk, SceneError};
use crate::solve::Tangent;
use crate::solve::{arc_length, locate_where, ArcLengthOptions, Equilibrium, NewtonOptions, Step};

/// The prestressed disk (kg, cm, s).
#[derive(Debug, Clone)]
pub struct PrestressParams {
    /// Radius before stretching, cm.
    pub radius: f64,
    /// Thickness before stretching, cm.
    pub thickness: f64,
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Density per unit reference volume, kg·s²/cm⁴.
    pub density: f64,
    /// Equibiaxial stretch before clamping.
    pub stretch: f64,
}

impl PrestressParams {
    /// R = 10 cm, H = 0.1 cm, C₁ = 1.75, C₂ = 0.15 kg/cm², ρ₀ = 10⁻⁶ kg·s²/cm⁴, λ = 1.2.
    pub fn standard() -> Self {
        Self {
            radius: 10.0,
            thickness: 0.1,
            c1: 1.75,
            c2: 0.15,
            density: 1.0e-6,
            stretch: 1.2,
        }
    }
}

/// A model of the prestressed disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrestressModel {
    /// `n` frusta along the radius (axisymmetric modes only).
    Axisym(usize),
    /// The whole disk of triangles: `rings` rings, ring k with 6k nodes.
    Disk { rings: usize },
}

/// One transverse mode against its closed form.
#[derive(Debug, Clone)]
pub struct ModeRow {
    /// Nodal diameters.
    pub m: usize,
    /// Radial order (1 = no interior nodal circle).
    pub n: usize,
    /// ω, rad/s.
    pub omega: f64,
    /// ω_mn of the closed form, rad/s.
    pub omega_exact: f64,
}

impl ModeRow {
    /// `m{m}n{n}`.
    pub fn name(&self) -> String {
        format!("m{}n{}", self.m, self.n)
    }
}

/// The transverse modes of one model.
#[derive(Debug, Clone)]
pub struct PrestressRun {
    /// `axisym-40`, `disk-3456` (triangles).
    pub model: String,
    /// Free unknowns.
    pub unknowns: usize,
    /// Transverse modes, ascending (both members of a pair listed).
    pub rows: Vec<ModeRow>,
    /// Modes computed (transverse and in-plane) to find them.
    pub computed: usize,
    /// Asymmetry of the assembled K.
    pub asymmetry: f64,
}

/// A full disk of triangles: [`TriMesh::sector`] over 2π with its seam merged (its errors as
/// [`TriMesh::sector`]'s).
pub fn full_disk<F: Float>(a: F, rings: usize) -> Result<TriMesh<F>, MeshError> {
    let m = 6;
    let s = TriMesh::sector(a, F::TWO * F::PI(), rings, m)?;
    // ring k occupies 1 + Σ_{j<k}(jm + 1) … ; its last node (angle 2π) is its first
    let mut map: Vec<usize> = (0..s.nodes.len()).collect();
    let mut start = 1;
    for k in 1..=rings {
        let nk = k * m;
        map[start + nk] = start;
        start += nk + 1;
    }
    let mut new_index = vec![usize::MAX; s.nodes.len()];
    let mut nodes = Vec::new();
    for i in 0..s.nodes.len() {
        if map[i] == i {
            new_index[i] = nodes.len();
            nodes.push(s.nodes[i]);
        }
    }
    let triangles = s
        .triangles
        .iter()
        .map(|t| t.map(|i| new_index[map[i]]))
        .collect();
    Ok(TriMesh { nodes, triangles })
}

/// The whole disk of radius `a` ([`full_disk`], `rings` rings) with its rim (the node set
/// `rim`) pulled radially to the prestretch 1 + `e` (ū = eX in the plane, held in z): the
/// problem, its mesh, and the homogeneous stretched state u = eX at λ = 1, an equilibrium of any
/// isotropic membrane law.
#[allow(clippy::type_complexity)]
pub fn prestretched_disk<F: Float, M>(
    a: f64,
    rings: usize,
    e: f64,
    law: M,
    thickness: F,
) -> Result<(Mesh<F>, Problem<F>, Vec<F>), SceneError>
where
    M: crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
{
    let mut mesh: Mesh<F> = full_disk(F::of(a), rings)?.into();
    mesh.on_circle("rim", [0.0; 3], [0.0, 0.0, 1.0], a)?;
    let disk = ModelBuilder::new(&mesh)
        .membrane("disk", "all", law, thickness)
        .prescribe_with("rim", Dof::X, |x| x.x * e)
        .prescribe_with("rim", Dof::Y, |x| x.y * e)
        .fix("rim", &[Dof::Z])
        .build()?;
    let u = disk.dilatation(e);
    Ok((mesh, disk, u))
}

/// Transverse modes of the prestressed clamped disk: the first `wanted` of them (modes with more
/// than half their kinetic energy in the z components), with (m, n) identified from the shape.
pub fn prestressed_disk<F: Float>(
    p: &PrestressParams,
    model: PrestressModel,
    wanted: usize,
) -> Result<PrestressRun, SceneError> {
    let mat = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    let h = F::of(p.thickness);
    let e = p.stretch - 1.0;
    let exact = |m: usize, n: usize| {
        prestressed_disk_frequency(
            p.c1,
            p.c2,
            p.radius,
            p.thickness,
            p.density,
            p.stretch,
            m,
            n,
        )
    };
    // enough modes to hold `wanted` transverse ones among the in-plane ones
    let count = 3 * wanted + 8;
    match model {
        PrestressModel::Axisym(n) => {
            let pts: Vec<(F, F)> = (0..=n)
                .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
                .collect();
            let mesh = Mesh::meridian(&pts)?;
            let disk = ModelBuilder::new(&mesh)
                .membrane("disk", "all", mat, h)
                .fix("axis", &[Dof::R])
                .prescribe("end", Dof::R, e * p.radius) // the rim pulled out …
                .fix("end", &[Dof::Z]) // … and held in its plane
                .build()?;
            // the stretched state is homogeneous: u_r = (λ − 1)R, w = 0
            let u = disk.dilatation(e);
            let opts = EigenOptions::new(count.min(disk.n()));
            let rho = F::of(p.density);
            let spec = disk.modes_about(rho, &u, F::one(), 1e-9, &opts)?;
            let m = disk.mass(rho, &u, F::one())?;
            let asm = &disk;
            let zmask: Vec<f64> = asm
                .dofs()
                .free
                .iter()
                .map(|&d| if d % 2 == 1 { 1.0 } else { 0.0 })
                .collect();
            let mut rows = Vec::new();
            for md in &spec.modes {
                let z: Vec<f64> = md.shape.iter().zip(&zmask).map(|(a, b)| a * b).collect();
                if m_product(&m, &z, &z) > 0.5 && rows.len() < wanted {
                    let nn = rows.len() + 1;
                    if let Some(w) = exact(0, nn) {
                        rows.push(ModeRow {
                            m: 0,
                            n: nn,
                            omega: md.omega(),
                            omega_exact: w,
                        });
                    }
                }
            }
            Ok(PrestressRun {
                model: format!("axisym-{n}"),
                unknowns: asm.n(),
                rows,
                computed: spec.modes.len(),
                asymmetry: spec.asymmetry,
            })
        }
        PrestressModel::Disk { rings } => {
            let (mesh, disk, u) = prestretched_disk(p.radius, rings, e, mat, h)?;
            let ne = mesh.triangles.len();
            let opts = EigenOptions::new(count.min(disk.n()));
            let rho = F::of(p.density);
            let spec = disk.modes_about(rho, &u, F::one(), 1e-9, &opts)?;
            let m = disk.mass(rho, &u, F::one())?;
            let free = &disk.dofs().free;
            let zmask: Vec<f64> = free
                .iter()
                .map(|&d| if d % 3 == 2 { 1.0 } else { 0.0 })
                .collect();
            let theta: Vec<f64> = free
                .iter()
                .map(|&d| {
                    let nd = mesh.nodes[d / 3];
                    nd.y.as_f64().atan2(nd.x.as_f64())
                })
                .collect();
            // transverse modes with their dominant angular harmonic m
            let mut found: Vec<(usize, f64)> = Vec::new();
            for md in &spec.modes {
                let z: Vec<f64> = md.shape.iter().zip(&zmask).map(|(a, b)| a * b).collect();
                if m_product(&m, &z, &z) <= 0.5 {
                    continue;
                }
                let mz: Vec<f64> = {
                    // M z, through aᵀMb with unit vectors would be n² — form it once
                    let mr = m.as_ref();
                    let mut out = vec![0.0; z.len()];
                    for (j, &zj) in z.iter().enumerate().take(mr.ncols()) {
                        for q in mr.col_ptr()[j]..mr.col_ptr()[j + 1] {
                            out[mr.row_idx()[q]] += mr.val()[q].as_f64() * zj;
                        }
                    }
                    out
                };
                let power = |k: usize| -> f64 {
                    let (mut c, mut s) = (0.0, 0.0);
                    for i in 0..z.len() {
                        c += mz[i] * (k as f64 * theta[i]).cos();
                        s += mz[i] * (k as f64 * theta[i]).sin();
                    }
                    // ∫cos² = π for k > 0, ∫1 = 2π for k = 0
                    (c * c + s * s) / if k == 0 { 2.0 } else { 1.0 }
                };
                let mm = (0..=12)
                    .max_by(|&a, &b| power(a).total_cmp(&power(b)))
                    .expect("range");
                found.push((mm, md.omega()));
                if found.len() >= wanted {
                    break;
                }
            }
            let mut rows = Vec::new();
            for (i, &(mm, w)) in found.iter().enumerate() {
                let rank = found[..i].iter().filter(|(k, _)| *k == mm).count();
                let nn = if mm == 0 { rank + 1 } else { rank / 2 + 1 };
                if let Some(we) = exact(mm, nn) {
                    rows.push(ModeRow {
                        m: mm,
                        n: nn,
                        omega: w,
                        omega_exact: we,
                    });
                }
            }
            Ok(PrestressRun {
                model: format!("disk-{ne}"),
                unknowns: disk.n(),
                rows,
                computed: spec.modes.len(),
                asymmetry: spec.asymmetry,
            })
        }
    }
}

/// The §6.4 disk's modal parameters (the disk itself is [`disk::Params::hart_smith_crisp`]).
#[derive(Debug, Clone)]
pub struct InflatedParams {
    /// The disk.
    pub disk: disk::Params,
    /// Density per unit reference volume, kg·s²/cm⁴.
    pub density: f64,
    /// Gas pressures, kg/cm².
    pub pressures: Vec<f64>,
    /// Modes per pressure.
    pub count: usize,
    /// Also solve without the load stiffness and with K symmetrised (else those lists are empty).
    pub variants: bool,
}

impl InflatedParams {
    /// p = 0.02 … 0.097 kg/cm², ρ₀ = 10⁻⁶ kg·s²/cm⁴, four modes.
    pub fn standard() -> Self {
        Self {
            disk: disk::Params::hart_smith_crisp(),
            density: 1.0e-6,
            pressures: vec![0.02, 0.04, 0.06, 0.08, 0.097],
            count: 4,
            variants: true,
        }
    }
}

/// The modes at one pressure.
#[derive(Debug, Clone)]
pub struct PressureModes {
    /// Gas pressure, kg/cm².
    pub pressure: f64,
    /// Pole height, cm.
    pub pole_height: f64,
    /// ω (rad/s) with the full tangent (incl. the follower load stiffness), ascending.
    pub omega: Vec<f64>,
    /// Kinds of those modes (all oscillatory for a stable state).
    pub kinds: Vec<ModeKind>,
    /// Share of each mode's transverse motion that does not vary with the angle, Σ_k r_k W_k z̄_k²
    /// / Σ_k r_k Σ_j w_j z_j² over the rings k (trapezoid weights w_j in θ, W_k their sum, z̄_k
    /// the weighted ring mean of z): 1 for the axisymmetric model; near 1 for the segment's
    /// m = 0 modes and near 0 for its m = 6, 12, … modes.
    pub axisymmetric_share: Vec<f64>,
    /// ω without the pressure load stiffness (K_material + K_geometric only).
    pub omega_no_load_stiffness: Vec<f64>,
    /// ω with K replaced by (K + Kᵀ)/2.
    pub omega_symmetrized: Vec<f64>,
    /// max|K − Kᵀ|/max|K| of the full tangent.
    pub asymmetry: f64,
    /// max|L − Lᵀ|/max|L| of the assembled load stiffness alone.
    pub load_asymmetry: f64,
    /// Deformed meridian (r, z), cm (axisymmetric model; empty for the sector).
    pub profile: Vec<(f64, f64)>,
    /// Mode shapes along the meridian: per mode, per node (Δr, Δz), M-normalised.
    pub shapes: Vec<Vec<(f64, f64)>>,
}

/// One model's modes at every pressure.
#[derive(Debug, Clone)]
pub struct InflatedModes {
    /// `axisym-400`, `sector30-768`.
    pub model: String,
    /// Free unknowns.
    pub unknowns: usize,
    /// Per pressure.
    pub pressures: Vec<PressureModes>,
}

/// Trace the disk by arc length to the largest pressure and locate each pressure on the path.
pub(crate) fn inflated_states<F: Float, S: Equilibrium<F>>(
    sys: &S,
    p_ref: f64,
    pressures: &[f64],
) -> Result<Vec<Step<F>>, SceneError>
where
    SceneError: From<crate::solve::PathError<F, S::Error>>,
{
    let top = pressures.iter().cloned().fold(0.0, f64::max) / p_ref;
    let stop = |s: &Step<F>| s.lambda.as_f64() >= 1.02 * top;
    let mut opts = ArcLengthOptions::new(F::of(0.02), F::of(1e6), &stop);
    opts.max_step_ratio = 4.0;
    let path = arc_length(sys, &opts).map_err(SceneError::from)?;
    let nopts = NewtonOptions::for_precision::<F>();
    pressures
        .iter()
        .map(|&pr| {
            locate_where(sys, &path, &|_, l| l.as_f64(), pr / p_ref, &nopts)
                .ok_or_else(|| SceneError::Path(format!("pressure {pr} not reached")))
        })
        .collect()
}

/// The stiffnesses at a state: the full K of `exact`, the K without load stiffness of `none`
/// (the same problem built with [`PressureTangent::None`]: one load mechanism, no stiffness
/// rebuilt by hand), and the asymmetry of the load stiffness K − K_none = −λpL.
fn stiffness_variants<F: Float>(
    exact: &Problem<F>,
    none: &Problem<F>,
    u: &[F],
    lambda: F,
) -> Result<(Tangent<F>, Tangent<F>, f64), SceneError> {
    let k = exact.evaluate(u, lambda)?.tangent;
    let k_no = none.evaluate(u, lambda)?.tangent;
    let mut load = k.clone();
    for (a, b) in load.val_mut().iter_mut().zip(k_no.val()) {
        *a -= *b;
    }
    Ok((k, k_no, crate::solve::asymmetry(&load)))
}

/// The §6.4 disk as `n` frusta along a radius (pole on the axis, rim clamped), the follower
/// pressure `pressure` at λ = 1 with load stiffness `tangent`.
pub(crate) fn inflated_axisym_problem<F: Float>(
    p: &disk::Params,
    n: usize,
    tangent: PressureTangent,
    pressure: f64,
) -> Result<Problem<F>, SceneError> {
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
        .collect();
    let mesh = Mesh::meridian(&pts)?;
    Ok(ModelBuilder::new(&mesh)
        .membrane(
            "disk",
            "all",
            Mooney::new(F::of(p.c1), F::of(p.c2))?,
            F::of(p.thickness),
        )
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::R, Dof::Z])
        .follower_pressure("all", pressure)
        .pressure_tangent(tangent)
        .build()?)
}

/// The axisymmetric model with `n` frusta at every pressure (see the module doc).
pub fn inflated_disk_axisym<F: Float>(
    ip: &InflatedParams,
    n: usize,
) -> Result<InflatedModes, SceneError> {
    let p = &ip.disk;
    let p_ref = disk::reference_pressure(p);
    let asm = inflated_axisym_problem::<F>(p, n, PressureTangent::Exact, p_ref)?;
    let none = inflated_axisym_problem::<F>(p, n, PressureTangent::None, p_ref)?;
    let states = inflated_states(&asm, p_ref, &ip.pressures)?;
    let rho = F::of(ip.density);
    let mut out = Vec::new();
    for (s, &pr) in states.iter().zip(&ip.pressures) {
        let opts = EigenOptions::new(ip.count);
        let spec = asm.modes_about(rho, &s.u, s.lambda, 1e-8, &opts)?;
        let mm = asm.mass(rho, &s.u, s.lambda)?;
        let (no, sym, load_asym) = if ip.variants {
            let (k, k_no, load_asym) = stiffness_variants(&asm, &none, &s.u, s.lambda)?;
            let no = modes(&k_no, &mm, &opts)?;
            let sym = EigenOptions {
                symmetrize: true,
                ..opts
            };
            (
                no.modes.iter().map(|m| m.omega()).collect(),
                modes(&k, &mm, &sym)?
                    .modes
                    .iter()
                    .map(|m| m.omega())
                    .collect(),
                load_asym,
            )
        } else {
            (Vec::new(), Vec::new(), f64::NAN)
        };
        let x = asm.positions(&s.u, s.lambda);
        let profile: Vec<(f64, f64)> = (0..=n)
            .map(|i| (x[2 * i].as_f64(), x[2 * i + 1].as_f64()))
            .collect();
        let shapes = spec
            .modes
            .iter()
            .map(|md| {
                let mut g = vec![0.0; asm.n_dofs()];
                for (i, &d) in asm.dofs().free.iter().enumerate() {
                    g[d] = md.shape[i];
                }
                (0..=n).map(|i| (g[2 * i], g[2 * i + 1])).collect()
            })
            .collect();
        out.push(PressureModes {
            pressure: pr,
            pole_height: x[1].as_f64(),
            omega: spec.modes.iter().map(|m| m.omega()).collect(),
            kinds: spec.modes.iter().map(|m| m.kind).collect(),
            axisymmetric_share: vec![1.0; spec.modes.len()],
            omega_no_load_stiffness: no,
            omega_symmetrized: sym,
            asymmetry: spec.asymmetry,
            load_asymmetry: load_asym,
            profile,
            shapes,
        });
    }
    Ok(InflatedModes {
        model: format!("axisym-{n}"),
        unknowns: asm.n(),
        pressures: out,
    })
}

/// [`PressureModes::axisymmetric_share`] of the nodal field `z` on [`TriMesh::sector`]`(a, β,
/// rings, 1)` (the pole, then ring k = 1…rings with k + 1 nodes from θ = 0 to β).
fn ring_axisymmetric_share(z: &[f64], rings: usize) -> f64 {
    let (mut mean_part, mut whole) = (0.0, 0.0);
    let mut start = 1;
    for k in 1..=rings {
        let ring = &z[start..=start + k];
        let w = |j: usize| if j == 0 || j == k { 0.5 } else { 1.0 };
        let (mut sum, mut sq) = (0.0, 0.0);
        for (j, &v) in ring.iter().enumerate() {
            sum += w(j) * v;
            sq += w(j) * v * v;
        }
        // Σ_j w_j = k; the ring's area weight is its radius, ∝ k
        mean_part += sum * sum;
        whole += k as f64 * sq;
        start += k + 1;
    }
    if whole > 0.0 {
        mean_part / whole
    } else {
        0.0
    }
}

/// The 30° segment of triangles between its two symmetry planes (`rings` rings, one node step
/// per ring, as [`disk::Discretization::Sector`]): it represents only the modes symmetric about
/// both planes, m = 0, 6, 12, … nodal diameters.
pub fn inflated_disk_sector<F: Float>(
    ip: &InflatedParams,
    rings: usize,
    count: usize,
) -> Result<InflatedModes, SceneError> {
    let p = &ip.disk;
    let degrees = 30.0f64;
    let p_ref = disk::reference_pressure(p);
    let mesh = Mesh::<F>::sector(F::of(p.radius), F::of(degrees.to_radians()), rings, 1)?;
    let ne = mesh.triangles.len();
    let sector = |tangent| -> Result<Problem<F>, SceneError> {
        let law = Mooney::new(F::of(p.c1), F::of(p.c2))?;
        let b = ModelBuilder::new(&mesh).membrane("disk", "all", law, F::of(p.thickness));
        Ok(disk::sector_supports(b, degrees)
            .follower_pressure("all", p_ref)
            .pressure_tangent(tangent)
            .build()?)
    };
    let asm = sector(PressureTangent::Exact)?;
    let none = sector(PressureTangent::None)?;
    let states = inflated_states(&asm, p_ref, &ip.pressures)?;
    let rho = F::of(ip.density);
    let pole_z = asm.equation(0, Dof::Z).expect("pole height free");
    let mut out = Vec::new();
    for (s, &pr) in states.iter().zip(&ip.pressures) {
        let opts = EigenOptions::new(count);
        let spec = asm.modes_about(rho, &s.u, s.lambda, 1e-8, &opts)?;
        let mm = asm.mass(rho, &s.u, s.lambda)?;
        let (no, sym, load_asym) = if ip.variants {
            let (k, k_no, load_asym) = stiffness_variants(&asm, &none, &s.u, s.lambda)?;
            let no = modes(&k_no, &mm, &opts)?;
            let sym = EigenOptions {
                symmetrize: true,
                ..opts
            };
            (
                no.modes.iter().map(|m| m.omega()).collect(),
                modes(&k, &mm, &sym)?
                    .modes
                    .iter()
                    .map(|m| m.omega())
                    .collect(),
                load_asym,
            )
        } else {
            (Vec::new(), Vec::new(), f64::NAN)
        };
        let axisymmetric_share = spec
            .modes
            .iter()
            .map(|md| {
                let mut z = vec![0.0; mesh.nodes.len()];
                for (i, &d) in asm.dofs().free.iter().enumerate() {
                    if d % 3 == 2 {
                        z[d / 3] = md.shape[i];
                    }
                }
                ring_axisymmetric_share(&z, rings)
            })
            .collect();
        out.push(PressureModes {
            pressure: pr,
            pole_height: s.u[pole_z].as_f64(),
            omega: spec.modes.iter().map(|m| m.omega()).collect(),
            kinds: spec.modes.iter().map(|m| m.kind).collect(),
            axisymmetric_share,
            omega_no_load_stiffness: no,
            omega_symmetrized: sym,
            asymmetry: spec.asymmetry,
            load_asymmetry: load_asym,
            profile: Vec::new(),
            shapes: Vec::new(),
        });
    }
    Ok(InflatedModes {
        model: format!("sector30-{}", 12 * ne),
        unknowns: asm.n(),
        pressures: out,
    })
}

/// One point of the balloon's breathing-mode curve.
#[derive(Debug, Clone, Copy)]
pub struct BreathingPoint {
    /// Equatorial stretch r/R.
    pub stretch: f64,
    /// Gas pressure (FE path), kg/cm².
    pub pressure: f64,
    /// FE breathing ω², (rad/s)²: the mode of the lowest few most like a uniform expansion.
    pub omega2_fe: f64,
    /// Closed form [`balloon_breathing_omega2`] at the FE stretch.
    pub omega2_exact: f64,
    /// (ΦᵀMb)²/(bᵀMb) of the chosen mode with the uniform expansion b (1 = pure breathing).
    pub overlap: f64,
}

/// The breathing mode along the balloon's inflation path ([`balloon::Params`], half meridian,
/// pressure held constant during the vibration), material `m` with constants (c1, c2_exact).
pub fn balloon_breathing<
    F: Float,
    M: MembraneEnergy<F> + crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
>(
    p: &balloon::Params,
    m: M,
    c2_exact: f64,
    density: f64,
) -> Result<Vec<BreathingPoint>, SceneError> {
    let p_ref = balloon::reference_pressure(p);
    let (asm, eq_dof) = balloon::problem(p, m, p_ref)?;
    let stretch = |u: &[F]| 1.0 + u[eq_dof].as_f64() / p.radius;
    let stop = |s: &Step<F>| stretch(&s.u) >= p.max_stretch;
    let mut opts = ArcLengthOptions::new(F::of(0.05), F::of(50.0), &stop);
    opts.max_step_ratio = 2.0;
    let path = arc_length(&asm, &opts).map_err(SceneError::from)?;
    let rho = F::of(density);
    let eopts = EigenOptions::new(8.min(asm.n()));
    let mut out = Vec::with_capacity(path.steps.len());
    for s in &path.steps {
        let spec = asm.modes_about(rho, &s.u, s.lambda, 1e-8, &eopts)?;
        let mm = asm.mass(rho, &s.u, s.lambda)?;
        let x = asm.positions(&s.u, s.lambda);
        let b: Vec<f64> = asm.dofs().free.iter().map(|&d| x[d].as_f64()).collect();
        let bb = m_product(&mm, &b, &b);
        let (best, overlap) = spec
            .modes
            .iter()
            .map(|md| (md, m_product(&mm, &md.shape, &b).powi(2) / bb))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("modes");
        let l = stretch(&s.u);
        out.push(BreathingPoint {
            stretch: l,
            pressure: s.lambda.as_f64() * p_ref,
            omega2_fe: best.omega2,
            omega2_exact: balloon_breathing_omega2(p.c1, c2_exact, p.radius, density, l),
            overlap,
        });
    }
    Ok(out)
}

/// Both balloons (Mooney, neo-Hookean with C = C₁) of [`balloon::Params::standard`], ρ₀ = 10⁻⁶.
pub fn balloon_modes<F: Float>(
    p: &balloon::Params,
    density: f64,
) -> Result<Vec<(&'static str, Vec<BreathingPoint>)>, SceneError> {
    Ok(vec![
        (
            "mooney",
            balloon_breathing::<F, _>(p, Mooney::new(F::of(p.c1), F::of(p.c2))?, p.c2, density)?,
        ),
        (
            "neo-hookean",
            balloon_breathing::<F, _>(p, NeoHookean::new(F::of(p.c1))?, 0.0, density)?,
        ),
    ])
}

/// Two breathing curves at the same stretch: for each point (stretch, e) of `other` inside the
/// stretch range of `reference`, e minus `reference`'s e interpolated quadratically through its
/// three nearest points (both ascending in stretch). With e = ω²_FE − ω²_exact(stretch) the
/// difference is that of the FE ω² at the same stretch, and what is interpolated is the smooth
/// discretisation error (≈ 10² (rad/s)²), not ω² itself (10⁵ per unit of stretch): the two
/// paths of an adaptive arc length do not stop at the same stretches.
pub fn same_stretch_difference(reference: &[(f64, f64)], other: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if reference.len() < 3 {
        return Vec::new();
    }
    let (lo, hi) = (reference[0].0, reference[reference.len() - 1].0);
    other
        .iter()
        .filter(|(x, _)| (lo..=hi).contains(x))
        .map(|&(x, e)| {
            let i = reference
                .iter()
                .position(|q| q.0 >= x)
                .unwrap_or(reference.len() - 1)
                .clamp(1, reference.len() - 2);
            let [a, b, c] = [reference[i - 1], reference[i], reference[i + 1]];
            let l = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| {
                (x - q.0) * (x - r.0) / ((p.0 - q.0) * (p.0 - r.0))
            };
            let e_ref = a.1 * l(a, b, c) + b.1 * l(b, a, c) + c.1 * l(c, a, b);
            (x, e - e_ref)
        })
        .collect()
}

/// A suddenly pressurised disk (Eq. 31 in time, Newmark average acceleration), one time step.
#[derive(Debug, Clone)]
pub struct SuddenPressure {
    /// Newmark steps per linear period T₁ = 2π/ω₁.
    pub steps_per_period: usize,
    /// The time step T₁/`steps_per_period`, s.
    pub dt: f64,
    /// Period of the mode-1 coordinate q₁(t) = Φ₁ᵀM(u(t) − u₁) (u₁ the static state at p₁): the
    /// mean spacing of its upward zero crossings (linearly interpolated between steps), s.
    pub period_fe: f64,
    /// 2π/ω₁ of the lowest mode about the state at p₁, s.
    pub period_linear: f64,
    /// (t s, pole height cm) along the history.
    pub pole: Vec<(f64, f64)>,
}

/// The suddenly pressurised disk at several time steps, from the same states and mode.
#[derive(Debug, Clone)]
pub struct SuddenPressureRuns {
    /// ω₁ of the lowest mode about the state at p₁, rad/s.
    pub omega1: f64,
    /// Pole height of the static state at p₀ (where the history starts, at rest), cm.
    pub pole_start: f64,
    /// Pole height of the static state at p₁ (about which it oscillates), cm.
    pub pole_static: f64,
    /// One history per requested steps per period, in the order asked.
    pub runs: Vec<SuddenPressure>,
}

/// The axisymmetric §6.4 disk (`n` frusta) at rest in equilibrium at p₀, the pressure raised at
/// t = 0 to p₁ and held: `periods` × `steps_per_period` Newmark steps of T₁/`steps_per_period`.
pub fn sudden_pressure_disk<F: Float>(
    ip: &InflatedParams,
    n: usize,
    p0: f64,
    p1: f64,
    steps_per_period: usize,
    periods: usize,
) -> Result<SuddenPressure, SceneError> {
    let mut r = sudden_pressure_disk_runs::<F>(ip, n, p0, p1, &[steps_per_period], periods)?;
    Ok(r.runs.remove(0))
}

/// [`sudden_pressure_disk`] at each of `steps_per_period` (side by side): the static states at
/// p₀ and p₁ and the lowest mode about p₁ are found once.
pub fn sudden_pressure_disk_runs<F: Float>(
    ip: &InflatedParams,
    n: usize,
    p0: f64,
    p1: f64,
    steps_per_period: &[usize],
    periods: usize,
) -> Result<SuddenPressureRuns, SceneError> {
    use rayon::prelude::*;
    let p = &ip.disk;
    let p_ref = disk::reference_pressure(p);
    let asm = inflated_axisym_problem::<F>(p, n, PressureTangent::Exact, p_ref)?;
    let states = inflated_states(&asm, p_ref, &[p0, p1])?;
    let (s0, s1) = (&states[0], &states[1]);
    let rho = F::of(ip.density);
    let spec = asm.modes_about(rho, &s1.u, s1.lambda, 1e-8, &EigenOptions::new(1))?;
    let w1 = spec.modes[0].omega();
    let period_linear = 2.0 * std::f64::consts::PI / w1;
    let mm = asm.mass(rho, &s1.u, s1.lambda)?;
    let pole_z = asm.equation(0, Dof::Z).expect("pole height free");
    let u1: Vec<f64> = s1.u.iter().map(|v| v.as_f64()).collect();
    let run = |&spp: &usize| -> Result<SuddenPressure, SceneError> {
        let dt = period_linear / spp as f64;
        let hist = crate::dynamics::transient::newmark(
            &asm,
            &mm,
            &s0.u,
            s1.lambda,
            dt,
            spp * periods,
            1e-10,
        )?;
        let q: Vec<f64> = hist
            .iter()
            .map(|u| {
                let d: Vec<f64> = u.iter().zip(&u1).map(|(a, b)| a - b).collect();
                m_product(&mm, &spec.modes[0].shape, &d)
            })
            .collect();
        // upward zero crossings of q₁, linearly interpolated
        let crossings: Vec<f64> = q
            .windows(2)
            .enumerate()
            .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
            .map(|(i, w)| (i as f64 + w[0] / (w[0] - w[1])) * dt)
            .collect();
        if crossings.len() < 2 {
            return Err(SceneError::Path("fewer than two periods resolved".into()));
        }
        let period_fe =
            (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        Ok(SuddenPressure {
            steps_per_period: spp,
            dt,
            period_fe,
            period_linear,
            pole: hist
                .iter()
                .enumerate()
                .map(|(i, u)| (i as f64 * dt, u[pole_z]))
                .collect(),
        })
    };
    let runs = steps_per_period
        .par_iter()
        .map(run)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SuddenPressureRuns {
        omega1: w1,
        pole_start: s0.u[pole_z].as_f64(),
        pole_static: s1.u[pole_z].as_f64(),
        runs,
    })
}
