//! A closed circular tube of fibre-reinforced fabric under internal follower pressure (issue 18,
//! item 4; O&K §4.1.3, Eqs. 56–59): R = 10 cm, h = 0.05 cm, core E = 50 kg/cm², ν = 0.45,
//! fibres E_f = 20 000 kg/cm², ν_f = 0.3, k = 0.3, at α to the axis; p = 0.05 kg/cm². A single
//! ply at α, and a balanced two-ply tube (plies of h/2 at +α and −α: the same thickness and
//! fibre content), against the closed form of the uniform state ([`crate::exact::fabric_tube`]).
//!
//! # The model: a segment in exactly the uniform state
//!
//! A segment of `rows` rows of quadrilaterals (two triangles each, `around` per ring) between
//! the bottom ring Z = 0 and the top ring Z = rows·ΔZ, triangles built in the material frame
//! with y₁ along the axis ([`crate::model::ModelBuilder::membrane_along`]) and normals outward (the pressure's
//! side), so y₂ = n × y₁ = −e_Θ: fibres at α towards +e_Θ are at −α in the element frame.
//!
//! The mesh is invariant under the screw (Θ, Z) → (Θ + 2π/N, Z + ΔZ) group, and under the
//! half-turn about the radius through any node ((Θ − Θ₀, Z − Z₀) → −(Θ − Θ₀, Z − Z₀)); so is
//! the uniform (helical) state of an endless tube, with fibres as lines. By the half-turn, the
//! force that the elements on one side of a ring exert on a ring node (pressure share included)
//! has no radial component: cutting the endless tube at a ring needs only tangential and axial
//! forces on the cut. The segment is therefore in *exactly* the uniform state of the endless
//! discrete tube (no end effect at all) with
//! - the bottom ring free radially, held tangentially (a vertical symmetry plane through each
//!   node) and axially: this removes the rigid motions and supplies the cut's forces;
//! - the top ring free in every direction (free to twist: no tangential force, no torque)
//!   and loaded axially by pπr²/N per node, r the *current* radius — the closed end's load.
//!
//! The end load of the current radius is not a dead load: the pressure is held at its full
//! value at every load factor ([`crate::model::ModelBuilder::held`]) while the nodal forces are λ·pπR²/N,
//! and λ is an unknown beside u, with the equation λ = (r/R)² (Newton on both, bordered). Since
//! nothing varies along the axis, one row of triangles is the whole model (a longer segment
//! repeats it: [`Params::rows`]). The measurements come from the middle row's two rings
//! (radius, height and the rotation of their nodes), the fibre stretch from the deformation of
//! its triangles. What separates the FE from the closed form is only the
//! faceting (chords for arcs): the hoop edges are exact (a polygon's chord ratio is r/R, and its
//! hoop tension balances the pressure exactly), but a flat triangle sees the shear of the
//! twist reduced by about cos(π/N), an O((π/N)²) error ([`Params::around`]).
use crate::exact::fabric_tube::{uniform_state, FabricTube, Layup, UniformState};
use crate::material::Fabric;
use crate::mesh::{CellKind, Mesh};
use crate::model::{Dof, Model, Problem};
use crate::scenes::SceneError;
use crate::solve::newton::converged;
use crate::solve::{Equilibrium, LinearSolver, NewtonOptions, SolveError};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The scene's constants.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// The tube and its fabric.
    pub tube: FabricTube,
    /// The largest internal pressure, kg/cm².
    pub pressure: f64,
    /// Fibre angles to the axis, degrees, in the order they are solved.
    pub angles_deg: Vec<f64>,
    /// Nodes per ring N. The faceting error of the shear is about (π/N)²/2: 1.2e-3 at N = 64.
    pub around: usize,
    /// Rows of quadrilaterals along the segment (at least 1). The state is uniform end to end
    /// (module doc), so one row is all the scene needs: three give the same stretches and
    /// twist to 5e-12 and take six times the CPU time (2.5 times the unknowns; the sparse LU,
    /// which grows faster than that, is most of it).
    pub rows: usize,
    /// Reference axial length of a row, cm.
    pub row_length: f64,
}

