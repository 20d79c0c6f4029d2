//! Snap-through of a clamped spherical cap under follower (hydrostatic) external pressure from
//! the finite-rotation axisymmetric shell equations (Reissner type, extensible, with transverse
//! shear), solved as a two-point boundary-value problem in the meridian arc length by shooting,
//! with continuation in the apex deflection through the snap.
//!
//! Nothing here uses the finite-element machinery of the crate (no element, assembler or path
//! solver): the equations are written from a one-dimensional energy density, integrated by a
//! fixed-step Runge–Kutta scheme, and the two edge conditions are met by Newton's method.
//!
//! # Assumptions
//!
//! * shell of revolution, axisymmetric deformation, reference mid-surface a sphere of radius R,
//!   thickness h, meridian arc length s ∈ [0, L], L = Rα, from the apex (φ₀ = s/R, r₀ = R sin φ₀,
//!   z₀ = R cos φ₀);
//! * **finite rotations, finite displacements**: mid-surface point (r(s), z(s)), director angle
//!   φ(s); plane sections stay plane and the director keeps its length (Reissner–Mindlin);
//!   transverse shear γ is a free strain (shear factor κ);
//! * material: St Venant–Kirchhoff in plane stress (S_tt = 0), S = C E with the Green–Lagrange
//!   strain E, C = E/(1−ν²)[[1, ν], [ν, 1]] ⊕ κG — the law of Larsen & Popov's Eq. 7, the law the
//!   crate's shell element uses;
//! * pressure p on the deformed mid-surface, normal to it (follower), positive inward.
//!
//! # Strains and the two energy densities
//!
//! Director frame t = (cos φ, −sin φ), d = (sin φ, cos φ) in the (r, z) plane; x′ = (r′, z′):
//! 1 + ε = x′·t (stretch along the director frame), γ = x′·d (shear). Two models:
//!
//! * [`ShellModel::Degenerate`] ("solid-shell"): the 3-D strain at distance ζ from the mid-surface,
//!   x(s, ζ) = x(s) + ζ d, X(s, ζ) = X(s) + ζ n₀, μ = 1 + ζ/R:
//!
//!   E_ss = [(1 + ε + ζφ′)² + γ²]/(2μ²) − ½,  2E_sζ = γ/μ,
//!   E_θθ = ½[(r + ζ sin φ)²/(r₀ + ζ sin φ₀)² − 1],
//!
//!   energy per radian and unit reference arc length 𝓛 = ∫ W(E) (r₀ + ζ sin φ₀) μ dζ over
//!   |ζ| ≤ h/2 by Gauss–Legendre. This is exactly the continuum the degenerate element
//!   discretises (no thin-shell approximation at all), so it measures the FE's discretisation.
//! * [`ShellModel::Thin`] (classical thin shell, Reissner 1950/1972 with Green membrane strains):
//!   𝓛 = r₀ { ½h[C(E_ss² + 2νE_ssE_θθ + E_θθ²) + κGγ²] + ½D(κ_s² + 2νκ_sκ_θ + κ_θ²) },
//!   E_ss = ½[(1+ε)² + γ² − 1], E_θθ = ½[(r/r₀)² − 1], κ_s = φ′ − 1/R,
//!   κ_θ = (sin φ − sin φ₀)/r₀, D = Eh³/(12(1−ν²)). It is the h/R → 0 limit of the first: the
//!   two differ by relative O(h/R) terms (the metric factors μ and r₀ + ζ sin φ₀ and the
//!   coupling of ε with the bending strains, each O(ε_m) = O(h/R) at the limit load since the
//!   membrane strain there is ε_m ≈ pR/(2Eh) ∼ q h/R).
//!
//! # Equations (canonical form)
//!
//! With the generalised coordinates q = (r, z, φ) and 𝓛(s, q, q′) (𝓛 does not depend on z), the
//! stationarity of ∫𝓛 ds under the virtual work of the pressure, whose force per radian and
//! unit reference length is f = −p r (−z′, r′) (the current area vector r(−z′, r′) ds),
//! gives, with the momenta P = ∂𝓛/∂q′ = (F_r, F_z, M) (the horizontal and vertical forces and
//! the meridional moment per radian across the parallel circle s):
//!
//!   q′ from P = ∂𝓛/∂q′(s, q, q′)   (3 × 3 Newton, Hessian by forward AD),
//!   F_r′ = ∂𝓛/∂r − p r z′,  F_z′ = p r r′,  M′ = ∂𝓛/∂φ.
//!
//! (F_z = p r²/2 is the vertical equilibrium of the cap 0..s, checked in the tests.)
//!
//! # Boundary conditions and shooting
//!
//! Apex (s = 0, a regular singular point): r = φ = 0, F_r = F_z = M = 0; the regular solutions
//! have q′(0) = (a, 0, b): an equibiaxial stretch a and curvature b, the two shooting
//! parameters. Integration starts at s₀ = 10⁻⁸L with the leading terms q = (as₀, 0, bs₀),
//! P = ∂𝓛/∂q′ (the neglected terms are O(s₀²) relative; the singular solutions of the apex
//! decay like 1/s, so the forward integration is stable). Clamped edge: r(L) = r₀(L),
//! φ(L) = α, and z(L) = z₀(L), which fixes the apex deflection
//! w = R(1 − cos α) + z(L) − z(s₀) (positive inward). For a prescribed w the unknowns (a, b, p)
//! solve the three conditions by Newton with a finite-difference Jacobian (relative steps 10⁻⁷).
//!
//! # Discretisation and convergence
//!
//! Classical RK4 on a mesh graded toward the apex, s = L(t + t²)/2 with t uniform, N steps.
//! Measured on the PMMA cap (degenerate model; `pmma_reference_converged` in tests/shell.rs):
//!
//! | N   | n_ζ | upper p, psi (w, in) | lower p, psi (w, in) |
//! |-----|-----|----------------------|----------------------|
//! | 50  | 4   | 1923.50164 (2.2918)  | 1433.51557 (7.1052)  |
//! | 100 | 6   | 1923.50093           | 1433.51349           |
//! | 200 | 6   | 1923.50089           | 1433.51337           |
//! | 400 | 6   | 1923.500888          | 1433.513361          |
//! | 400 | 8   | 1923.500888          | 1433.513361          |
//!
//! (differences to N = 400 fall by ≈ 16 per halving: fourth order; 6 and 8 thickness points
//! agree to 1e-10.)
//!
//! # Results and checks
//!
//! * Shallow limit (`reissner_cap_shallow_limit`), clamped, ν = 0.3, q = p/p_cl against the
//!   shallow-shell spectral solution [`crate::exact::shallow_cap`]: λ = 4: 0.563851 (thin,
//!   R/h = 400), 0.563757 (thin, R/h = 1600), 0.562947 (degenerate, R/h = 400) vs 0.563725;
//!   λ = 5: 0.616466, 0.616108, 0.615979 vs 0.615988. The thin-shell differences (2.2e-4,
//!   7.8e-4 at R/h = 400) fall by 3.96 and 3.97 when α halves: they are the O(α²) terms
//!   shallow-shell theory neglects.
//! * Thin shell vs degenerate continuum at the PMMA λ = 4.02 (`thin_shell_difference_shrinks_
//!   with_h_over_r`): the thin-shell limit pressures are higher by 4.50 % / 6.96 % (upper /
//!   lower) at h/R = 0.0792 (PMMA), 2.37 % / 3.29 % at 0.0396, 1.22 % / 1.60 % at 0.0198:
//!   O(h/R) (the membrane strain at the limit load is itself O(h/R), so the strain–curvature
//!   couplings and the metric factors μ, r₀ + ζ sin φ₀ enter at first order, not O(h/R)²).
//!   PMMA, thin: 2010.1 / 1533.3 psi.
//!
//! The path is traced in w (the apex deflection grows monotonically through the snap of the
//! caps used here, λ ≤ 5.5), and each extremum of p(w) is located by successive parabolic
//! interpolation through three solved points (p is stationary there, so the error in p is
//! quadratic in that of w).
use crate::quadrature::gauss_legendre_f64;
use nalgebra::{Matrix3, SVector, Vector3};
use num_dual::{Dual2SVec64, DualNum};

