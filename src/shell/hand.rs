//! Hand-derived kernels of the cubic degenerate axisymmetric shell element — **verification and
//! benchmarks only**.
//!
//! Everything here is written out by hand: no num-dual, no automatic differentiation. The kernels
//! exist so that the AD shell element of the crate can be checked entry by entry against an
//! independent derivation, and so that its cost can be measured against a hand-written baseline
//! (fixed-size nalgebra types, no heap allocation anywhere, in particular not in the Gauss loop).
//!
//! Source: P. K. Larsen and E. P. Popov, *Large displacement analysis of viscoelastic shells of
//! revolution*, Comput. Methods Appl. Mech. Eng. 3 (1974) 237–253, §5 (geometry and displacement field, Eqs. 18–19),
//! §6 (kinematics, Eqs. 20–26) and §7 (stiffness matrices and load vectors, Eqs. 27–32). The OCR
//! of the paper is badly garbled: the structure of the equations (e = A B u, η = ½ u,ᵀ H u,,
//! K_I = 2π∫∫(AB)ᵀC(AB) r, K_G = 2π∫∫ S·H r, R_E = 2π∫∫(AB)ᵀS r, pressure load from the current
//! normal) is readable, the entries of A, B and H are not; they were derived here from the
//! element specification below.
//!
//! # Element (the common specification of the hand and the AD kernels)
//! - 4 nodes at ξ = −1, −1/3, 1/3, 1 with cubic Lagrange shape functions φ_i(ξ) (Eq. 19).
//! - Node data [`ShellNodeHand`]: reference midsurface point (R_i, Z_i), normal angle θ_i (director
//!   d_i = (cos θ_i, sin θ_i) in the (r, z) plane), thickness h_i.
//! - Dofs per node (u_i, w_i, α_i): displacement in r and z, rotation of the director
//!   (counter-clockwise from r toward z); q = (u_1, w_1, α_1, u_2, …) ∈ ℝ¹².
//! - Reference point (Eq. 18): X(ξ, η) = Σ φ_i [(R_i, Z_i) + η (h_i/2) d_i], η ∈ [−1, 1].
//! - Current point: x(ξ, η) = Σ φ_i [(R_i + u_i, Z_i + w_i) + η (h_i/2) d_i(α_i)] with the
//!   **exact** finite rotation d_i(α) = (cos(θ_i + α), sin(θ_i + α)). The paper (Eq. 19)
//!   linearises the director, d_i(α) ≈ d_i + α d_i^⊥, which makes the displacement linear in q
//!   and its B matrix constant. Here the displacement gradient is nonlinear in α_i, so the
//!   geometric stiffness K_G below is the paper's K_G (Eq. 29) *generalised to finite rotation*:
//!   it carries an extra diagonal α_i–α_i term from the second derivative of d_i(α) (see
//!   [`shell_stiffness_hand`]).
//! - J0 = ∂X/∂(ξ, η), Jc = ∂x/∂(ξ, η), F = Jc J0⁻¹, hoop stretch F_θ = r/R with r = x_r, R = X_r.
//! - Green–Lagrange strains E_m = ½(FᵀF − I), E_θθ = ½(F_θ² − 1), read in the local frame
//!   s = X_ξ/|X_ξ|, t = (−s_z, s_r): E_ss = sᵀE_m s, E_st = sᵀE_m t (E_tt unused: plane stress).
//! - Material (Eq. 7, S = C E, linear elastic in Lagrangian form) in Voigt form on the strain
//!   vector e = (E_ss, E_θθ, 2E_st), stress S = (S_ss, S_θθ, S_st):
//!   C = [[D, νD, 0], [νD, D, 0], [0, 0, κG]], D = E/(1 − ν²), G = E/(2(1 + ν));
//!   W = ½ Sᵀe = ½(S_ss E_ss + S_θθ E_θθ + 2 S_st E_st).
//! - Π = 2π Σ w_ξ w_η R(ξ, η) det J0(ξ, η) W over an n_xi × n_eta Gauss–Legendre rule.
//! - Follower pressure on η = 0 (Eq. 32), see [`shell_pressure_hand`].
//!
//! Requirements: R > 0 and det J0 ≠ 0 at every Gauss point (no pole node exactly on the
//! integration points; Gauss points are interior so a pole at ξ = ±1 is allowed). The rules
//! support 1..=[`MAX_GAUSS`] points per direction.
use crate::quadrature::GaussLegendre;
use crate::scalar::Float;
use nalgebra::{Matrix2, SMatrix, SVector};
use num_traits::Float as NumFloat;

/// Largest number of Gauss–Legendre points per direction accepted by the kernels.
pub const MAX_GAUSS: usize = crate::quadrature::MAX_POINTS;

/// Reference data of one node of the cubic shell element: midsurface point (r, z), normal angle
/// θ (director (cos θ, sin θ), counter-clockwise from the r axis) and thickness h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellNodeHand<F> {
    /// Reference radius R_i of the midsurface node.
    pub r: F,
    /// Reference axial coordinate Z_i of the midsurface node.
    pub z: F,
    /// Angle θ_i of the reference director (shell normal) from the r axis.
    pub theta: F,
    /// Thickness h_i.
    pub h: F,
}

/// The crate's Gauss–Legendre rule ([`crate::quadrature`]) of `n` points.
///
/// # Panics
/// Outside 1 ..= [`MAX_GAUSS`] points (the hand kernels exist for verification and benchmarks;
/// the production element refuses such a rule with a typed error).
fn gauss_legendre<F: Float>(n: usize) -> GaussLegendre<F> {
    GaussLegendre::new(n).unwrap_or_else(|e| panic!("{e}"))
}

/// Cubic Lagrange shape functions on the nodes ξ = −1, −1/3, 1/3, 1 and their ξ-derivatives.
///
/// φ1 = −(9/16)(ξ² − 1/9)(ξ − 1), φ2 = (27/16)(ξ² − 1)(ξ − 1/3),
/// φ3 = −(27/16)(ξ² − 1)(ξ + 1/3), φ4 = (9/16)(ξ² − 1/9)(ξ + 1);
/// φ1' = −(9/16)(3ξ² − 2ξ − 1/9), φ2' = (27/16)(3ξ² − 2ξ/3 − 1),
/// φ3' = −(27/16)(3ξ² + 2ξ/3 − 1), φ4' = (9/16)(3ξ² + 2ξ − 1/9).
#[inline(always)]
fn cubic<F: Float>(xi: F) -> ([F; 4], [F; 4]) {
    let one = F::one();
    let ninth = F::of(1.0 / 9.0);
    let third = F::of(1.0 / 3.0);
    let a = F::of(9.0 / 16.0);
    let b = F::of(27.0 / 16.0);
    let two = F::of(2.0);
    let three = F::of(3.0);
    let x2 = xi * xi;
    let phi = [
        -a * (x2 - ninth) * (xi - one),
        b * (x2 - one) * (xi - third),
        -b * (x2 - one) * (xi + third),
        a * (x2 - ninth) * (xi + one),
    ];
    let dphi = [
        -a * (three * x2 - two * xi - ninth),
        b * (three * x2 - two * third * xi - one),
        -b * (three * x2 + two * third * xi - one),
        a * (three * x2 + two * xi - ninth),
    ];
    (phi, dphi)
}