impl Params {
    /// Issue 18's tube and sweep (0° to 90° by 5°, and arctan √2 = 54.74°), N = 64, one row
    /// of 1 cm.
    pub fn standard() -> Self {
        let mut angles_deg: Vec<f64> = (0..=18).map(|i| 5.0 * i as f64).collect();
        angles_deg.push(netting_angle_deg());
        angles_deg.sort_by(f64::total_cmp);
        Self {
            tube: FabricTube::standard(),
            pressure: 0.05,
            angles_deg,
            around: 64,
            rows: 1,
            row_length: 1.0,
        }
    }
}

/// The netting angle arctan √2 in degrees (54.7356°).
pub fn netting_angle_deg() -> f64 {
    2f64.sqrt().atan().to_degrees()
}

/// Which tube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ply {
    /// One ply of thickness h at α.
    Single,
    /// Two plies of thickness h/2 at ±α on the same triangles.
    Balanced,
}

/// What is measured of one uniform state, FE or closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// λ_θ = r/R.
    pub hoop_stretch: f64,
    /// λ_z.
    pub axial_stretch: f64,
    /// Twist per unit reference length, rad/cm (positive: the angle grows with Z).
    pub twist_per_length: f64,
    /// The stretch of the fibres (the material line at α to the axis; either family).
    pub fibre_stretch: f64,
}

impl From<UniformState> for Measured {
    fn from(u: UniformState) -> Self {
        Self {
            hoop_stretch: u.hoop_stretch,
            axial_stretch: u.axial_stretch,
            twist_per_length: u.twist_per_length,
            fibre_stretch: u.fibre_stretch,
        }
    }
}

/// One fibre angle of one tube: the FE state and the closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub ply: Ply,
    pub angle_deg: f64,
    pub pressure: f64,
    pub fe: Measured,
    pub closed_form: Measured,
    /// Newton iterations on (u, λ) (the end load updated at every one).
    pub newton_iterations: usize,
    /// The largest of |λ_z(row) − λ_z| over the rows and |r_i/R − λ_θ| over the rings (the
    /// bottom ring's radius against the top ring's in a one-row segment): zero up to round-off
    /// if the segment is uniform end to end.
    pub nonuniformity: f64,
}

/// The sweep of both tubes.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub single: Vec<Row>,
    pub balanced: Vec<Row>,
}

