//! Axisymmetric snap-through of a shallow spherical cap under uniform external pressure
//! (nonlinear shallow-shell theory, spectral collocation + pseudo-arclength continuation).
//!
//! Nothing here uses the finite-element machinery of the crate.
//!
//! # Assumptions
//!
//! * thin, **shallow** cap of a sphere of radius R, thickness h, base radius a, half opening
//!   angle α ≈ a/R (α ≪ 1): the mid-surface is the paraboloid z₀(r) = H − r²/(2R), slopes
//!   are small, r is used as the meridian coordinate and the load acts vertically;
//! * **moderate rotations** (Marguerre / von Kármán): in-plane strains keep the quadratic
//!   term of the rotation only, bending strains are linear in the normal displacement;
//! * linear elastic, isotropic, homogeneous (E, ν), Kirchhoff–Love, axisymmetric deformation.
//!
//! # Derivation
//!
//! Let u(r) be the radial and ζ(r) the upward normal (vertical) displacement, β = ζ′ the
//! additional rotation. Strains and curvature changes
//!
//! ε_r = u′ + z₀′β + β²/2,  ε_θ = u/r,  κ_r = β′,  κ_θ = β/r,
//!
//! resultants N_r = Eh(ε_r + νε_θ)/(1−ν²), N_θ likewise, M_r = D(κ_r + νκ_θ),
//! M_θ = D(κ_θ + νκ_r), D = Eh³/(12(1−ν²)). The pressure p (external, downwards) has potential
//! +∫pζ dA, so the total potential is Π = ∫[N·ε/2 + M·κ/2] 2πr dr + ∫pζ 2πr dr.
//!
//! * δu: (rN_r)′ − N_θ = 0, satisfied identically by a stress function, rN_r = ψ, N_θ = ψ′.
//! * δζ: d/dr[(rM_r)′ − M_θ − rN_r(z₀′ + β)] + pr = 0. Integrating once from the apex
//!   (the bracket vanishes at r = 0 by regularity; physically this is the vertical force
//!   balance of the cap 0..r) and using (rM_r)′ − M_θ = Dr(β″ + β′/r − β/r²) = Dr·𝓛β:
//!
//!   D𝓛β = (ψ/r)(β − r/R) − pr/2.                                                   (1)
//!
//! * compatibility: (rε_θ)′ − ε_r = −z₀′β − β²/2 = rβ/R − β²/2, and with
//!   ε_r = (ψ/r − νψ′)/(Eh), ε_θ = (ψ′ − νψ/r)/(Eh) the left side is r𝓛ψ/(Eh):
//!
//!   𝓛ψ = Eh(β/R − β²/(2r)).                                                           (2)
//!
//! (Check: D = 0, β = 0 gives the membrane sphere ψ/r = N_r = −pR/2.)
//!
//! **Scaling.** ℓ⁴ = DR²/(Eh), i.e. ℓ = √(Rh)/[12(1−ν²)]^{1/4}, x = r/ℓ, so the edge is at
//! x = a/ℓ = [12(1−ν²)]^{1/4} α √(R/h) = λ. With β = (ℓ/R)·b(x), ψ = (D/ℓ)·f(x) and
//! q = p/p_cl, p_cl = 2Eh²/(R²√(3(1−ν²))) (one checks pℓ²R/(2D) = 2q):
//!
//!   𝓛b = b″ + b′/x − b/x² = (f/x)(b − x) − 2qx,
//!   𝓛f = f″ + f′/x − f/x² = b − b²/(2x),          0 < x < λ.
//!
//! Boundary conditions: apex regularity b(0) = f(0) = 0 (b and f are odd in x). Edge:
//!
//! * radial displacement u = rε_θ = (rψ′ − νψ)/(Eh) = 0:  λf′(λ) − νf(λ) = 0 (both edges);
//! * clamped: β = 0:  b(λ) = 0;
//! * hinged (simply supported, immovable): M_r = 0:  b′(λ) + νb(λ)/λ = 0.
//!
//! Apex deflection (downwards, edge fixed vertically): w₀ = −ζ(0) = ∫₀ᵃβ dr, so
//! w₀/h = ∫₀^λ b dx / √(12(1−ν²)); the rise is H/h = λ²/(2√(12(1−ν²))).
//!
//! **ν** does not appear in the field equations once λ and q are used; it enters only
//! through the edge conditions (the in-plane condition u = 0 for both edges, the moment
//! condition for the hinged edge) and the factor √(12(1−ν²)) converting ∫b into w₀/h. The
//! statement "ν enters only through λ and the normalisation" is therefore *not* true for the
//! immovable edge, and the effect is not small: the membrane state f = −2qx violates u = 0 by
//! a hoop strain ∝ (1 − ν), which sets the strength of the edge disturbance that triggers the
//! snap. Clamped, q_limit(ν = 0 / 0.3 / 0.5) = 0.501 / 0.564 / 0.636 at λ = 4 and
//! 0.985 / 1.109 / 1.212 at λ = 8 (test `exact_cap_nu_dependence`). All tabulated values are
//! for ν = 0.3, the value used in the literature compared against.
//!
//! # Results (ν = 0.3, N = 40; |q(40) − q(80)| < 1e-14)
//!
//! | λ   | clamped q_lim | w₀/h  | hinged q_lim | w₀/h  |
//! |-----|---------------|-------|--------------|-------|
//! | 3.5 | 0.599093      | 1.130 | 0.535449     | 0.878 |
//! | 4.0 | 0.563725      | 1.029 | 0.662803     | 0.689 |
//! | 4.5 | 0.572742      | 0.957 | 0.687810     | 0.359 |
//! | 5.0 | 0.615988      | 0.871 | 0.705622     | 0.203 |
//! | 5.5 | 0.744913      | 0.781 | 0.724021     | 0.118 |
//! | 6.0 | 0.972006      | 0.509 | 0.742753     | 0.089 |
//! | 6.5 | 1.012226      | 0.347 | 0.760613     | 0.113 |
//! | 7.0 | 1.046209      | 0.265 | 0.776535     | 0.193 |
//! | 7.5 | 1.078060      | 0.253 | 0.789644     | 0.353 |
//! | 8.0 | 1.108751      | 0.344 | 0.789884     | 0.656 |
//!
//! No limit point (monotone path) below λ = 3.3318 (clamped) and λ = 2.1437 (hinged).
//! Clamped values agree with Teng & Rotter (1989, Table 1) to ≤ 0.16 % at λ = 4, 5, 5.5, 6,
//! 7, 8; Budiansky (1959) and Dumir & Nath (1984), quoted in the same table, are 1–6 % higher
//! (test `exact_cap_against_literature`). These are *axisymmetric* limit loads: for larger λ
//! non-symmetric bifurcation may precede them (Huang 1964; not checked here).
//!
//! # Method
//!
//! b and f are expanded in odd Chebyshev polynomials, b = Σ_{k<N} a_k T_{2k+1}(x/λ)
//! (f likewise), which builds in the apex regularity and makes 𝓛b, b²/x, fb/x regular.
//! The equations are collocated at the N − 1 positive interior points x_j = λcos(πj/(2N−1)),
//! j = 1..N−1, of the odd Gauss–Lobatto set, the edge conditions at j = 0. This gives
//! F(a, c, q) = 0, 2N equations in 2N + 1 unknowns, with an analytic Jacobian. The
//! equilibrium path is traced from the unloaded state by pseudo-arclength continuation
//! (tangent predictor, Newton corrector on the hyperplane orthogonal to the tangent,
//! adaptive step), which passes limit points. The first limit point (first maximum of q,
//! sign change of the q component of the path tangent) is located by Illinois regula falsi on
//! the arclength step. The solution is analytic, so the error decays exponentially in N:
//! at λ = 8 (clamped) |q(N) − q(48)| = 6e-4, 2e-5, 1.5e-8, 9e-12 for N = 12, 16, 24, 32
//! (test `exact_cap_convergence`); the default N = 40 is converged to round-off for λ ≤ 8.
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Poisson ratio used by the convenience functions.
pub const DEFAULT_NU: f64 = 0.3;
/// Number of odd Chebyshev modes per unknown function used by the convenience functions.
pub const DEFAULT_MODES: usize = 40;