/// Per-node trigonometry, evaluated once per element: reference director d_i, rotated director
/// d_i(α_i) and its derivative d_i^⊥(α_i) = (−sin(θ_i + α_i), cos(θ_i + α_i)).
#[derive(Clone, Copy)]
struct NodeTrig<F> {
    d0: [F; 2],
    d: [F; 2],
    dperp: [F; 2],
}

#[inline(always)]
fn node_trig<F: Float>(nodes: &[ShellNodeHand<F>; 4], q: &SVector<F, 12>) -> [NodeTrig<F>; 4] {
    core::array::from_fn(|i| {
        let (s0, c0) = NumFloat::sin_cos(nodes[i].theta);
        let (s, c) = NumFloat::sin_cos(nodes[i].theta + q[3 * i + 2]);
        NodeTrig {
            d0: [c0, s0],
            d: [c, s],
            dperp: [-s, c],
        }
    })
}

/// Kinematics at one point (ξ, η): everything the energy, force and stiffness need.
///
/// Naming: `ug` is the paper's vector of displacement gradients (Eq. 22),
/// ug = (∂u_r/∂R, ∂u_r/∂Z, ∂u_z/∂R, ∂u_z/∂Z, u_r/R) = (F − I entries, F_θ − 1), and
/// `g` = ∂ug/∂q its 5×12 dof-derivative matrix (the paper's B, here depending on α).
struct Point<F> {
    /// R(ξ, η) det J0(ξ, η).
    r_det: F,
    /// 1/R, or 0 when the hoop contribution is switched off.
    inv_r: F,
    s: [F; 2],
    t: [F; 2],
    ug: [F; 5],
    /// Reference gradient ∇ψ_i of ψ_i(ξ, η) = η (h_i/2) φ_i(ξ), and ψ_i itself.
    gpsi: [[F; 2]; 4],
    psi: [F; 4],
    /// Reference gradient ∇φ_i and φ_i.
    gphi: [[F; 2]; 4],
    phi: [F; 4],
}

/// Reference data of one point (ξ, η): everything of [`Point`] that does not depend on q.
#[derive(Clone, Copy)]
struct RefPoint<F> {
    r_det: F,
    inv_r: F,
    s: [F; 2],
    t: [F; 2],
    gpsi: [[F; 2]; 4],
    psi: [F; 4],
    gphi: [[F; 2]; 4],
    phi: [F; 4],
}

/// Reference kinematics of the point (ξ, η) (see [`point`] for the derivation).
#[inline(always)]
fn ref_point<F: Float>(nodes: &[ShellNodeHand<F>; 4], xi: F, eta: F, hoop: bool) -> RefPoint<F> {
    let z = F::zero();
    let half = F::of(0.5);
    let (phi, dphi) = cubic(xi);
    // reference point and Jacobian J0 = [X_ξ | X_η]
    let (mut xr, mut xxi, mut xeta) = ([z; 2], [z; 2], [z; 2]);
    for i in 0..4 {
        let hh = half * nodes[i].h;
        let (s0, c0) = NumFloat::sin_cos(nodes[i].theta);
        let d0 = [c0, s0];
        let p = [nodes[i].r + eta * hh * d0[0], nodes[i].z + eta * hh * d0[1]];
        for a in 0..2 {
            xr[a] += phi[i] * p[a];
            xxi[a] += dphi[i] * p[a];
            xeta[a] += phi[i] * hh * d0[a];
        }
    }
    let det0 = xxi[0] * xeta[1] - xeta[0] * xxi[1];
    let idet = F::one() / det0;
    // J0⁻¹ rows: (j00, j01), (j10, j11)
    let (j00, j01) = (xeta[1] * idet, -xeta[0] * idet);
    let (j10, j11) = (-xxi[1] * idet, xxi[0] * idet);
    let rr = xr[0];
    let inv_r = if hoop { F::one() / rr } else { z };
    let ilen = F::one() / NumFloat::sqrt(xxi[0] * xxi[0] + xxi[1] * xxi[1]);
    let s = [xxi[0] * ilen, xxi[1] * ilen];
    let t = [-s[1], s[0]];
    let mut gphi = [[z; 2]; 4];
    let mut gpsi = [[z; 2]; 4];
    let mut psi = [z; 4];
    for i in 0..4 {
        let hh = half * nodes[i].h;
        gphi[i] = [dphi[i] * j00, dphi[i] * j01];
        let (a, b) = (eta * hh * dphi[i], hh * phi[i]);
        gpsi[i] = [a * j00 + b * j10, a * j01 + b * j11];
        psi[i] = eta * hh * phi[i];
    }
    RefPoint {
        r_det: rr * det0,
        inv_r,
        s,
        t,
        gpsi,
        psi,
        gphi,
        phi,
    }
}

/// Kinematics of the point (ξ, η) of the deformed element.
///
/// # Derivation
/// With ψ_i(ξ, η) = η (h_i/2) φ_i(ξ), Eqs. (18)–(19) read X = Σ φ_i P_i + ψ_i d_i and
/// x = Σ φ_i (P_i + U_i) + ψ_i d_i(α_i), U_i = (u_i, w_i), so the displacement is
/// u = Σ φ_i U_i + ψ_i (d_i(α_i) − d_i). The reference gradient of a scalar field f(ξ, η) is the
/// row ∇f = (f_ξ, f_η) J0⁻¹; hence ∇φ_i = φ_i' (J0⁻¹)_{0·}, ∇ψ_i = (h_i/2)(η φ_i' (J0⁻¹)_{0·} +
/// φ_i (J0⁻¹)_{1·}), and the displacement gradient Θ = F − I = Jc J0⁻¹ − I is
/// Θ = Σ U_i ⊗ ∇φ_i + (d_i(α_i) − d_i) ⊗ ∇ψ_i (computed like this, without the cancellation of
/// F − I), u_r/R = F_θ − 1.
#[inline(always)]
fn point<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    trig: &[NodeTrig<F>; 4],
    q: &SVector<F, 12>,
    xi: F,
    eta: F,
    hoop: bool,
) -> Point<F> {
    current_point(&ref_point(nodes, xi, eta, hoop), trig, q)
}

/// The current kinematics at a point from its reference data.
#[inline(always)]
fn current_point<F: Float>(
    rp: &RefPoint<F>,
    trig: &[NodeTrig<F>; 4],
    q: &SVector<F, 12>,
) -> Point<F> {
    let z = F::zero();
    let mut theta = [[z; 2]; 2];
    let mut ur = z;
    for i in 0..4 {
        let uu = [q[3 * i], q[3 * i + 1]];
        let dd = [trig[i].d[0] - trig[i].d0[0], trig[i].d[1] - trig[i].d0[1]];
        for a in 0..2 {
            for b in 0..2 {
                theta[a][b] += uu[a] * rp.gphi[i][b] + dd[a] * rp.gpsi[i][b];
            }
        }
        ur += rp.phi[i] * uu[0] + rp.psi[i] * dd[0];
    }
    Point {
        r_det: rp.r_det,
        inv_r: rp.inv_r,
        s: rp.s,
        t: rp.t,
        ug: [
            theta[0][0],
            theta[0][1],
            theta[1][0],
            theta[1][1],
            ur * rp.inv_r,
        ],
        gpsi: rp.gpsi,
        psi: rp.psi,
        gphi: rp.gphi,
        phi: rp.phi,
    }
}

/// The hand kernel with its per-element data computed once (the Gauss rule, the reference
/// kinematics of every point and 2π w_ξ w_η), as the AD element precomputes its own: what the
/// benchmark compares against the AD route, so that neither pays for set-up on every call.
pub struct ShellHandElement<F> {
    nodes: [ShellNodeHand<F>; 4],
    /// (2π w_ξ w_η, reference data) per Gauss point.
    points: Vec<(F, RefPoint<F>)>,
}