/// The segment's mesh: rings i = 0 … rows of `around` nodes, node i·N + j at (R cos Θⱼ,
/// R sin Θⱼ, iΔZ); two triangles per quadrilateral with outward normals (cell set `"tube"`),
/// duplicated as `"second ply"` for the balanced tube; node sets `"ring i"`, `"bottom j"` (one
/// per bottom node, for its own symmetry plane) and `"top"`.
pub fn mesh(p: &Params) -> Result<Mesh<f64>, SceneError> {
    let (n, rows, r) = (p.around, p.rows, p.tube.radius);
    if n < 3 || rows < 1 || !(p.row_length > 0.0) {
        return Err(SceneError::Path(format!(
            "a tube segment needs at least 3 nodes per ring and a row of positive length (got {n}, {rows}, {})",
            p.row_length
        )));
    }
    let theta = |j: usize| 2.0 * PI * j as f64 / n as f64;
    let mut nodes = Vec::with_capacity(n * (rows + 1));
    for i in 0..=rows {
        for j in 0..n {
            let t = theta(j);
            nodes.push([r * t.cos(), r * t.sin(), i as f64 * p.row_length]);
        }
    }
    let id = |i: usize, j: usize| i * n + j % n;
    let mut triangles = Vec::with_capacity(4 * n * rows);
    for i in 0..rows {
        for j in 0..n {
            let (a, b, c, d) = (id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j));
            // a → b along +Θ, b → c along +Z: normal e_Θ × e_Z = e_r, outward
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let single = triangles.len();
    triangles.extend_from_within(..);
    let mut mesh = Mesh::<f64>::from_triangles(nodes, triangles);
    mesh.add_cell_set("tube", CellKind::Triangle, (0..single).collect())?;
    mesh.add_cell_set(
        "second ply",
        CellKind::Triangle,
        (single..2 * single).collect(),
    )?;
    for i in 0..=rows {
        mesh.add_node_set(&format!("ring {i}"), (0..n).map(|j| id(i, j)).collect())?;
    }
    for j in 0..n {
        mesh.add_node_set(&format!("bottom {j}"), vec![id(0, j)])?;
    }
    mesh.add_node_set("top", (0..n).map(|j| id(rows, j)).collect())?;
    Ok(mesh)
}

/// The fabric at fibre angle `alpha` (rad, towards +e_Θ) in the element frame (y₂ = −e_Θ).
fn fabric(tube: &FabricTube, alpha: f64) -> Result<Fabric<f64>, SceneError> {
    Ok(Fabric::new(tube.core, tube.fibre, tube.fraction, -alpha)?)
}

/// The problem of one tube at fibre angle `alpha` (rad): the pressure p held at every λ, the
/// top ring's end load λ·pπR² in all.
pub fn problem(
    p: &Params,
    mesh: &Mesh<f64>,
    ply: Ply,
    alpha: f64,
) -> Result<Problem<f64>, SceneError> {
    let (tube, n) = (&p.tube, p.around);
    let axis = Vector3::new(0.0, 0.0, 1.0);
    let b = Model::builder(mesh);
    let b = match ply {
        Ply::Single => b.membrane_along("ply", "tube", fabric(tube, alpha)?, tube.thickness, axis),
        Ply::Balanced => {
            let h = 0.5 * tube.thickness;
            b.membrane_along("ply +", "tube", fabric(tube, alpha)?, h, axis)
                .membrane_along("ply -", "second ply", fabric(tube, -alpha)?, h, axis)
        }
    };
    let pressure = p.pressure;
    let end_load = pressure * PI * tube.radius * tube.radius / n as f64;
    let mut b = b
        .held(|b| b.follower_pressure("tube", pressure))
        .nodal_force("top", [0.0, 0.0, end_load])
        .fix("ring 0", &[Dof::Z]);
    for j in 0..n {
        b = b.vertical_symmetry(&format!("bottom {j}"), 2.0 * PI * j as f64 / n as f64);
    }
    Ok(b.build()?)
}

/// Ring i's mean radius, mean height and mean rotation (rad, each node's angle from its
/// reference angle, unwrapped to (−π, π]).
fn ring(
    problem: &Problem<f64>,
    u: &[f64],
    lambda: f64,
    i: usize,
    n: usize,
) -> Result<(f64, f64, f64), SceneError> {
    let x = problem.position(&format!("ring {i}"), u, lambda)?;
    let (mut r, mut z, mut phi) = (0.0, 0.0, 0.0);
    for (j, p) in x.iter().enumerate() {
        let t = 2.0 * PI * j as f64 / n as f64;
        r += p[0].hypot(p[1]);
        z += p[2];
        // the rotation: the angle of the current position seen from the reference direction
        let (c, s) = (t.cos(), t.sin());
        phi += (c * p[1] - s * p[0]).atan2(c * p[0] + s * p[1]);
    }
    let k = x.len() as f64;
    Ok((r / k, z / k, phi / k))
}

/// The mean stretch of the material line at α (towards +e_Θ) over the triangles of row `i`:
/// in each, the reference direction M = cos α e_z + sin α (e_z × n) expressed on two reference
/// edges and mapped by their current images.
fn fibre_stretch(
    mesh: &Mesh<f64>,
    x: &[f64],
    p: &Params,
    alpha: f64,
    i: usize,
) -> Result<f64, SceneError> {
    let n = p.around;
    let (mut sum, mut count) = (0.0, 0);
    for t in &mesh.triangles[2 * n * i..2 * n * (i + 1)] {
        let xr = t.map(|k| mesh.nodes[k]);
        let xc = t.map(|k| Vector3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]));
        let (a, b) = (xr[1] - xr[0], xr[2] - xr[0]);
        let normal = a.cross(&b).normalize();
        let ez = Vector3::new(0.0, 0.0, 1.0);
        let m = ez * alpha.cos() + ez.cross(&normal) * alpha.sin();
        // m = c₁a + c₂b (m lies in the plane of a and b)
        let g = nalgebra::Matrix2::new(a.dot(&a), a.dot(&b), a.dot(&b), b.dot(&b));
        let rhs = nalgebra::Vector2::new(a.dot(&m), b.dot(&m));
        let c = g
            .lu()
            .solve(&rhs)
            .ok_or_else(|| SceneError::Path("degenerate reference triangle".into()))?;
        let fm = (xc[1] - xc[0]) * c[0] + (xc[2] - xc[0]) * c[1];
        sum += fm.norm() / m.norm();
        count += 1;
    }
    Ok(sum / count as f64)
}