/// Edge support of the cap. Both are immovable in the plane (u = 0) and vertically.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CapEdge {
    /// Zero rotation.
    Clamped,
    /// Zero meridional moment, free rotation.
    Hinged,
}

/// Options of [`cap_limit_load`] / [`cap_path`].
#[derive(Debug, Clone, Copy)]
pub struct CapOptions {
    /// Edge support.
    pub edge: CapEdge,
    /// Poisson ratio (edge conditions and w/h scaling only).
    pub nu: f64,
    /// Odd Chebyshev modes per function (≥ 4).
    pub modes: usize,
}

impl CapOptions {
    /// Defaults (ν = 0.3, N = 40) for the given edge.
    pub fn new(edge: CapEdge) -> Self {
        Self {
            edge,
            nu: DEFAULT_NU,
            modes: DEFAULT_MODES,
        }
    }
}

/// Axisymmetric snap-through (first limit point) of a shallow cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapLimit {
    /// Geometric parameter λ = [12(1−ν²)]^{1/4} α √(R/h).
    pub lambda: f64,
    /// Limit pressure p/p_cl, p_cl = 2Eh²/(R²√(3(1−ν²))).
    pub q_limit: f64,
    /// Apex deflection at the limit point, divided by h.
    pub apex_w_over_h: f64,
}