impl<F: Float> ShellHandElement<F> {
    /// Precompute the `n_xi` × `n_eta` points (1..=[`MAX_GAUSS`] each).
    pub fn new(nodes: [ShellNodeHand<F>; 4], n_xi: usize, n_eta: usize) -> Self {
        let gx = gauss_legendre::<F>(n_xi);
        let ge = gauss_legendre::<F>(n_eta);
        let two_pi = F::of(2.0 * std::f64::consts::PI);
        let mut points = Vec::with_capacity(n_xi * n_eta);
        for a in 0..gx.len() {
            for b in 0..ge.len() {
                points.push((
                    two_pi * gx.weights()[a] * ge.weights()[b],
                    ref_point(&nodes, gx.nodes()[a], ge.nodes()[b], true),
                ));
            }
        }
        Self { nodes, points }
    }

    /// Energy, R_E, K_I and K_G (the formulas of [`shell_kernel_hand`]).
    pub fn kernel(
        &self,
        young: F,
        nu: F,
        kappa: F,
        q: &SVector<F, 12>,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>, SMatrix<F, 12, 12>) {
        let trig = node_trig(&self.nodes, q);
        let mut acc = Acc::new();
        for (w, rp) in &self.points {
            let pt = current_point(rp, &trig, q);
            acc.add(&pt, &trig, *w * pt.r_det, young, nu, kappa, Want::Stiffness);
        }
        (acc.energy, acc.force, acc.k_i, acc.k_g)
    }
}

/// Strains of Eq. (20) + (24) in Voigt form e = (E_ss, E_θθ, 2E_st), and the rows of the paper's
/// A (Eq. 21) as a 3×5 matrix, A = ∂e/∂ug.
///
/// # Derivation
/// With Θ the 2×2 displacement gradient, F = I + Θ, f_s = F s, f_t = F t:
/// E_ss = sᵀΘs + ½|Θs|², 2E_st = sᵀΘt + tᵀΘs + (Θs)·(Θt), E_θθ = u_r/R + ½(u_r/R)²
/// (linear parts: Eq. 20; quadratic parts ½ ugᵀ H_k ug: Eq. 24–26). Differentiating,
/// ∂E_ss/∂Θ_ab = (f_s)_a s_b, ∂(2E_st)/∂Θ_ab = (f_t)_a s_b + (f_s)_a t_b, ∂E_θθ/∂(u_r/R) = F_θ,
/// i.e. A = A_L + ugᵀH (linear part plus the effect of the previous deformation, as in Eq. 21).
#[inline(always)]
fn strains<F: Float>(pt: &Point<F>) -> ([F; 3], SMatrix<F, 3, 5>) {
    let half = F::of(0.5);
    let (s, t, u) = (pt.s, pt.t, pt.ug);
    let ts = [u[0] * s[0] + u[1] * s[1], u[2] * s[0] + u[3] * s[1]];
    let tt = [u[0] * t[0] + u[1] * t[1], u[2] * t[0] + u[3] * t[1]];
    let e_ss = s[0] * ts[0] + s[1] * ts[1] + half * (ts[0] * ts[0] + ts[1] * ts[1]);
    let gam =
        s[0] * tt[0] + s[1] * tt[1] + t[0] * ts[0] + t[1] * ts[1] + ts[0] * tt[0] + ts[1] * tt[1];
    let e_tt = u[4] + half * u[4] * u[4];
    let fs = [s[0] + ts[0], s[1] + ts[1]];
    let ft = [t[0] + tt[0], t[1] + tt[1]];
    let f_th = F::one() + u[4];
    let z = F::zero();
    #[rustfmt::skip]
    let a = SMatrix::<F, 3, 5>::new(
        fs[0] * s[0], fs[0] * s[1], fs[1] * s[0], fs[1] * s[1], z,
        z,            z,            z,            z,            f_th,
        ft[0] * s[0] + fs[0] * t[0], ft[0] * s[1] + fs[0] * t[1],
        ft[1] * s[0] + fs[1] * t[0], ft[1] * s[1] + fs[1] * t[1], z,
    );
    ([e_ss, e_tt, gam], a)
}

/// The dof-derivative matrix G = ∂ug/∂q (5×12), the paper's B of Eq. (22) for the exactly
/// rotated director.
///
/// # Derivation
/// From u = Σ φ_i U_i + ψ_i (d_i(α_i) − d_i) and ∂d_i/∂α_i = d_i^⊥:
/// column u_i = (∇φ_i, 0, 0, φ_i/R), column w_i = (0, 0, ∇φ_i, 0),
/// column α_i = ((d_i^⊥)_r ∇ψ_i, (d_i^⊥)_z ∇ψ_i, ψ_i (d_i^⊥)_r / R).
/// The u, w columns are constant; the α columns depend on α_i (they are constant in the paper's
/// linearised director).
#[inline(always)]
fn dof_gradient<F: Float>(pt: &Point<F>, trig: &[NodeTrig<F>; 4]) -> SMatrix<F, 5, 12> {
    let mut g = SMatrix::<F, 5, 12>::zeros();
    for i in 0..4 {
        let (gp, gs, dp) = (pt.gphi[i], pt.gpsi[i], trig[i].dperp);
        g[(0, 3 * i)] = gp[0];
        g[(1, 3 * i)] = gp[1];
        g[(4, 3 * i)] = pt.phi[i] * pt.inv_r;
        g[(2, 3 * i + 1)] = gp[0];
        g[(3, 3 * i + 1)] = gp[1];
        g[(0, 3 * i + 2)] = dp[0] * gs[0];
        g[(1, 3 * i + 2)] = dp[0] * gs[1];
        g[(2, 3 * i + 2)] = dp[1] * gs[0];
        g[(3, 3 * i + 2)] = dp[1] * gs[1];
        g[(4, 3 * i + 2)] = pt.psi[i] * dp[0] * pt.inv_r;
    }
    g
}

/// Linear elastic plane-stress law S = C e (Eq. 7) on e = (E_ss, E_θθ, 2E_st): returns (S, C).
#[inline(always)]
fn material<F: Float>(young: F, nu: F, kappa: F, e: &[F; 3]) -> ([F; 3], SMatrix<F, 3, 3>) {
    let one = F::one();
    let d = young / (one - nu * nu);
    let gk = kappa * young / (F::of(2.0) * (one + nu));
    let z = F::zero();
    let s = [d * (e[0] + nu * e[1]), d * (e[1] + nu * e[0]), gk * e[2]];
    #[rustfmt::skip]
    let c = SMatrix::<F, 3, 3>::new(
        d,      nu * d, z,
        nu * d, d,      z,
        z,      z,      gk,
    );
    (s, c)
}

/// What a kernel call has to compute.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Want {
    Energy,
    Force,
    Stiffness,
}

type Kernel<F> = (F, SVector<F, 12>, SMatrix<F, 12, 12>, SMatrix<F, 12, 12>);

/// Running sums of a kernel call.
struct Acc<F> {
    energy: F,
    force: SVector<F, 12>,
    k_i: SMatrix<F, 12, 12>,
    k_g: SMatrix<F, 12, 12>,
}

impl<F: Float> Acc<F> {
    fn new() -> Self {
        Self {
            energy: F::zero(),
            force: SVector::zeros(),
            k_i: SMatrix::zeros(),
            k_g: SMatrix::zeros(),
        }
    }