/// Where a solve starts: the displacement and the end-load factor λ.
#[derive(Debug, Clone)]
struct Start {
    u: Vec<f64>,
    lambda: f64,
}

/// The end-load mismatch |g| accepted: far below the faceting error (≈ 1e-3 of the strains).
const END_LOAD_TOLERANCE: f64 = 1e-11;

/// Solve one tube at one angle from `start` (predicted from the previous angles' solutions;
/// the reference at λ = 1 for the first): Newton on (u, λ) ([`bordered`]).
fn solve_angle(
    p: &Params,
    mesh: &Mesh<f64>,
    lin: &mut LinearSolver,
    ply: Ply,
    angle_deg: f64,
    start: Option<Start>,
) -> Result<(Row, Start), SceneError> {
    let alpha = angle_deg.to_radians();
    let problem = problem(p, mesh, ply, alpha)?;
    let opts = NewtonOptions {
        tolerance: 1e-11,
        max_iterations: 60,
        method: crate::solve::Method::Full,
    };
    let start = start.unwrap_or(Start {
        u: vec![0.0; problem.dofs().free.len()],
        lambda: 1.0,
    });
    let radius = p.tube.radius;
    // the middle row (the first of the two middle ones for an even count)
    let (i1, i2) = ((p.rows - 1) / 2, (p.rows - 1) / 2 + 1);
    let (u, lambda, iterations) = bordered(&problem, lin, start, [i1, i2], radius, &opts)?;
    // the middle row's rings, and the axial stretch of every row and the radius of every
    // ring against the middle row's
    let (r1, z1, phi1) = ring(&problem, &u, lambda, i1, p.around)?;
    let (r2, z2, phi2) = ring(&problem, &u, lambda, i2, p.around)?;
    let dz = p.row_length;
    let axial = (z2 - z1) / dz;
    let mut nonuniformity: f64 = 0.0;
    let mut z_prev = ring(&problem, &u, lambda, 0, p.around)?.1;
    for i in 1..=p.rows {
        let z = ring(&problem, &u, lambda, i, p.around)?.1;
        nonuniformity = nonuniformity.max(((z - z_prev) / dz - axial).abs());
        z_prev = z;
    }
    let hoop = 0.5 * (r1 + r2) / radius;
    for i in 0..=p.rows {
        let r = ring(&problem, &u, lambda, i, p.around)?.0;
        nonuniformity = nonuniformity.max((r / radius - hoop).abs());
    }
    let x = problem.positions(&u, lambda);
    let fe = Measured {
        hoop_stretch: hoop,
        axial_stretch: axial,
        twist_per_length: (phi2 - phi1) / dz,
        fibre_stretch: fibre_stretch(mesh, &x, p, alpha, i1)?,
    };
    let layup = match ply {
        Ply::Single => Layup::Single(alpha),
        Ply::Balanced => Layup::Balanced(alpha),
    };
    let closed_form = uniform_state(&p.tube, layup, p.pressure)?.into();
    let row = Row {
        ply,
        angle_deg,
        pressure: p.pressure,
        fe,
        closed_form,
        newton_iterations: iterations,
        nonuniformity,
    };
    Ok((row, Start { u, lambda }))
}