/// Failures of the shallow-cap solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CapError {
    /// A parameter is out of its admissible range.
    #[error("invalid parameter {name} = {value}")]
    InvalidInput {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The pressure increases monotonically along the traced path: no snap-through.
    #[error("no limit point for lambda = {lambda} up to apex deflection w/h = {w_over_h}")]
    NoLimitPoint {
        /// λ of the cap.
        lambda: f64,
        /// Apex deflection w/h reached by the continuation.
        w_over_h: f64,
    },
    /// The continuation step fell below its minimum (Newton kept failing).
    #[error("continuation stalled for lambda = {lambda} at w/h = {w_over_h}, q = {q}")]
    Stalled {
        /// λ of the cap.
        lambda: f64,
        /// Apex deflection w/h at the last converged point.
        w_over_h: f64,
        /// Pressure q at the last converged point.
        q: f64,
    },
}

/// Limit load of the clamped cap (ν = 0.3, default discretisation).
pub fn clamped_cap_limit_load(lambda: f64) -> Result<CapLimit, CapError> {
    cap_limit_load(lambda, &CapOptions::new(CapEdge::Clamped))
}

/// Limit load of the hinged (simply supported, immovable) cap (ν = 0.3).
pub fn hinged_cap_limit_load(lambda: f64) -> Result<CapLimit, CapError> {
    cap_limit_load(lambda, &CapOptions::new(CapEdge::Hinged))
}

/// Equilibrium path (apex w/h, q) of the clamped cap from the unloaded state until the apex
/// deflection exceeds `max_w_over_h` (the last point is the first one beyond).
pub fn clamped_cap_path(lambda: f64, max_w_over_h: f64) -> Result<Vec<(f64, f64)>, CapError> {
    cap_path(lambda, max_w_over_h, &CapOptions::new(CapEdge::Clamped))
}

/// Equilibrium path of the hinged cap, see [`clamped_cap_path`].
pub fn hinged_cap_path(lambda: f64, max_w_over_h: f64) -> Result<Vec<(f64, f64)>, CapError> {
    cap_path(lambda, max_w_over_h, &CapOptions::new(CapEdge::Hinged))
}

/// Equilibrium path with explicit options.
pub fn cap_path(
    lambda: f64,
    max_w_over_h: f64,
    opts: &CapOptions,
) -> Result<Vec<(f64, f64)>, CapError> {
    check(lambda, opts)?;
    if !(max_w_over_h.is_finite() && max_w_over_h > 0.0) {
        return Err(CapError::InvalidInput {
            name: "max_w_over_h",
            value: max_w_over_h,
        });
    }
    let sys = Collocation::new(lambda, opts);
    let mut out = vec![(0.0, 0.0)];
    let mut tracer = Tracer::new(&sys);
    loop {
        tracer.step()?;
        let (w, q) = (sys.apex_w(&tracer.y), tracer.y[sys.iq()]);
        out.push((w, q));
        if w > max_w_over_h {
            return Ok(out);
        }
        if tracer.steps > MAX_STEPS {
            return Err(tracer.stalled());
        }
    }
}