/// Geometry and material of a spherical cap (consistent units, e.g. in and psi).
#[derive(Debug, Clone, Copy)]
pub struct SphericalCap {
    /// Sphere radius R.
    pub radius: f64,
    /// Thickness h.
    pub thickness: f64,
    /// Half opening angle α, radians.
    pub alpha: f64,
    /// Young's modulus E.
    pub young: f64,
    /// Poisson's ratio ν.
    pub nu: f64,
    /// Transverse shear factor κ (5/6: the crate's `LinearElastic::new`).
    pub shear_factor: f64,
}

impl SphericalCap {
    /// The classical buckling pressure of the complete sphere p_cl = 2Eh²/(R²√(3(1−ν²))).
    pub fn p_classical(&self) -> f64 {
        2.0 * self.young * self.thickness.powi(2)
            / (self.radius.powi(2) * (3.0 * (1.0 - self.nu * self.nu)).sqrt())
    }
    /// λ = [12(1−ν²)]^{1/4} α √(R/h).
    pub fn lambda(&self) -> f64 {
        (12.0 * (1.0 - self.nu * self.nu)).powf(0.25)
            * self.alpha
            * (self.radius / self.thickness).sqrt()
    }
}

/// Which energy density (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShellModel {
    /// Exact thickness integration of the plane-stress St Venant–Kirchhoff solid with Reissner–
    /// Mindlin kinematics (n Gauss points through the thickness).
    Degenerate {
        /// Gauss points through the thickness (1..=8).
        n_zeta: usize,
    },
    /// Classical thin shell: Green membrane strains, linear bending, transverse shear.
    Thin,
}