/// The mean radius r of the nodes of `rings` at (u, λ), and its derivative r′·v along each
/// change v of the unknowns in `dirs` (positions are affine in u: the change of position is
/// the displacement of v at λ = 0).
fn hoop_radius(
    problem: &Problem<f64>,
    u: &[f64],
    lambda: f64,
    rings: [usize; 2],
    dirs: &[&[f64]],
) -> Result<(f64, Vec<f64>), SceneError> {
    let mut r = 0.0;
    let mut d = vec![0.0; dirs.len()];
    let mut count = 0.0;
    for i in rings {
        let set = format!("ring {i}");
        let x = problem.position(&set, u, lambda)?;
        for (k, v) in dirs.iter().enumerate() {
            let dx = problem.displacement(&set, v, 0.0)?;
            d[k] += x
                .iter()
                .zip(&dx)
                .map(|(p, q)| (p[0] * q[0] + p[1] * q[1]) / p[0].hypot(p[1]))
                .sum::<f64>();
        }
        r += x.iter().map(|p| p[0].hypot(p[1])).sum::<f64>();
        count += x.len() as f64;
    }
    Ok((r / count, d.into_iter().map(|v| v / count).collect()))
}

/// Newton on (u, λ) for R(u, λ) = 0 and g = (r/R)² − λ = 0, r the mean radius of `rings`:
/// per iteration one factorisation of K and two solves, K a = −R and K b = q (q = −∂R/∂λ),
/// then Δλ from the linearised g, Δλ = −(g + g′·a)/(g′·b − 1), and Δu = a + Δλ b (the
/// bordering of [`crate::solve::displacement_control`], with a constraint that is not linear
/// in u). Converged when R meets Newton's test ([`NewtonOptions::tolerance`]) and
/// |g| ≤ [`END_LOAD_TOLERANCE`]. No damping or backtracking: the tube is stiff in its reference
/// state and the start is close.
fn bordered(
    problem: &Problem<f64>,
    lin: &mut LinearSolver,
    start: Start,
    rings: [usize; 2],
    radius: f64,
    opts: &NewtonOptions,
) -> Result<(Vec<f64>, f64, usize), SceneError> {
    type Error = SolveError<crate::parts::PartsError>;
    let Start { mut u, mut lambda } = start;
    let mut last_update = f64::INFINITY;
    let mut history = Vec::new();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    for it in 0..=opts.max_iterations {
        let ev = problem.evaluate(&u, lambda).map_err(Error::Model)?;
        let rnorm = norm(&ev.residual);
        history.push(rnorm);
        let (r, _) = hoop_radius(problem, &u, lambda, rings, &[])?;
        let g = (r / radius).powi(2) - lambda;
        let balanced = converged(&ev, lambda, opts.tolerance, rnorm, last_update, norm(&u));
        if balanced && g.abs() <= END_LOAD_TOLERANCE {
            return Ok((u, lambda, it));
        }
        if !(rnorm.is_finite() && g.is_finite()) || it == opts.max_iterations {
            break;
        }
        let (a, b) = {
            let f = lin.factor_tangent(&ev).map_err(Error::Linear)?;
            let minus_r: Vec<f64> = ev.residual.iter().map(|x| -x).collect();
            let a = f.solve(&minus_r).map_err(Error::Linear)?;
            let b = f.solve(&ev.load).map_err(Error::Linear)?;
            (a, b)
        };
        // g′·v = (2r/R²) r′·v
        let (_, d) = hoop_radius(problem, &u, lambda, rings, &[&a, &b])?;
        let k = 2.0 * r / (radius * radius);
        let dl = -(g + k * d[0]) / (k * d[1] - 1.0);
        let du: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a + dl * b).collect();
        for (ui, d) in u.iter_mut().zip(&du) {
            *ui += d;
        }
        last_update = norm(&du);
        lambda += dl;
    }
    Err(Error::Diverged {
        iteration: history.len() - 1,
        lambda,
        history,
    }
    .into())
}