/// First limit point with explicit options.
pub fn cap_limit_load(lambda: f64, opts: &CapOptions) -> Result<CapLimit, CapError> {
    check(lambda, opts)?;
    let sys = Collocation::new(lambda, opts);
    // Full inversion of the cap corresponds to w₀ = 2H; beyond 3H without a maximum the
    // path is taken as monotone (stiffening membrane).
    let w_stop = 3.0 * lambda * lambda / (12.0 * (1.0 - opts.nu * opts.nu)).sqrt();
    let mut tracer = Tracer::new(&sys);
    loop {
        let (y0, t0) = (tracer.y.clone(), tracer.t.clone());
        let ds = tracer.step()?;
        if tracer.t[sys.iq()] <= 0.0 {
            // fold between y0 (t_q > 0) and the new point: regula falsi on the step σ
            let g = |s: f64| -> Result<(f64, DVector<f64>), CapError> {
                let y = tracer.correct(&y0, &t0, s).ok_or(tracer.stalled())?;
                let t = sys.tangent(&y, &t0).ok_or(tracer.stalled())?;
                Ok((t[sys.iq()], y))
            };
            let (mut lo, mut hi) = (0.0, ds);
            let (mut glo, mut ghi) = (t0[sys.iq()], tracer.t[sys.iq()]);
            let mut ybest = tracer.y.clone();
            let mut side = 0i32;
            for _ in 0..60 {
                let s = (lo * ghi - hi * glo) / (ghi - glo);
                let (gs, ys) = g(s)?;
                ybest = ys;
                if gs.abs() < 1e-13 || (hi - lo) < 1e-13 * ds {
                    break;
                }
                if gs > 0.0 {
                    lo = s;
                    glo = gs;
                    if side == 1 {
                        ghi *= 0.5;
                    }
                    side = 1;
                } else {
                    hi = s;
                    ghi = gs;
                    if side == -1 {
                        glo *= 0.5;
                    }
                    side = -1;
                }
            }
            return Ok(CapLimit {
                lambda,
                q_limit: ybest[sys.iq()],
                apex_w_over_h: sys.apex_w(&ybest),
            });
        }
        let w = sys.apex_w(&tracer.y);
        if tracer.steps > MAX_STEPS {
            return Err(tracer.stalled());
        }
        if w > w_stop {
            return Err(CapError::NoLimitPoint {
                lambda,
                w_over_h: w,
            });
        }
    }
}

const MAX_STEPS: usize = 5000;

fn check(lambda: f64, opts: &CapOptions) -> Result<(), CapError> {
    if !(lambda.is_finite() && lambda > 0.0 && lambda <= 40.0) {
        return Err(CapError::InvalidInput {
            name: "lambda",
            value: lambda,
        });
    }
    if !(opts.nu.is_finite() && opts.nu > -1.0 && opts.nu < 0.5 + 1e-12) {
        return Err(CapError::InvalidInput {
            name: "nu",
            value: opts.nu,
        });
    }
    if opts.modes < 4 || opts.modes > 400 {
        return Err(CapError::InvalidInput {
            name: "modes",
            value: opts.modes as f64,
        });
    }
    Ok(())
}

/// Odd-Chebyshev collocation of the scaled equations. Unknown vector
/// y = (a₀..a_{N−1}, c₀..c_{N−1}, q); residual rows 0..N: b-equation (row 0 the edge
/// condition on b), rows N..2N: f-equation (row N the in-plane edge condition).
struct Collocation {
    n: usize,
    lambda: f64,
    /// collocation abscissae x_j, j = 0..N (x₀ = λ)
    x: Vec<f64>,
    /// T_{2k+1}(x_j/λ)
    v: DMatrix<f64>,
    /// 𝓛 applied to the basis at x_j (rows j ≥ 1 used)
    lop: DMatrix<f64>,
    /// edge-condition rows
    bc_b: Vec<f64>,
    bc_f: Vec<f64>,
    /// w₀/h = Σ wint_k a_k
    wint: Vec<f64>,
}

impl Collocation {
    fn new(lambda: f64, opts: &CapOptions) -> Self {
        let n = opts.modes;
        let nu = opts.nu;
        let m = 2 * n - 1; // odd Gauss–Lobatto set cos(πj/m), j = 0..m
        let s: Vec<f64> = (0..n).map(|j| (PI * j as f64 / m as f64).cos()).collect();
        let x: Vec<f64> = s.iter().map(|sj| lambda * sj).collect();
        let mut v = DMatrix::zeros(n, n);
        let mut lop = DMatrix::zeros(n, n);
        let mut bc_b = vec![0.0; n];
        let mut bc_f = vec![0.0; n];
        for j in 0..n {
            let (t, t1, t2) = cheb(s[j], 2 * n);
            for k in 0..n {
                let p = 2 * k + 1;
                let (val, d1, d2) = (t[p], t1[p] / lambda, t2[p] / (lambda * lambda));
                v[(j, k)] = val;
                lop[(j, k)] = d2 + d1 / x[j] - val / (x[j] * x[j]);
                if j == 0 {
                    bc_b[k] = match opts.edge {
                        CapEdge::Clamped => val,
                        CapEdge::Hinged => d1 + nu * val / lambda,
                    };
                    bc_f[k] = lambda * d1 - nu * val;
                }
            }
        }
        let scale = lambda / (12.0 * (1.0 - nu * nu)).sqrt();
        let wint = (0..n)
            .map(|k| scale * odd_cheb_integral_0_1(2 * k + 1))
            .collect();
        Self {
            n,
            lambda,
            x,
            v,
            lop,
            bc_b,
            bc_f,
            wint,
        }
    }