    /// Add one point with weight c = 2π w_ξ w_η R det J0.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn add(
        &mut self,
        pt: &Point<F>,
        trig: &[NodeTrig<F>; 4],
        c: F,
        young: F,
        nu: F,
        kappa: F,
        want: Want,
    ) {
        let half = F::of(0.5);
        let (e, am) = strains(pt);
        let (s, cm) = material(young, nu, kappa, &e);
        self.energy += c * half * (s[0] * e[0] + s[1] * e[1] + s[2] * e[2]);
        if want == Want::Energy {
            return;
        }
        let g = dof_gradient(pt, trig);
        let sv = SVector::<F, 3>::new(s[0], s[1], s[2]);
        let ag = am * g; // e = A G δq (Eq. 23)
        self.force += ag.tr_mul(&sv) * c;
        if want == Want::Force {
            return;
        }
        // K_I = (AG)ᵀ C (AG) dV (Eq. 28)
        let cag = cm * ag;
        self.k_i += ag.tr_mul(&cag) * c;
        // K_G = Gᵀ H* G dV (Eq. 29), H* = S_ss H_ss + S_θθ H_θθ + S_st H_st:
        // H_ss = diag(ssᵀ, ssᵀ, 0), H_st = diag(stᵀ + tsᵀ, stᵀ + tsᵀ, 0), H_θθ = e₅e₅ᵀ,
        // so H* = diag(M, M, S_θθ) with M = S_ss ssᵀ + S_st (stᵀ + tsᵀ).
        let (ps, pt2) = (pt.s, pt.t);
        let m00 = s[0] * ps[0] * ps[0] + s[2] * (ps[0] * pt2[0] + pt2[0] * ps[0]);
        let m11 = s[0] * ps[1] * ps[1] + s[2] * (ps[1] * pt2[1] + pt2[1] * ps[1]);
        let m01 = s[0] * ps[0] * ps[1] + s[2] * (ps[0] * pt2[1] + pt2[0] * ps[1]);
        let mut hg = SMatrix::<F, 5, 12>::zeros();
        for j in 0..12 {
            for blk in 0..2 {
                let (g0, g1) = (g[(2 * blk, j)], g[(2 * blk + 1, j)]);
                hg[(2 * blk, j)] = m00 * g0 + m01 * g1;
                hg[(2 * blk + 1, j)] = m01 * g0 + m11 * g1;
            }
            hg[(4, j)] = s[1] * g[(4, j)];
        }
        self.k_g += g.tr_mul(&hg) * c;
        // finite-rotation term: σ̂ · ∂²ug/∂α_i² with σ̂ = Aᵀ S = ∂W/∂ug and
        // ∂²ug/∂α_i² = −(d_r ∇ψ_i, d_z ∇ψ_i, ψ_i d_r / R), d = d_i(α_i)
        let sig = am.tr_mul(&sv);
        for i in 0..4 {
            let (d, gs) = (trig[i].d, pt.gpsi[i]);
            let v = sig[0] * d[0] * gs[0]
                + sig[1] * d[0] * gs[1]
                + sig[2] * d[1] * gs[0]
                + sig[3] * d[1] * gs[1]
                + sig[4] * pt.psi[i] * d[0] * pt.inv_r;
            self.k_g[(3 * i + 2, 3 * i + 2)] -= c * v;
        }
    }
}

/// The element kernel: energy, R_E (Eq. 30) and K_I, K_G (Eqs. 28–29 generalised to the exact
/// director rotation) by the formulas documented on the public functions. `hoop = false` drops
/// the hoop strain (E_θθ ≡ 0, the weight R det J0 is kept): only for the rigid-rotation test.
#[allow(clippy::too_many_arguments)]
fn kernel<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
    want: Want,
    hoop: bool,
) -> Kernel<F> {
    let gx = gauss_legendre::<F>(n_xi);
    let ge = gauss_legendre::<F>(n_eta);
    let trig = node_trig(nodes, q);
    let two_pi = F::of(2.0 * std::f64::consts::PI);
    let mut acc = Acc::new();
    for a in 0..gx.len() {
        for b in 0..ge.len() {
            let pt = point(nodes, &trig, q, gx.nodes()[a], ge.nodes()[b], hoop);
            // dV = 2π R det J0 dξ dη
            let c = two_pi * gx.weights()[a] * ge.weights()[b] * pt.r_det;
            acc.add(&pt, &trig, c, young, nu, kappa, want);
        }
    }
    (acc.energy, acc.force, acc.k_i, acc.k_g)
}

/// Strain energy Π of the cubic shell element (Eqs. 18–20, 24, 7).
///
/// `nodes` are the four nodes in ξ order (−1, −1/3, 1/3, 1); `young`, `nu`, `kappa` are E, ν and
/// the shear correction factor; `n_xi` × `n_eta` is the Gauss–Legendre rule (1..=[`MAX_GAUSS`]
/// points each); `q` is the dof vector (u_1, w_1, α_1, …).
///
/// # Derivation
/// Π = 2π Σ w_ξ w_η R det J0 W with W = ½ Sᵀe, e = (E_ss, E_θθ, 2E_st) computed from the
/// displacement gradients ug (see the module documentation for the element definition):
/// E_ss = sᵀΘs + ½|Θs|², 2E_st = sᵀΘt + tᵀΘs + (Θs)·(Θt), E_θθ = u_r/R + ½(u_r/R)², which equal
/// sᵀ½(FᵀF − I)s, 2 sᵀ½(FᵀF − I)t and ½(F_θ² − 1) with F = I + Θ, F_θ = 1 + u_r/R.
#[allow(clippy::too_many_arguments)]
pub fn shell_energy_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
) -> F {
    kernel(nodes, young, nu, kappa, n_xi, n_eta, q, Want::Energy, true).0
}

/// Nodal load equilibrating the internal stress, R_E = ∂Π/∂q (Eq. 30), arguments as for
/// [`shell_energy_hand`].
///
/// # Derivation
/// δe = A δug = A G δq (Eqs. 21–23 with G = ∂ug/∂q in place of the constant B), so
/// δΠ = ∫ Sᵀ δe dV and R_E = 2π ∫∫ (A G)ᵀ S R det J0 dη dξ, the paper's Eq. (30)
/// R_E = 2π ∫∫ Bᵀ Aᵀ S r dη dξ. Columns of G: u_i → (∇φ_i, 0, 0, φ_i/R), w_i → (0, 0, ∇φ_i, 0),
/// α_i → ((d_i^⊥)_r ∇ψ_i, (d_i^⊥)_z ∇ψ_i, ψ_i (d_i^⊥)_r/R) with ψ_i = η (h_i/2) φ_i and
/// d_i^⊥ = (−sin(θ_i + α_i), cos(θ_i + α_i)). Rows of A at the current state:
/// (f_s ⊗ s, F_θ e₅, f_t ⊗ s + f_s ⊗ t) with f_s = F s, f_t = F t.
#[allow(clippy::too_many_arguments)]
pub fn shell_equilibrating_load_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
) -> SVector<F, 12> {
    kernel(nodes, young, nu, kappa, n_xi, n_eta, q, Want::Force, true).1
}