/// Options of the solver.
#[derive(Debug, Clone, Copy)]
pub struct ReissnerOptions {
    /// Energy density.
    pub model: ShellModel,
    /// RK4 steps along the meridian.
    pub steps: usize,
}

/// A point of the equilibrium path: apex deflection w (inward) and pressure p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Apex deflection, positive inward.
    pub w: f64,
    /// External pressure.
    pub p: f64,
}

/// Limit points of the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapWindow {
    /// First maximum of p(w) (upper limit pressure).
    pub upper: PathPoint,
    /// Following minimum of p(w) (lower limit pressure), if reached before `w_max`.
    pub lower: Option<PathPoint>,
}

/// Failures of the solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReissnerError {
    /// Invalid geometry, material or options.
    #[error("invalid input: {0}")]
    InvalidInput(&'static str),
    /// Newton did not converge at a prescribed apex deflection.
    #[error("no convergence at w = {w}")]
    NotConverged {
        /// Apex deflection.
        w: f64,
    },
    /// The path has no maximum of p(w) below the end of the trace.
    #[error("no limit point below w = {w_max}")]
    NoLimit {
        /// End of the trace.
        w_max: f64,
    },
}

type D5 = Dual2SVec64<5>;

/// The shooting problem of one cap.
pub struct ReissnerCap {
    cap: SphericalCap,
    opts: ReissnerOptions,
    gauss: Vec<(f64, f64)>,
    /// Mesh nodes in s.
    mesh: Vec<f64>,
}

/// State y = (r, z, φ, F_r, F_z, M).
type State = [f64; 6];