    fn iq(&self) -> usize {
        2 * self.n
    }

    fn apex_w(&self, y: &DVector<f64>) -> f64 {
        (0..self.n).map(|k| self.wint[k] * y[k]).sum()
    }

    /// Residual F (2N) and Jacobian ∂F/∂y (2N × (2N+1)).
    fn eval(&self, y: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.n;
        let a = y.rows(0, n);
        let c = y.rows(n, n);
        let q = y[2 * n];
        let b = &self.v * a;
        let f = &self.v * c;
        let lb = &self.lop * a;
        let lf = &self.lop * c;
        let mut r = DVector::zeros(2 * n);
        let mut jac = DMatrix::zeros(2 * n, 2 * n + 1);
        for k in 0..n {
            jac[(0, k)] = self.bc_b[k];
            jac[(n, n + k)] = self.bc_f[k];
        }
        r[0] = (0..n).map(|k| self.bc_b[k] * a[k]).sum();
        r[n] = (0..n).map(|k| self.bc_f[k] * c[k]).sum();
        for j in 1..n {
            let xj = self.x[j];
            r[j] = lb[j] - f[j] * (b[j] - xj) / xj + 2.0 * q * xj;
            r[n + j] = lf[j] - b[j] + b[j] * b[j] / (2.0 * xj);
            for k in 0..n {
                let vjk = self.v[(j, k)];
                jac[(j, k)] = self.lop[(j, k)] - f[j] * vjk / xj;
                jac[(j, n + k)] = -vjk * (b[j] - xj) / xj;
                jac[(n + j, k)] = -vjk + b[j] * vjk / xj;
                jac[(n + j, n + k)] = self.lop[(j, k)];
            }
            jac[(j, 2 * n)] = 2.0 * xj;
        }
        (r, jac)
    }

    /// Unit path tangent at y, oriented along `reference`.
    fn tangent(&self, y: &DVector<f64>, reference: &DVector<f64>) -> Option<DVector<f64>> {
        let (_, jac) = self.eval(y);
        let m = 2 * self.n;
        let mut big = jac.insert_row(m, 0.0);
        big.row_mut(m).copy_from(&reference.transpose());
        let mut rhs = DVector::zeros(m + 1);
        rhs[m] = 1.0;
        let t = big.lu().solve(&rhs)?;
        let t = t.normalize();
        t.iter().all(|v| v.is_finite()).then_some(t)
    }
}

/// Pseudo-arclength continuation state.
struct Tracer<'a> {
    sys: &'a Collocation,
    y: DVector<f64>,
    t: DVector<f64>,
    ds: f64,
    steps: usize,
}

impl<'a> Tracer<'a> {
    fn new(sys: &'a Collocation) -> Self {
        let m = 2 * sys.n;
        let y = DVector::zeros(m + 1);
        // initial tangent: J_y (da, 1) = 0 at the unloaded state, oriented with q increasing
        let mut e = DVector::zeros(m + 1);
        e[m] = 1.0;
        let t = sys.tangent(&y, &e).expect("regular unloaded state");
        Self {
            sys,
            y,
            t,
            ds: 0.05,
            steps: 0,
        }
    }

    fn stalled(&self) -> CapError {
        CapError::Stalled {
            lambda: self.sys.lambda,
            w_over_h: self.sys.apex_w(&self.y),
            q: self.y[self.sys.iq()],
        }
    }

    /// Newton on F(y) = 0, t₀·(y − y₀) = σ from the predictor y₀ + σt₀.
    fn correct(&self, y0: &DVector<f64>, t0: &DVector<f64>, sigma: f64) -> Option<DVector<f64>> {
        let m = 2 * self.sys.n;
        let mut y = y0 + t0 * sigma;
        for _ in 0..12 {
            let (r, jac) = self.sys.eval(&y);
            let mut big = jac.insert_row(m, 0.0);
            big.row_mut(m).copy_from(&t0.transpose());
            let mut rhs = r.insert_row(m, t0.dot(&(&y - y0)) - sigma);
            rhs.neg_mut();
            let dy = big.lu().solve(&rhs)?;
            y += &dy;
            if !y.iter().all(|v| v.is_finite()) {
                return None;
            }
            let scale = 1.0 + y.amax();
            if dy.amax() < 1e-12 * scale {
                let (r, _) = self.sys.eval(&y);
                return (r.amax() < 1e-8 * scale).then_some(y);
            }
        }
        None
    }