/// Incremental (material) stiffness K_I (Eq. 28) and geometric stiffness K_G (Eq. 29, generalised
/// to the exact finite rotation of the director), arguments as for [`shell_energy_hand`].
/// K_I + K_G = ∂²Π/∂q²; both are symmetric.
///
/// # Derivation
/// Differentiating R_E = ∫ (AG)ᵀ S dV once more:
///
/// δ((AG)ᵀS) = (AG)ᵀ C (AG) δq + Gᵀ (δAᵀ) S + (∂G/∂q · δq)ᵀ Aᵀ S.
///
/// - K_I = 2π ∫∫ (AG)ᵀ C (AG) R det J0 dη dξ — Eq. (28), K_I = 2π∫∫ BᵀAᵀCAB r.
/// - δA = δugᵀ H with the constant Hessians of Eqs. (24)–(26) of the quadratic strain parts
///   (e_k = L_k ug + ½ ugᵀ H_k ug): H_ss = diag(ssᵀ, ssᵀ, 0), H_st = diag(stᵀ + tsᵀ, stᵀ + tsᵀ, 0)
///   (for 2E_st), H_θθ = e₅e₅ᵀ. So the second term is Gᵀ H* G with
///   H* = S_ss H_ss + S_θθ H_θθ + S_st H_st — Eq. (29), K_G = 2π∫∫ S·H* r, the "submatrix H_ss
///   multiplied by the scalar S_ss and so forth".
/// - The third term is new: with the exact director d_i(α) = (cos(θ_i + α), sin(θ_i + α)),
///   ∂²d_i/∂α_i² = −d_i(α_i), all other second derivatives of ug vanish (ug is linear in
///   u, w and each α_i enters only through its own d_i), so
///   ∂²ug/∂α_i² = −(d_r ∇ψ_i, d_z ∇ψ_i, ψ_i d_r / R), d = d_i(α_i), and
///
///   K_G[α_i, α_i] += −2π ∫∫ σ̂ · (d_r ∇ψ_i, d_z ∇ψ_i, ψ_i d_r / R) R det J0 dη dξ,
///
///   σ̂ = Aᵀ S = ∂W/∂ug, i.e. −∫ (d_iᵀ P ∇ψ_iᵀ + S_θθ F_θ ψ_i d_r / R) dV with P = ∂W/∂F the
///   meridional first Piola–Kirchhoff stress. It is the director-curvature (“follower
///   moment”) term; the paper's linearised director d_i + α d_i^⊥ has no second derivative, so
///   Eq. (29) lacks it. It is added to K_G (it is proportional to the stress, not to C).
#[allow(clippy::too_many_arguments)]
pub fn shell_stiffness_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
) -> (SMatrix<F, 12, 12>, SMatrix<F, 12, 12>) {
    let (_, _, k_i, k_g) = kernel(
        nodes,
        young,
        nu,
        kappa,
        n_xi,
        n_eta,
        q,
        Want::Stiffness,
        true,
    );
    (k_i, k_g)
}

/// The finite-rotation part of K_G alone: the diagonal α_i–α_i terms
/// K_rot[α_i, α_i] = −2π ∫∫ σ̂ · (d_r ∇ψ_i, d_z ∇ψ_i, ψ_i d_r / R) R det J0 dη dξ, σ̂ = Aᵀ S, that
/// [`shell_stiffness_hand`] adds to the paper's Eq. (29) (see its derivation); arguments as for
/// [`shell_energy_hand`]. K_G − K_rot is the K_G of the paper's linearised director. For
/// verification (the mutation tests drop this term, the slip of keeping Eq. 29 unchanged).
#[allow(clippy::too_many_arguments)]
pub fn shell_finite_rotation_stiffness_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
) -> SMatrix<F, 12, 12> {
    let gx = gauss_legendre::<F>(n_xi);
    let ge = gauss_legendre::<F>(n_eta);
    let trig = node_trig(nodes, q);
    let two_pi = F::of(2.0 * std::f64::consts::PI);
    let mut k_rot = SMatrix::<F, 12, 12>::zeros();
    for a in 0..gx.len() {
        for b in 0..ge.len() {
            let pt = point(nodes, &trig, q, gx.nodes()[a], ge.nodes()[b], true);
            let c = two_pi * gx.weights()[a] * ge.weights()[b] * pt.r_det;
            let (e, am) = strains(&pt);
            let (s, _) = material(young, nu, kappa, &e);
            let sig = am.tr_mul(&SVector::<F, 3>::new(s[0], s[1], s[2]));
            for i in 0..4 {
                let (d, gs) = (trig[i].d, pt.gpsi[i]);
                let v = sig[0] * d[0] * gs[0]
                    + sig[1] * d[0] * gs[1]
                    + sig[2] * d[1] * gs[0]
                    + sig[3] * d[1] * gs[1]
                    + sig[4] * pt.psi[i] * d[0] * pt.inv_r;
                k_rot[(3 * i + 2, 3 * i + 2)] -= c * v;
            }
        }
    }
    k_rot
}

/// Energy, R_E, K_I and K_G in one pass (same formulas as the three separate functions); useful
/// for benchmarks.
#[allow(clippy::too_many_arguments)]
pub fn shell_kernel_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    young: F,
    nu: F,
    kappa: F,
    n_xi: usize,
    n_eta: usize,
    q: &SVector<F, 12>,
) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>, SMatrix<F, 12, 12>) {
    kernel(
        nodes,
        young,
        nu,
        kappa,
        n_xi,
        n_eta,
        q,
        Want::Stiffness,
        true,
    )
}

/// Meridional Green–Lagrange strain E_m = ½(FᵀF − I) (2×2, global r, z components, including
/// the unused E_tt) and the hoop strain E_θθ at a point (ξ, η); for tests (rigid rotations).
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) fn shell_point_strains_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    q: &SVector<F, 12>,
    xi: F,
    eta: F,
) -> (Matrix2<F>, F) {
    let trig = node_trig(nodes, q);
    let pt = point(nodes, &trig, q, xi, eta, true);
    let u = pt.ug;
    let th = Matrix2::new(u[0], u[1], u[2], u[3]);
    let half = F::of(0.5);
    let em = (th + th.transpose() + th.transpose() * th) * half;
    (em, u[4] + half * u[4] * u[4])
}