impl ReissnerCap {
    /// Set up; checks the inputs.
    pub fn new(cap: SphericalCap, opts: ReissnerOptions) -> Result<Self, ReissnerError> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(cap.radius) && ok(cap.thickness) && ok(cap.young) && ok(cap.shear_factor)) {
            return Err(ReissnerError::InvalidInput("R, h, E, κ must be positive"));
        }
        if !(ok(cap.alpha) && cap.alpha < std::f64::consts::FRAC_PI_2) {
            return Err(ReissnerError::InvalidInput("0 < α < π/2"));
        }
        if !(cap.nu > -1.0 && cap.nu < 0.5) || cap.thickness >= cap.radius {
            return Err(ReissnerError::InvalidInput("−1 < ν < ½, h < R"));
        }
        if opts.steps < 8 {
            return Err(ReissnerError::InvalidInput("at least 8 steps"));
        }
        let gauss = match opts.model {
            ShellModel::Degenerate { n_zeta } if (1..=8).contains(&n_zeta) => {
                gauss_legendre_f64(n_zeta)
                    .map_err(|_| ReissnerError::InvalidInput("1..=8 Gauss points"))?
            }
            ShellModel::Degenerate { .. } => {
                return Err(ReissnerError::InvalidInput("1..=8 Gauss points"))
            }
            ShellModel::Thin => Vec::new(),
        };
        let l = cap.radius * cap.alpha;
        let mesh = (0..=opts.steps)
            .map(|k| {
                let t = k as f64 / opts.steps as f64;
                l * (t + t * t) / 2.0
            })
            .collect();
        Ok(Self {
            cap,
            opts,
            gauss,
            mesh,
        })
    }

    /// 𝓛(s; r, φ, r′, z′, φ′), energy per radian and unit reference arc length.
    fn lagrangian<T: DualNum<Primitive = f64> + Copy>(&self, s: f64, v: &SVector<T, 5>) -> T {
        let c = &self.cap;
        let (rr, h, nu) = (c.radius, c.thickness, c.nu);
        let cm = c.young / (1.0 - nu * nu);
        let kg = c.shear_factor * c.young / (2.0 * (1.0 + nu));
        let (phi0, r0) = (s / rr, rr * (s / rr).sin());
        let (r, phi, rp, zp, phip) = (v[0], v[1], v[2], v[3], v[4]);
        let (sn, cs) = (phi.sin(), phi.cos());
        let a = rp * cs - zp * sn; // 1 + ε
        let gam = rp * sn + zp * cs;
        let w = |ess: T, ett: T, g2: T| {
            (ess * ess + ess * ett * (2.0 * nu) + ett * ett) * (0.5 * cm) + g2 * g2 * (0.5 * kg)
        };
        match self.opts.model {
            ShellModel::Degenerate { .. } => {
                let mut acc = T::from(0.0);
                for &(x, wt) in &self.gauss {
                    let zeta = 0.5 * h * x;
                    let mu = 1.0 + zeta / rr;
                    let b = a + phip * zeta;
                    let ess = (b * b + gam * gam) * (0.5 / (mu * mu)) - 0.5;
                    let g2 = gam * (1.0 / mu);
                    let rref = r0 + zeta * phi0.sin();
                    let rc = (r + sn * zeta) * (1.0 / rref);
                    let ett = (rc * rc - 1.0) * 0.5;
                    acc += w(ess, ett, g2) * (wt * 0.5 * h * rref * mu);
                }
                acc
            }
            ShellModel::Thin => {
                let ess = (a * a + gam * gam - 1.0) * 0.5;
                let rc = r * (1.0 / r0);
                let ett = (rc * rc - 1.0) * 0.5;
                let ks = phip - 1.0 / rr;
                let kt = (sn - phi0.sin()) * (1.0 / r0);
                let d = c.young * h.powi(3) / (12.0 * (1.0 - nu * nu));
                (w(ess, ett, gam) * h + (ks * ks + ks * kt * (2.0 * nu) + kt * kt) * (0.5 * d)) * r0
            }
        }
    }

    /// Gradient and Hessian of 𝓛 in v = (r, φ, r′, z′, φ′).
    fn derivatives(
        &self,
        s: f64,
        v: &SVector<f64, 5>,
    ) -> (SVector<f64, 5>, nalgebra::SMatrix<f64, 5, 5>) {
        let (_, g, h) = num_dual::hessian(|x: SVector<D5, 5>| self.lagrangian(s, &x), v);
        (g, h)
    }

    /// Right-hand side; `qp` is the warm start and result of the inversion P → q′.
    fn rhs(&self, s: f64, y: &State, qp: &mut Vector3<f64>, p: f64) -> State {
        let target = Vector3::new(y[3], y[4], y[5]);
        // ∂𝓛/∂(r, φ) at the current iterate, corrected to first order for the last Newton step
        let mut gq = [0.0; 2];
        for _ in 0..30 {
            let v = SVector::<f64, 5>::from([y[0], y[2], qp[0], qp[1], qp[2]]);
            let (g, h) = self.derivatives(s, &v);
            let res = Vector3::new(g[2], g[3], g[4]) - target;
            let k: Matrix3<f64> = h.fixed_view::<3, 3>(2, 2).into_owned();
            let d = match k.lu().solve(&res) {
                Some(d) => d,
                None => break,
            };
            *qp -= d;
            for (i, gi) in gq.iter_mut().enumerate() {
                *gi = g[i] - (h[(i, 2)] * d[0] + h[(i, 3)] * d[1] + h[(i, 4)] * d[2]);
            }
            if d.norm() < 1e-10 * (1.0 + qp.norm()) {
                break;
            }
        }
        let r = y[0];
        [
            qp[0],
            qp[1],
            qp[2],
            gq[0] - p * r * qp[1],
            p * r * qp[0],
            gq[1],
        ]
    }

    /// Integrate from the apex with shooting parameters (a, b) at pressure p; returns the edge
    /// state and the apex deflection.
    fn shoot(&self, a: f64, b: f64, p: f64) -> (State, f64) {
        let s0 = self.mesh[self.mesh.len() - 1] * 1e-8;
        let v = SVector::<f64, 5>::from([a * s0, b * s0, a, 0.0, b]);
        let (g, _) = self.derivatives(s0, &v);
        let mut y: State = [a * s0, 0.0, b * s0, g[2], g[3], g[4]];
        let mut qp = Vector3::new(a, 0.0, b);
        let mut s = s0;
        let add =
            |y: &State, k: &State, f: f64| -> State { std::array::from_fn(|i| y[i] + f * k[i]) };
        for &s1 in &self.mesh[1..] {
            let h = s1 - s;
            let k1 = self.rhs(s, &y, &mut qp, p);
            let mut q2 = qp;
            let k2 = self.rhs(s + h / 2.0, &add(&y, &k1, h / 2.0), &mut q2, p);
            let k3 = self.rhs(s + h / 2.0, &add(&y, &k2, h / 2.0), &mut q2, p);
            let k4 = self.rhs(s1, &add(&y, &k3, h), &mut q2, p);
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            qp = q2;
            s = s1;
        }
        let c = &self.cap;
        let w = c.radius * (1.0 - c.alpha.cos()) + y[1];
        (y, w)
    }

    /// Residual of the edge conditions and the deflection condition, in scaled unknowns
    /// x = (a, bR, p/p_cl).
    fn residual(&self, x: &Vector3<f64>, w_target: f64) -> (Vector3<f64>, State) {
        let c = &self.cap;
        let (y, w) = self.shoot(x[0], x[1] / c.radius, x[2] * c.p_classical());
        let r0 = c.radius * c.alpha.sin();
        (
            Vector3::new(
                y[0] / r0 - 1.0,
                y[2] - c.alpha,
                (w - w_target) / c.thickness,
            ),
            y,
        )
    }

    /// Solve at a prescribed apex deflection from the guess x = (a, bR, p/p_cl).
    fn solve_at(
        &self,
        w: f64,
        guess: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, State), ReissnerError> {
        // Newton with a finite-difference Jacobian at the start, Broyden updates after
        let mut x = *guess;
        let (mut f, mut y) = self.residual(&x, w);
        let mut jac = Matrix3::zeros();
        for j in 0..3 {
            let mut xe = x;
            let e = 1e-7 * (1.0 + x[j].abs());
            xe[j] += e;
            let fe = self.residual(&xe, w).0;
            jac.set_column(j, &((fe - f) / e));
        }
        for _ in 0..30 {
            if f.norm() < 1e-11 {
                return Ok((x, y));
            }
            let d = jac
                .lu()
                .solve(&f)
                .ok_or(ReissnerError::NotConverged { w })?;
            x -= d;
            if !x.iter().all(|v| v.is_finite()) {
                return Err(ReissnerError::NotConverged { w });
            }
            let (fn_, yn) = self.residual(&x, w);
            // good Broyden: J += (Δf − J Δx) Δxᵀ / |Δx|², Δx = −d
            let df = fn_ - f;
            let dx = -d;
            jac += (df - jac * dx) * dx.transpose() / dx.norm_squared();
            f = fn_;
            y = yn;
        }
        if f.norm() < 1e-9 {
            Ok((x, y))
        } else {
            Err(ReissnerError::NotConverged { w })
        }
    }

    /// The shooting unknowns at `n` equal steps of the apex deflection w up to `w_max`, each
    /// solve started from the extrapolation of the previous ones (continuation in w).
    fn trace(&self, w_max: f64, n: usize) -> Result<Vec<(f64, Vector3<f64>)>, ReissnerError> {
        let mut xs: Vec<(f64, Vector3<f64>)> = vec![(0.0, Vector3::new(1.0, 1.0, 0.0))];
        for k in 1..=n {
            let w = w_max * k as f64 / n as f64;
            let guess = predict(&xs, w);
            let (x, _) = self.solve_at(w, &guess)?;
            xs.push((w, x));
        }
        Ok(xs)
    }

    /// The equilibrium path p(w) at `n` equal steps of w up to `w_max`.
    pub fn path(&self, w_max: f64, n: usize) -> Result<Vec<PathPoint>, ReissnerError> {
        let pcl = self.cap.p_classical();
        Ok(self
            .trace(w_max, n)?
            .iter()
            .map(|(w, x)| PathPoint {
                w: *w,
                p: x[2] * pcl,
            })
            .collect())
    }

    /// Upper (first maximum) and lower (following minimum) limit pressures, from a trace of `n`
    /// steps up to `w_max` refined by parabolic interpolation.
    pub fn window(&self, w_max: f64, n: usize) -> Result<CapWindow, ReissnerError> {
        let pcl = self.cap.p_classical();
        let xs = self.trace(w_max, n)?;
        let q: Vec<f64> = xs.iter().map(|(_, x)| x[2]).collect();
        let imax = (1..q.len() - 1)
            .find(|&i| q[i] >= q[i - 1] && q[i] >= q[i + 1])
            .ok_or(ReissnerError::NoLimit { w_max })?;
        let upper = self.refine(&xs[imax - 1..=imax + 1])?;
        let lower = (imax + 1..q.len() - 1)
            .find(|&i| q[i] <= q[i - 1] && q[i] <= q[i + 1])
            .map(|i| self.refine(&xs[i - 1..=i + 1]))
            .transpose()?;
        let pp = |(w, q): (f64, f64)| PathPoint { w, p: q * pcl };
        Ok(CapWindow {
            upper: pp(upper),
            lower: lower.map(pp),
        })
    }

    /// Successive parabolic interpolation for the extremum of q(w) from three bracketing points.
    fn refine(&self, three: &[(f64, Vector3<f64>)]) -> Result<(f64, f64), ReissnerError> {
        let mut pts: Vec<(f64, Vector3<f64>)> = three.to_vec();
        let mut best = pts[1];
        for _ in 0..8 {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (w0, w1, w2) = (pts[0].0, pts[1].0, pts[2].0);
            let (f0, f1, f2) = (pts[0].1[2], pts[1].1[2], pts[2].1[2]);
            let num = (w1 - w0).powi(2) * (f1 - f2) - (w1 - w2).powi(2) * (f1 - f0);
            let den = (w1 - w0) * (f1 - f2) - (w1 - w2) * (f1 - f0);
            if den == 0.0 {
                break;
            }
            let wn = w1 - 0.5 * num / den;
            let guess = pts[1].1 + (pts[2].1 - pts[0].1) * ((wn - w1) / (w2 - w0));
            let (x, _) = self.solve_at(wn, &guess)?;
            let done = (wn - best.0).abs() < 1e-5 * self.cap.thickness;
            best = (wn, x);
            // keep the three points closest to the new estimate
            pts.push((wn, x));
            pts.sort_by(|a, b| (a.0 - wn).abs().total_cmp(&(b.0 - wn).abs()));
            pts.truncate(3);
            if done {
                break;
            }
        }
        Ok((best.0, best.1[2]))
    }

    /// Edge state (r, z, φ, F_r, F_z, M) at a prescribed deflection, with p (for the checks).
    pub fn edge_state(&self, w: f64, w_steps: usize) -> Result<(f64, State), ReissnerError> {
        let mut xs: Vec<(f64, Vector3<f64>)> = vec![(0.0, Vector3::new(1.0, 1.0, 0.0))];
        let mut y = [0.0; 6];
        for k in 1..=w_steps {
            let wk = w * k as f64 / w_steps as f64;
            let (x, yk) = self.solve_at(wk, &predict(&xs, wk))?;
            xs.push((wk, x));
            y = yk;
        }
        Ok((xs[w_steps].1[2] * self.cap.p_classical(), y))
    }
}