    /// One accepted continuation step; returns its arclength.
    fn step(&mut self) -> Result<f64, CapError> {
        let w_scale = (self.sys.lambda * self.sys.lambda / 6.0).max(1.0);
        loop {
            if self.ds < 1e-9 {
                return Err(self.stalled());
            }
            let ds = self.ds;
            let accepted = self.correct(&self.y, &self.t, ds).and_then(|y| {
                let iq = self.sys.iq();
                let dq = (y[iq] - self.y[iq]).abs();
                let dw = (self.sys.apex_w(&y) - self.sys.apex_w(&self.y)).abs();
                // keep the path resolved so that no max/min pair hides inside one step
                if dq > 0.01 * (1.0 + self.y[iq].abs()) || dw > 0.02 * w_scale {
                    return None;
                }
                let t = self.sys.tangent(&y, &self.t)?;
                // reject steps that turn the tangent too much
                (t.dot(&self.t) > 0.9).then_some((y, t))
            });
            match accepted {
                Some((y, t)) => {
                    self.y = y;
                    self.t = t;
                    self.steps += 1;
                    self.ds = (ds * 1.3).min(2.0);
                    return Ok(ds);
                }
                None => self.ds *= 0.5,
            }
        }
    }
}

/// T_n(s), T_n′(s), T_n″(s) for n = 0..=nmax by the three-term recurrences.
fn cheb(s: f64, nmax: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut t = vec![0.0; nmax + 1];
    let mut t1 = vec![0.0; nmax + 1];
    let mut t2 = vec![0.0; nmax + 1];
    t[0] = 1.0;
    if nmax >= 1 {
        t[1] = s;
        t1[1] = 1.0;
    }
    for k in 1..nmax {
        t[k + 1] = 2.0 * s * t[k] - t[k - 1];
        t1[k + 1] = 2.0 * t[k] + 2.0 * s * t1[k] - t1[k - 1];
        t2[k + 1] = 4.0 * t1[k] + 2.0 * s * t2[k] - t2[k - 1];
    }
    (t, t1, t2)
}