/// External follower-pressure load Q of Eq. (32) on the current midsurface η = 0 and its load
/// stiffness L = ∂Q/∂q (12×12, non-symmetric).
///
/// Q_{u_i}, Q_{w_i} = 2π p ∫₋₁¹ φ_i(ξ) r(ξ) (−z′(ξ), r′(ξ)) dξ, Q_{α_i} = 0, with the current
/// midsurface r(ξ) = Σ φ_j (R_j + u_j), z(ξ) = Σ φ_j (Z_j + w_j), ′ = d/dξ; positive p pushes
/// toward the side (−z′, r′) points to. It is an external load (it enters the residual with a
/// minus sign). The integrand is a polynomial of degree 3 + 3 + 2 = 8 in ξ, integrated **exactly**
/// by the 5-point Gauss–Legendre rule (exact to degree 9), whatever rule the energy uses.
///
/// # Derivation
/// With c = 2π p w_g at each Gauss point and ∂r/∂u_j = φ_j, ∂r′/∂u_j = φ_j′, ∂z′/∂w_j = φ_j′
/// (nothing depends on α or on w through r):
/// ∂Q_{u_i}/∂u_j = Σ c φ_i φ_j (−z′), ∂Q_{u_i}/∂w_j = Σ c φ_i r (−φ_j′),
/// ∂Q_{w_i}/∂u_j = Σ c φ_i (φ_j r′ + r φ_j′), ∂Q_{w_i}/∂w_j = 0; α rows and columns are zero.
pub fn shell_pressure_hand<F: Float>(
    nodes: &[ShellNodeHand<F>; 4],
    p: F,
    q: &SVector<F, 12>,
) -> (SVector<F, 12>, SMatrix<F, 12, 12>) {
    let rule = gauss_legendre::<F>(5);
    let two_pi_p = F::of(2.0 * std::f64::consts::PI) * p;
    let mut load = SVector::<F, 12>::zeros();
    let mut l = SMatrix::<F, 12, 12>::zeros();
    let xr: [F; 4] = core::array::from_fn(|i| nodes[i].r + q[3 * i]);
    let xz: [F; 4] = core::array::from_fn(|i| nodes[i].z + q[3 * i + 1]);
    for g in 0..rule.len() {
        let (phi, dphi) = cubic(rule.nodes()[g]);
        let c = two_pi_p * rule.weights()[g];
        let (mut r, mut dr, mut dz) = (F::zero(), F::zero(), F::zero());
        for j in 0..4 {
            r += phi[j] * xr[j];
            dr += dphi[j] * xr[j];
            dz += dphi[j] * xz[j];
        }
        for i in 0..4 {
            let ci = c * phi[i];
            load[3 * i] -= ci * r * dz;
            load[3 * i + 1] += ci * r * dr;
            for j in 0..4 {
                l[(3 * i, 3 * j)] -= ci * phi[j] * dz;
                l[(3 * i, 3 * j + 1)] -= ci * r * dphi[j];
                l[(3 * i + 1, 3 * j)] += ci * (phi[j] * dr + r * dphi[j]);
            }
        }
    }
    (load, l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// The crate's one seeded generator (`verify::rng`, PCG64) wrapped for these tests.
    struct TestRng(crate::verify::Rng);
    impl TestRng {
        fn new(seed: u64) -> Self {
            Self(crate::verify::rng(seed))
        }
        fn unit(&mut self) -> f64 {
            rand::Rng::random::<f64>(&mut self.0)
        }
        /// uniform in [lo, hi)
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
    }

    const ARC: f64 = 50.0;
    const SPAN: f64 = 0.05;
    /// Element (meridian) length of the test elements.
    const LEN: f64 = ARC * SPAN;

    /// Spherical-cap-like element: nodes equally spaced on an arc of radius 50 about the origin,
    /// polar angle φ ∈ [φ0, φ0 + 0.05], radial normal θ_i = π/2 − φ_i, thickness 0.1..2.5.
    fn cap_element(rng: &mut TestRng) -> [ShellNodeHand<f64>; 4] {
        let phi0 = rng.range(0.1, 1.2);
        core::array::from_fn(|i| {
            let phi = phi0 + SPAN * i as f64 / 3.0;
            ShellNodeHand {
                r: ARC * phi.sin(),
                z: ARC * phi.cos(),
                theta: std::f64::consts::FRAC_PI_2 - phi,
                h: rng.range(0.1, 2.5),
            }
        })
    }

    /// Random state: translations up to 0.1·LEN, rotations up to 0.3 rad.
    fn random_q(rng: &mut TestRng) -> SVector<f64, 12> {
        SVector::<f64, 12>::from_fn(|j, _| {
            if j % 3 == 2 {
                rng.range(-0.3, 0.3)
            } else {
                rng.range(-0.1 * LEN, 0.1 * LEN)
            }
        })
    }

    fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
        m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    }

    fn assert_close<const R: usize, const C: usize>(
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
        rel: f64,
        what: &str,
    ) {
        let scale = max_abs(b).max(1e-300);
        let err = max_abs(&(a - b));
        assert!(
            err <= rel * scale,
            "{what}: max err {err:e} vs scale {scale:e} (rel {:e})",
            err / scale
        );
    }

    const YOUNG: f64 = 2.0e3;
    const NU: f64 = 0.3;
    const KAPPA: f64 = 5.0 / 6.0;

    /// The energy evaluated literally from the specification (F = Jc J0⁻¹ with nalgebra
    /// inverses, E_m = ½(FᵀF − I), F_θ = r/R), independent of the ug/G formulation.
    fn energy_literal(
        nodes: &[ShellNodeHand<f64>; 4],
        n_xi: usize,
        n_eta: usize,
        q: &SVector<f64, 12>,
        hoop: bool,
    ) -> f64 {
        let (gx, ge) = (gauss_legendre::<f64>(n_xi), gauss_legendre::<f64>(n_eta));
        let mut pi = 0.0;
        for a in 0..gx.len() {
            for b in 0..ge.len() {
                let (xi, eta) = (gx.nodes()[a], ge.nodes()[b]);
                let (phi, dphi) = cubic(xi);
                let (mut x0, mut j0, mut x, mut jc) = (
                    Vector2::<f64>::zeros(),
                    Matrix2::<f64>::zeros(),
                    Vector2::<f64>::zeros(),
                    Matrix2::<f64>::zeros(),
                );
                for i in 0..4 {
                    let n = nodes[i];
                    let d0 = Vector2::new(n.theta.cos(), n.theta.sin());
                    let ang = n.theta + q[3 * i + 2];
                    let d = Vector2::new(ang.cos(), ang.sin());
                    let p0 = Vector2::new(n.r, n.z);
                    let p = p0 + Vector2::new(q[3 * i], q[3 * i + 1]);
                    x0 += (p0 + d0 * (eta * n.h / 2.0)) * phi[i];
                    x += (p + d * (eta * n.h / 2.0)) * phi[i];
                    let c0 = (p0 + d0 * (eta * n.h / 2.0)) * dphi[i];
                    let c1 = d0 * (n.h / 2.0 * phi[i]);
                    j0 += Matrix2::from_columns(&[c0, c1]);
                    let c0 = (p + d * (eta * n.h / 2.0)) * dphi[i];
                    let c1 = d * (n.h / 2.0 * phi[i]);
                    jc += Matrix2::from_columns(&[c0, c1]);
                }
                let f = jc * j0.try_inverse().unwrap();
                let em = (f.transpose() * f - Matrix2::identity()) * 0.5;
                let s = j0.column(0).normalize();
                let t = Vector2::new(-s[1], s[0]);
                let e_ss = (s.transpose() * em * s)[0];
                let e_st = (s.transpose() * em * t)[0];
                let e_tt = if hoop {
                    0.5 * ((x[0] / x0[0]).powi(2) - 1.0)
                } else {
                    0.0
                };
                let d = YOUNG / (1.0 - NU * NU);
                let g = YOUNG / (2.0 * (1.0 + NU));
                let s_ss = d * (e_ss + NU * e_tt);
                let s_tt = d * (e_tt + NU * e_ss);
                let s_st = 2.0 * KAPPA * g * e_st;
                let w = 0.5 * (s_ss * e_ss + s_tt * e_tt + 2.0 * s_st * e_st);
                pi += 2.0
                    * std::f64::consts::PI
                    * gx.weights()[a]
                    * ge.weights()[b]
                    * x0[0]
                    * j0.determinant()
                    * w;
            }
        }
        pi
    }

    #[test]
    fn precomputed_element_equals_the_one_call_kernel() {
        let mut rng = TestRng::new(5);
        for _ in 0..5 {
            let nodes = cap_element(&mut rng);
            let q = random_q(&mut rng);
            let el = ShellHandElement::new(nodes, 4, 3);
            let (e, nu, k) = (1e6, 0.3, 5.0 / 6.0);
            assert_eq!(
                el.kernel(e, nu, k, &q),
                shell_kernel_hand(&nodes, e, nu, k, 4, 3, &q)
            );
        }
    }

    #[test]
    fn shape_functions() {
        let nodes = [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0];
        for (i, &xi) in nodes.iter().enumerate() {
            let (phi, _) = cubic(xi);
            for (j, &p) in phi.iter().enumerate() {
                assert!((p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        for xi in [-0.9, -0.2, 0.4, 0.77] {
            let (phi, dphi) = cubic(xi);
            assert!((phi.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(dphi.iter().sum::<f64>().abs() < 1e-14);
            let (pp, _) = cubic(xi + 1e-6);
            let (pm, _) = cubic(xi - 1e-6);
            for i in 0..4 {
                assert!((dphi[i] - (pp[i] - pm[i]) / 2e-6).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn energy_matches_literal_specification() {
        let mut rng = TestRng::new(17);
        for case in 0..10 {
            let nodes = cap_element(&mut rng);
            let q = random_q(&mut rng);
            let (nx, ne) = (3 + case % 4, 2 + case % 2);
            let e = shell_energy_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, &q);
            let el = energy_literal(&nodes, nx, ne, &q, true);
            assert!(e > 0.0);
            assert!((e - el).abs() <= 1e-12 * el, "case {case}: {e} vs {el}");
            let (e0, _, _, _) = kernel(&nodes, YOUNG, NU, KAPPA, nx, ne, &q, Want::Energy, false);
            let el0 = energy_literal(&nodes, nx, ne, &q, false);
            assert!(
                (e0 - el0).abs() <= 1e-12 * el0,
                "case {case} no hoop: {e0} vs {el0}"
            );
            // the combined kernel agrees with the separate functions
            let (ek, fk, kik, kgk) = shell_kernel_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, &q);
            assert_eq!(ek, e);
            assert_eq!(
                fk,
                shell_equilibrating_load_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, &q)
            );
            assert_eq!(
                (kik, kgk),
                shell_stiffness_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, &q)
            );
        }
    }

    /// The harness on one hand element: reference Π(q) = Shell4::energy at x = X + q (AD), the
    /// hand R_E and K_I + K_G as the candidate, the hand energy against Π; states q + δ with
    /// translations up to 0.02·LEN and rotations up to 0.03 rad about the given q.
    fn ad_element_check(
        nodes: &[ShellNodeHand<f64>; 4],
        nx: usize,
        ne: usize,
        q: &SVector<f64, 12>,
        energy: &dyn Fn(&SVector<f64, 12>) -> f64,
        force: &dyn Fn(&SVector<f64, 12>) -> SVector<f64, 12>,
    ) -> crate::verify::Report {
        use crate::shell::{LinearElastic, Shell4, ShellNode};
        let el = Shell4::new(
            nodes.map(|n| ShellNode {
                r: n.r,
                z: n.z,
                theta: n.theta,
                h: n.h,
            }),
            nx,
            ne,
        )
        .unwrap();
        let m = LinearElastic::with_shear_factor(YOUNG, NU, KAPPA).unwrap();
        let x_ref = el.x_ref();
        let amp = SVector::<f64, 12>::from_fn(|j, _| if j % 3 == 2 { 0.03 } else { 0.02 * LEN });
        crate::verify::Check::energy(move |q| el.energy(&m, &(x_ref.map(Into::into) + q)))
            .name(format!("hand shell {nx}×{ne}"))
            .hand(force, |y| {
                let (ki, kg) = shell_stiffness_hand(nodes, YOUNG, NU, KAPPA, nx, ne, y);
                ki + kg
            })
            .candidate_energy("hand", energy)
            .states(crate::verify::States::perturb(*q, amp))
            .count(3)
            .run()
    }

    #[test]
    fn force_and_stiffness_match_finite_differences() {
        let mut rng = TestRng::new(2718);
        for case in 0..12 {
            let nodes = cap_element(&mut rng);
            let q = random_q(&mut rng);
            let (nx, ne) = (3 + case % 4, 2 + case % 3);
            let en = |y: &SVector<f64, 12>| shell_energy_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, y);
            let fo = |y: &SVector<f64, 12>| {
                shell_equilibrating_load_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, y)
            };
            // R_E and K_I + K_G against the AD Hessian of the element energy (written once,
            // Shell4::energy) and central differences, by the harness, at this state and rule
            let report = ad_element_check(&nodes, nx, ne, &q, &en, &fo);
            assert!(report.passed(), "case {case}:\n{report}");
            let (ki, kg) = shell_stiffness_hand(&nodes, YOUNG, NU, KAPPA, nx, ne, &q);
            let k = ki + kg;
            assert_close(&ki, &ki.transpose(), 1e-13, "K_I symmetric");
            assert_close(&kg, &kg.transpose(), 1e-13, "K_G symmetric");
            // K_I is positive semidefinite (a Gram matrix with SPD C)
            let v = random_q(&mut rng);
            assert!(v.dot(&(ki * v)) >= -1e-12 * max_abs(&ki) * v.norm_squared());

            // the α–α finite-rotation term is needed: without it K ≠ FD
            let (_, _, _, kg_no) = {
                let mut kk = kernel(&nodes, YOUNG, NU, KAPPA, nx, ne, &q, Want::Stiffness, true);
                let gx = gauss_legendre::<f64>(nx);
                let ge = gauss_legendre::<f64>(ne);
                let trig = node_trig(&nodes, &q);
                for a in 0..nx {
                    for b in 0..ne {
                        let pt = point(&nodes, &trig, &q, gx.nodes()[a], ge.nodes()[b], true);
                        let c = 2.0
                            * std::f64::consts::PI
                            * gx.weights()[a]
                            * ge.weights()[b]
                            * pt.r_det;
                        let (e, am) = strains(&pt);
                        let (s, _) = material(YOUNG, NU, KAPPA, &e);
                        let sig = am.tr_mul(&SVector::<f64, 3>::new(s[0], s[1], s[2]));
                        for i in 0..4 {
                            let (d, gs) = (trig[i].d, pt.gpsi[i]);
                            let v = sig[0] * d[0] * gs[0]
                                + sig[1] * d[0] * gs[1]
                                + sig[2] * d[1] * gs[0]
                                + sig[3] * d[1] * gs[1]
                                + sig[4] * pt.psi[i] * d[0] * pt.inv_r;
                            kk.3[(3 * i + 2, 3 * i + 2)] += c * v;
                        }
                    }
                }
                kk
            };
            let diff = max_abs(&(kg - kg_no));
            assert!(diff > 1e-4 * max_abs(&k), "α–α term negligible: {diff:e}");
        }
    }

    #[test]
    fn undeformed_and_rigid_z_translation_are_stress_free() {
        let mut rng = TestRng::new(5);
        for _ in 0..4 {
            let nodes = cap_element(&mut rng);
            let dz = rng.range(-3.0, 3.0);
            for q in [
                SVector::<f64, 12>::zeros(),
                SVector::<f64, 12>::from_fn(|j, _| if j % 3 == 1 { dz } else { 0.0 }),
            ] {
                let e = shell_energy_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
                let f = shell_equilibrating_load_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
                let (ki, kg) = shell_stiffness_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
                // stiffness scale E·V/L²: round-off of Σφ_i' = 0 leaves strains ~1e-16
                let scale = YOUNG * 2.0 * std::f64::consts::PI * nodes[0].r * 2.5 / LEN;
                assert!(e.abs() < 1e-24 * scale * LEN * LEN, "energy {e}");
                assert!(max_abs(&f) < 1e-13 * scale * LEN, "force {f}");
                assert!(max_abs(&kg) < 1e-13 * scale, "K_G {kg}");
                // z translation is in the kernel of K_I
                let t = SVector::<f64, 12>::from_fn(|j, _| if j % 3 == 1 { 1.0 } else { 0.0 });
                assert!(max_abs(&(ki * t)) < 1e-12 * max_abs(&ki));
            }
        }
    }

    #[test]
    fn rigid_rotation_has_no_meridional_strain() {
        let mut rng = TestRng::new(777);
        for case in 0..6 {
            let nodes = cap_element(&mut rng);
            let beta = if case % 2 == 0 { 0.7 } else { -0.7 };
            let centre = Vector2::new(rng.range(-60.0, 60.0), rng.range(-60.0, 60.0));
            let rot = nalgebra::Rotation2::new(beta);
            let mut q = SVector::<f64, 12>::zeros();
            for i in 0..4 {
                let p = Vector2::new(nodes[i].r, nodes[i].z);
                let u = centre + rot * (p - centre) - p;
                q[3 * i] = u[0];
                q[3 * i + 1] = u[1];
                q[3 * i + 2] = beta;
            }
            for &(xi, eta) in &[(-0.8, -0.9), (-0.1, 0.4), (0.3, 1.0), (0.95, -0.2)] {
                let (em, _) = shell_point_strains_hand(&nodes, &q, xi, eta);
                assert!(max_abs(&em) < 1e-13, "E_m = {em}");
            }
            let (e, f, _, _) = kernel(&nodes, YOUNG, NU, KAPPA, 4, 3, &q, Want::Force, false);
            let scale = YOUNG * 2.0 * std::f64::consts::PI * nodes[0].r * LEN * 2.5;
            assert!(e.abs() < 1e-24 * scale, "meridional energy {e}");
            assert!(max_abs(&f) < 1e-12 * scale, "meridional force {f}");
            // with the hoop strain the rigid rotation is not rigid for the body of revolution
            assert!(shell_energy_hand(&nodes, YOUNG, NU, KAPPA, 4, 3, &q) > 1e-6 * scale);
        }
    }

    #[test]
    fn pressure_load_and_load_stiffness() {
        let mut rng = TestRng::new(31);
        for _ in 0..8 {
            let nodes = cap_element(&mut rng);
            let q = random_q(&mut rng);
            let p = rng.range(-3.0, 3.0);
            let (load, l) = shell_pressure_hand(&nodes, p, &q);
            // Q and L = ∂Q/∂q against AD of the load written once (shell_load at x = X + q)
            // and central differences, by the harness
            let x_ref =
                SVector::<f64, 12>::from_fn(|k, _| [nodes[k / 3].r, nodes[k / 3].z, 0.0][k % 3]);
            let report = crate::verify::Check::residual(|y| {
                crate::shell::pressure::shell_load(p, &(x_ref.map(Into::into) + y))
            })
            .name("hand shell pressure")
            .hand(
                |y| shell_pressure_hand(&nodes, p, y).0,
                |y| shell_pressure_hand(&nodes, p, y).1,
            )
            .states(crate::verify::States::List(vec![q]))
            .tolerances(1e-10, 1e-7)
            .run();
            assert!(report.passed(), "{report}");
            // independent evaluation with a 12-point rule (the 5-point rule is exact)
            let g = gauss_legendre::<f64>(12);
            let mut qq = SVector::<f64, 12>::zeros();
            for k in 0..g.len() {
                let (phi, dphi) = cubic(g.nodes()[k]);
                let mut pos = Vector2::<f64>::zeros();
                let mut tan = Vector2::<f64>::zeros();
                for j in 0..4 {
                    let xj = Vector2::new(nodes[j].r + q[3 * j], nodes[j].z + q[3 * j + 1]);
                    pos += xj * phi[j];
                    tan += xj * dphi[j];
                }
                for i in 0..4 {
                    let c = 2.0 * std::f64::consts::PI * p * g.weights()[k] * phi[i] * pos[0];
                    qq[3 * i] += c * -tan[1];
                    qq[3 * i + 1] += c * tan[0];
                }
            }
            assert_close(&load, &qq, 1e-13, "pressure load");
            for i in 0..4 {
                assert_eq!(load[3 * i + 2], 0.0);
                for j in 0..12 {
                    assert_eq!(l[(3 * i + 2, j)], 0.0);
                    assert_eq!(l[(j, 3 * i + 2)], 0.0);
                }
            }
        }
        // flat annulus z = const, r from a to b: total axial force 2πp∫ r r' dξ = πp(b² − a²)
        let (a, b) = (1.5, 4.0);
        let nodes: [ShellNodeHand<f64>; 4] = core::array::from_fn(|i| ShellNodeHand {
            r: a + (b - a) * i as f64 / 3.0,
            z: 0.3,
            theta: std::f64::consts::FRAC_PI_2,
            h: 0.1,
        });
        let (load, _) = shell_pressure_hand(&nodes, 2.0, &SVector::zeros());
        let fz: f64 = (0..4).map(|i| load[3 * i + 1]).sum();
        let fr: f64 = (0..4).map(|i| load[3 * i]).sum();
        assert!((fz - std::f64::consts::PI * 2.0 * (b * b - a * a)).abs() < 1e-12 * fz);
        assert!(fr.abs() < 1e-14);
    }

    fn cast<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> SMatrix<f32, R, C> {
        m.map(|v| v as f32)
    }
    fn back<const R: usize, const C: usize>(m: &SMatrix<f32, R, C>) -> SMatrix<f64, R, C> {
        m.map(|v| v as f64)
    }

    #[test]
    fn f32_agrees_with_f64() {
        let mut rng = TestRng::new(99);
        for _ in 0..4 {
            let nodes = cap_element(&mut rng);
            let q = random_q(&mut rng);
            let n32: [ShellNodeHand<f32>; 4] = core::array::from_fn(|i| ShellNodeHand {
                r: nodes[i].r as f32,
                z: nodes[i].z as f32,
                theta: nodes[i].theta as f32,
                h: nodes[i].h as f32,
            });
            let q32 = cast(&q);
            let (y, nu, ka) = (YOUNG as f32, NU as f32, KAPPA as f32);
            let e = shell_energy_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
            let e32 = shell_energy_hand(&n32, y, nu, ka, 4, 2, &q32);
            assert!((e32 as f64 - e).abs() < 1e-3 * e, "{e32} vs {e}");
            let f = shell_equilibrating_load_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
            let f32_ = shell_equilibrating_load_hand(&n32, y, nu, ka, 4, 2, &q32);
            assert_close(&back(&f32_), &f, 1e-3, "f32 R_E");
            let (ki, kg) = shell_stiffness_hand(&nodes, YOUNG, NU, KAPPA, 4, 2, &q);
            let (ki32, kg32) = shell_stiffness_hand(&n32, y, nu, ka, 4, 2, &q32);
            assert_close(&back(&(ki32 + kg32)), &(ki + kg), 1e-3, "f32 K");
            let (l, lk) = shell_pressure_hand(&nodes, 1.5, &q);
            let (l32, lk32) = shell_pressure_hand(&n32, 1.5f32, &q32);
            assert_close(&back(&l32), &l, 1e-4, "f32 pressure");
            assert_close(&back(&lk32), &lk, 1e-4, "f32 load stiffness");
        }
    }
}