/// Quadratic extrapolation of the last three solutions (linear, constant with fewer).
fn predict(xs: &[(f64, Vector3<f64>)], w: f64) -> Vector3<f64> {
    let n = xs.len();
    match n {
        0 => Vector3::new(1.0, 1.0, 0.0),
        1 => xs[0].1,
        2 => {
            let ((w0, x0), (w1, x1)) = (xs[0], xs[1]);
            x1 + (x1 - x0) * ((w - w1) / (w1 - w0))
        }
        _ => {
            let ((w0, x0), (w1, x1), (w2, x2)) = (xs[n - 3], xs[n - 2], xs[n - 1]);
            let l0 = (w - w1) * (w - w2) / ((w0 - w1) * (w0 - w2));
            let l1 = (w - w0) * (w - w2) / ((w1 - w0) * (w1 - w2));
            let l2 = (w - w0) * (w - w1) / ((w2 - w0) * (w2 - w1));
            x0 * l0 + x1 * l1 + x2 * l2
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::shallow_cap::{cap_limit_load, CapEdge, CapOptions};

    fn pmma() -> SphericalCap {
        SphericalCap {
            radius: 31.57,
            thickness: 2.5,
            alpha: 36f64.to_radians(),
            young: 4.5e5,
            nu: 0.35,
            shear_factor: 5.0 / 6.0,
        }
    }

    /// The vertical equilibrium of the whole cap, F_z(L) = p r(L)²/2, is not imposed anywhere:
    /// it comes out of the integration of F_z′ = p r r′ (to the RK error).
    #[test]
    fn reissner_cap_vertical_equilibrium() {
        let opts = ReissnerOptions {
            model: ShellModel::Degenerate { n_zeta: 4 },
            steps: 60,
        };
        let s = ReissnerCap::new(pmma(), opts).unwrap();
        let (p, y) = s.edge_state(2.0, 4).unwrap();
        let r = y[0];
        assert!(
            (y[4] - p * r * r / 2.0).abs() < 1e-6 * p * r * r,
            "{} {}",
            y[4],
            p * r * r / 2.0
        );
        // clamped edge met
        assert!((y[2] - pmma().alpha).abs() < 1e-9);
    }

    /// Shallow limit: at λ = 4 and 5 the limit load q = p/p_cl of the finite-rotation equations
    /// (thin and degenerate) agrees with the shallow-shell spectral solution to within α² (the
    /// relative order of the terms shallow-shell theory neglects), and the difference shrinks
    /// as the cap gets shallower at fixed λ (R/h = 400 → 1600 halves α).
    #[test]
    fn reissner_cap_shallow_limit() {
        for lam in [4.0, 5.0] {
            let exact = cap_limit_load(lam, &CapOptions::new(CapEdge::Clamped))
                .unwrap()
                .q_limit;
            let mut diffs = Vec::new();
            for (rh, model) in [
                (400.0, ShellModel::Thin),
                (1600.0, ShellModel::Thin),
                (400.0, ShellModel::Degenerate { n_zeta: 3 }),
            ] {
                let nu = 0.3;
                let alpha = lam / ((12.0f64 * (1.0 - nu * nu)).powf(0.25) * f64::sqrt(rh));
                let cap = SphericalCap {
                    radius: rh,
                    thickness: 1.0,
                    alpha,
                    young: 1e6,
                    nu,
                    shear_factor: 5.0 / 6.0,
                };
                let s = ReissnerCap::new(cap, ReissnerOptions { model, steps: 80 }).unwrap();
                let q = s.window(1.6, 8).unwrap().upper.p / cap.p_classical();
                let d = (q - exact) / exact;
                eprintln!("λ = {lam}, R/h = {rh}, {model:?}: q = {q:.6}, shallow {exact:.6}, rel {d:.2e}, α² = {:.2e}", alpha * alpha);
                assert!(
                    d.abs() < alpha * alpha,
                    "λ = {lam}, R/h = {rh}: {q} vs {exact}"
                );
                diffs.push(d.abs());
            }
            assert!(diffs[1] < diffs[0], "{diffs:?}");
        }
    }
}