/// ∫₀¹ T_p(s) ds for odd p, from ∫T_p = ½[T_{p+1}/(p+1) − T_{p−1}/(p−1)] and
/// T_m(1) = 1, T_m(0) = cos(mπ/2).
fn odd_cheb_integral_0_1(p: usize) -> f64 {
    if p == 1 {
        return 0.5;
    }
    let t0 = |m: usize| -> f64 {
        match m % 4 {
            0 => 1.0,
            2 => -1.0,
            _ => 0.0,
        }
    };
    let (pp, pm) = ((p + 1) as f64, (p - 1) as f64);
    0.5 * ((1.0 - t0(p + 1)) / pp - (1.0 - t0(p - 1)) / pm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(edge: CapEdge, nu: f64, modes: usize) -> CapOptions {
        CapOptions { edge, nu, modes }
    }

    /// Table 1 of Teng & Rotter (1989), "Elastic-plastic large deflection analysis of
    /// axisymmetric shells", Computers & Structures 31(2) 211–233, as transcribed in the
    /// AQUINAS-FE example GNA05 (github.com/AchilleasF/AQUINAS-FE,
    /// src/Examples/input_Example_GNA05.csv): axisymmetric snap-through pressure p/p_cl of
    /// the clamped spherical cap, ν = 0.3, same λ (rise H = hλ²/(4√(3(1−ν²)))).
    /// Columns: λ, Budiansky (1959), Dumir & Nath (1984), Teng & Rotter (1989).
    const LITERATURE: [(f64, f64, f64, f64); 6] = [
        (4.0, 0.578, 0.58, 0.563),
        (5.0, 0.629, 0.63, 0.615),
        (5.5, 0.789, 0.785, 0.746),
        (6.0, 0.995, 0.986, 0.972),
        (7.0, 1.068, 1.042, 1.046),
        (8.0, 1.13, 1.115, 1.109),
    ];

    /// The module doc's results table (λ = 3.5..8, both edges) is what the code computes, to
    /// the digits printed there; the discretisation error |q(N) − q(2N)| is below 1e-8.
    #[test]
    fn exact_cap_table() {
        let doc = include_str!("shallow_cap.rs");
        let rows: Vec<Vec<f64>> = doc
            .lines()
            .filter_map(|l| l.strip_prefix("//! | "))
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
            .map(|l| {
                l.split('|')
                    .filter_map(|c| c.trim().parse::<f64>().ok())
                    .collect()
            })
            .collect();
        assert_eq!(rows.len(), 10, "the doc table has λ = 3.5 … 8");
        for (i, row) in rows.iter().enumerate() {
            let lam = 3.5 + 0.5 * i as f64;
            assert_eq!(row.len(), 5, "{row:?}");
            assert_eq!(row[0], lam);
            for (k, edge) in [CapEdge::Clamped, CapEdge::Hinged].into_iter().enumerate() {
                let c = cap_limit_load(lam, &opts(edge, 0.3, DEFAULT_MODES)).unwrap();
                let f = cap_limit_load(lam, &opts(edge, 0.3, 2 * DEFAULT_MODES)).unwrap();
                assert!((c.q_limit - f.q_limit).abs() < 1e-8);
                assert!((c.apex_w_over_h - f.apex_w_over_h).abs() < 1e-7);
                // printed to 6 and 3 decimals
                let (q_doc, w_doc) = (row[1 + 2 * k], row[2 + 2 * k]);
                assert!(
                    (c.q_limit - q_doc).abs() <= 5e-7,
                    "λ {lam} {edge:?}: q {} vs doc {q_doc}",
                    c.q_limit
                );
                assert!(
                    (c.apex_w_over_h - w_doc).abs() <= 5e-4,
                    "λ {lam} {edge:?}: w/h {} vs doc {w_doc}",
                    c.apex_w_over_h
                );
            }
        }
    }

    /// Exponential convergence in the number of odd Chebyshev modes N.
    #[test]
    fn exact_cap_convergence() {
        for edge in [CapEdge::Clamped, CapEdge::Hinged] {
            for lam in [4.0, 6.0, 8.0] {
                let q: Vec<f64> = [12, 16, 24, 32, 48]
                    .iter()
                    .map(|&n| cap_limit_load(lam, &opts(edge, 0.3, n)).unwrap().q_limit)
                    .collect();
                let reference = q[4];
                let err: Vec<f64> = q[..4].iter().map(|v| (v - reference).abs()).collect();
                eprintln!("{edge:?} lambda {lam}: q(48) = {reference:.12}, |q(N)-q(48)| N=12,16,24,32: {err:?}");
                assert!(err[0] < 1e-3, "N = 12: {err:?}");
                assert!(err[2] < 1e-6, "N = 24: {err:?}");
                assert!(err[3] < 1e-9, "N = 32: {err:?}");
            }
        }
    }

    /// Shallow caps (λ = 2) stiffen monotonically: no limit point, and the traced path has
    /// increasing q and apex deflection.
    #[test]
    fn exact_cap_no_limit_point_for_small_lambda() {
        for lam in [1.0, 2.0, 3.0] {
            match clamped_cap_limit_load(lam) {
                Err(CapError::NoLimitPoint { lambda, w_over_h }) => {
                    assert_eq!(lambda, lam);
                    assert!(w_over_h > 2.0 * lam * lam / (12.0f64 * 0.91).sqrt());
                }
                other => panic!("lambda {lam}: expected NoLimitPoint, got {other:?}"),
            }
        }
        let path = clamped_cap_path(2.0, 3.0).unwrap();
        assert!(path.len() > 10 && path.last().unwrap().0 > 3.0);
        for w in path.windows(2) {
            assert!(w[1].0 > w[0].0 && w[1].1 > w[0].1, "{:?}", w);
        }
        assert!(matches!(
            hinged_cap_limit_load(2.0),
            Err(CapError::NoLimitPoint { .. })
        ));
        assert!(matches!(
            clamped_cap_limit_load(-1.0),
            Err(CapError::InvalidInput { .. })
        ));
    }

    /// The thresholds λ below which the cap has no limit point: clamped 3.3318, hinged 2.1437.
    /// Both lie inside the brackets that the independent FE shell finds (no limit point at
    /// λ = 3.30 / 2.11, a limit point at 3.36 / 2.17: tests/shell.rs
    /// `fe_brackets_the_snap_threshold_lambdas_of_the_shallow_shell_solution`).
    #[test]
    fn exact_cap_threshold() {
        let has = |lam: f64| clamped_cap_limit_load(lam).is_ok();
        let (mut lo, mut hi) = (3.0, 3.5);
        assert!(!has(lo) && has(hi));
        for _ in 0..12 {
            let mid = 0.5 * (lo + hi);
            if has(mid) {
                hi = mid
            } else {
                lo = mid
            }
        }
        assert!(hi - lo < 1e-3);
        assert!(lo > 3.30 && hi < 3.36, "clamped threshold in ({lo}, {hi})");
        let has = |lam: f64| hinged_cap_limit_load(lam).is_ok();
        let (mut lo, mut hi) = (2.0, 3.5);
        assert!(!has(lo) && has(hi));
        for _ in 0..12 {
            let mid = 0.5 * (lo + hi);
            if has(mid) {
                hi = mid
            } else {
                lo = mid
            }
        }
        assert!(hi - lo < 1e-3);
        assert!(lo > 2.11 && hi < 2.17, "hinged threshold in ({lo}, {hi})");
    }

    /// The limit point is the maximum of the traced path up to it, and the path continues
    /// past it with decreasing q (snap-through).
    #[test]
    fn exact_cap_path_consistent_with_limit() {
        for lam in [4.0, 6.0] {
            let lim = clamped_cap_limit_load(lam).unwrap();
            let path = clamped_cap_path(lam, 2.0).unwrap();
            let qmax = path.iter().map(|p| p.1).fold(0.0, f64::max);
            assert!(qmax <= lim.q_limit + 1e-10, "{qmax} {lim:?}");
            assert!(qmax > lim.q_limit - 2e-3, "{qmax} {lim:?}");
            assert!(path.last().unwrap().1 < lim.q_limit - 0.05);
        }
    }

    /// Against the literature (see [`LITERATURE`]): within 0.2 % of Teng & Rotter; Budiansky
    /// (1959) and Dumir & Nath (1984) are up to 6 % higher (largest at λ = 5.5, where the
    /// limit pressure jumps with λ).
    #[test]
    fn exact_cap_against_literature() {
        for (lam, budiansky, dumir_nath, teng_rotter) in LITERATURE {
            let q = clamped_cap_limit_load(lam).unwrap().q_limit;
            eprintln!(
                "lambda {lam}: q = {q:.4}; Budiansky {budiansky} ({:+.1}%), Dumir-Nath {dumir_nath} ({:+.1}%), Teng-Rotter {teng_rotter} ({:+.2}%)",
                100.0 * (budiansky / q - 1.0),
                100.0 * (dumir_nath / q - 1.0),
                100.0 * (teng_rotter / q - 1.0)
            );
            assert!((teng_rotter / q - 1.0).abs() < 2e-3);
            assert!((budiansky / q - 1.0).abs() < 0.065);
            assert!((dumir_nath / q - 1.0).abs() < 0.065);
        }
    }

    /// ν enters only through the edge conditions (u = 0 for both edges, M_r = 0 for the
    /// hinged one), but through them q_limit(λ) does depend on ν: the membrane state
    /// f = −2qx violates u = 0 by a hoop strain ∝ (1 − ν), so a smaller ν means a stronger
    /// edge disturbance and a lower snap-through pressure. The claim "ν enters only through
    /// λ and the normalisation" is therefore not exact for the immovable edge.
    #[test]
    fn exact_cap_nu_dependence() {
        for edge in [CapEdge::Clamped, CapEdge::Hinged] {
            for lam in [4.0, 6.0, 8.0] {
                let q: Vec<f64> = [0.0, 0.3, 0.5]
                    .iter()
                    .map(|&nu| {
                        cap_limit_load(lam, &opts(edge, nu, DEFAULT_MODES))
                            .unwrap()
                            .q_limit
                    })
                    .collect();
                let spread = (q[2] - q[0]) / q[1];
                eprintln!("{edge:?} lambda {lam}: q(nu=0, 0.3, 0.5) = {q:.4?}, (q(0.5)-q(0))/q(0.3) = {:.1}%", 100.0 * spread);
                assert!(q.iter().all(|v| v.is_finite() && *v > 0.0));
            }
        }
        // clamped, λ = 4: a genuine ν effect, q increasing with ν
        let q = |nu| {
            cap_limit_load(4.0, &opts(CapEdge::Clamped, nu, DEFAULT_MODES))
                .unwrap()
                .q_limit
        };
        let (q0, q3, q5) = (q(0.0), q(0.3), q(0.5));
        assert!(q0 < q3 && q3 < q5 && (q5 - q0) / q3 > 0.1);
    }
}