/// One tube over all the angles, each solve starting from the previous angles' solutions.
pub fn sweep_ply(p: &Params, mesh: &Mesh<f64>, ply: Ply) -> Result<Vec<Row>, SceneError> {
    let mut rows = Vec::with_capacity(p.angles_deg.len());
    // one solver for the sweep: every angle's tangent has the same pattern
    let mut lin = LinearSolver::new();
    let mut done: Vec<(f64, Start)> = Vec::new();
    for &a in &p.angles_deg {
        let start = predict(&done, a);
        let (row, next) = solve_angle(p, mesh, &mut lin, ply, a, start)?;
        rows.push(row);
        done.push((a, next));
    }
    Ok(rows)
}

/// The start at angle `a`: the line through the last two solutions (u and λ) extrapolated to
/// `a` (the last solution after the first angle; none before it). Against the last solution
/// alone it saves about one iteration in six.
fn predict(done: &[(f64, Start)], a: f64) -> Option<Start> {
    match done {
        [] => None,
        [(_, s)] => Some(s.clone()),
        [.., (a0, s0), (a1, s1)] => {
            let t = (a - a1) / (a1 - a0);
            let line = |x0: f64, x1: f64| x1 + t * (x1 - x0);
            Some(Start {
                u: s0
                    .u
                    .iter()
                    .zip(&s1.u)
                    .map(|(&x0, &x1)| line(x0, x1))
                    .collect(),
                lambda: line(s0.lambda, s1.lambda),
            })
        }
    }
}

/// Both tubes over the sweep, the two sweeps at the same time (independent solves: the
/// results do not depend on it).
pub fn run(p: &Params) -> Result<Sweep, SceneError> {
    let mesh = mesh(p)?;
    let (single, balanced) = rayon::join(
        || sweep_ply(p, &mesh, Ply::Single),
        || sweep_ply(p, &mesh, Ply::Balanced),
    );
    Ok(Sweep {
        single: single?,
        balanced: balanced?,
    })
}

/// Where the FE axial strain λ_z − 1 of a sweep changes sign: every pair of neighbouring
/// samples that brackets a sign change, as (angle_lo, angle_hi, crossing by linear
/// interpolation), degrees. The balanced tube has two: just above 0° (the core's Poisson
/// contraction against the almost inextensible axial fibres) and near the netting angle.
pub fn fe_crossings(rows: &[Row]) -> Vec<(f64, f64, f64)> {
    rows.windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0].fe.axial_stretch - 1.0, w[1].fe.axial_stretch - 1.0);
            (a * b <= 0.0 && a != b).then(|| {
                let t = a / (a - b);
                let x = w[0].angle_deg + t * (w[1].angle_deg - w[0].angle_deg);
                (w[0].angle_deg, w[1].angle_deg, x)
            })
        })
        .collect()
}

/// The crossing of [`fe_crossings`] nearest the netting angle arctan √2.
pub fn fe_crossing(rows: &[Row]) -> Option<(f64, f64, f64)> {
    let netting = netting_angle_deg();
    fe_crossings(rows)
        .into_iter()
        .min_by(|a, b| (a.2 - netting).abs().total_cmp(&(b.2 - netting).abs()))
}
