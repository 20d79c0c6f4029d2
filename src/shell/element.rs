//! The cubic "degenerate" isoparametric shell-of-revolution element — Larsen & Popov §5–6,
//! Eqs. (18)–(26), in a total Lagrangian form with the exact finite rotation of the director.
//!
//! Four nodes at ξ = −1, −1/3, 1/3, 1 (cubic Lagrange φ_i), each with its meridian position
//! (R_i, Z_i), normal angle θ_i (director d_i = (cos θ_i, sin θ_i)) and thickness h_i; dofs per node
//! (u_i, w_i, α_i): displacements in r and z and the rotation of the director. Points of the shell:
//! X(ξ, η) = Σ φ_i [(R_i, Z_i) + η h_i/2 d_i] (Eq. 18) and, deformed,
//! x(ξ, η) = Σ φ_i [(R_i + u_i, Z_i + w_i) + η h_i/2 d_i(α_i)], d_i(α) = (cos(θ_i+α), sin(θ_i+α)) —
//! plane sections remain plane, the normal displacement is constant through the thickness (§5).
//! The paper linearises the director (Eq. 19, valid for increments); rotating it exactly makes any
//! rigid motion strain-free. Kinematics are those of the 3-D solid: F = (∂x/∂(ξ,η))(∂X/∂(ξ,η))⁻¹
//! in the meridian plane, F_θ = r/R; E = ½(FᵀF − I) is taken in the local frame (s, t) tangent and
//! normal to the reference midsurface (Eq. 20), and the plane-stress condition S_tt = 0 replaces the
//! kinematic E_tt (§6). Π_e = 2π ∫∫ W R det J₀ dξ dη by Gauss quadrature (Eqs. 28–30).
//!
//! Two AD routes, equal to round-off:
//! - [`Shell4::force_and_stiffness_ad`]: Π_e over `Dual2SVec<F, 12>` (the reference);
//! - [`Shell4::force_and_stiffness`]: the production route. At each Gauss point the strains
//!   e = (E_ss, E_θθ, E_st) are exactly quadratic in the five kinematic quantities
//!   g = (∂x/∂ξ, ∂x/∂η, r), so their value, gradient and (constant) Hessian in g are taken once by
//!   AD when the element is built; W(e) is differentiated by material-level AD (`Dual2SVec<F, 3>`);
//!   both are chained with the exact map g(q), linear in the translations and trigonometric in the
//!   rotations: K = Σ Gᵀ ∂²W/∂g² G + Σ_k ∂W/∂g_k ∂²g_k/∂q² (the last term only on the α_i α_i
//!   diagonal). No strain or material formula is differentiated by hand.
use crate::ad;
use crate::material::{ConstitutiveLaw, StrainEnergy};
use crate::quadrature::gauss_legendre;
use crate::scalar::{inv2, Float, Scalar};
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use num_dual::Dual2SVec;

/// Why a shell element cannot be built or evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ShellError {
    /// The reference Jacobian is singular or inverted at a Gauss point, or a radius is negative.
    #[error("degenerate shell element geometry (det J₀ = {det:.3e}, R = {radius:.3e})")]
    Degenerate { det: f64, radius: f64 },
    /// A Gauss rule outside the implemented 1 … [`MAX_GAUSS_POINTS`] points per direction.
    #[error(
        "Gauss rule {n_xi} × {n_eta}: 1 … {MAX_GAUSS_POINTS} points per direction are implemented"
    )]
    GaussRule { n_xi: usize, n_eta: usize },
    /// A meridian that is not 3n + 1 ≥ 4 nodes (or a cap of no elements).
    #[error("a shell meridian needs 3n + 1 ≥ 4 nodes (n elements), got {nodes}")]
    Meridian { nodes: usize },
    /// The current state turned a point inside out (det F ≤ 0) or across the axis (r < 0).
    #[error("shell state inverted at a Gauss point: det F = {det_f:.3e}, r = {radius:.3e}")]
    Inverted { det_f: f64, radius: f64 },
    /// A node's thickness h is zero, negative or not finite, or a node coordinate or angle is
    /// not finite.
    #[error("shell node {node}: thickness h = {thickness} must be positive and finite, and R, Z, θ finite")]
    Thickness { node: usize, thickness: f64 },
    /// A displacement or rotation of the element's state is NaN or infinite.
    #[error("non-finite shell state")]
    NonFinite,
}

/// Every node with finite R, Z, θ and a positive finite thickness, else
/// [`ShellError::Thickness`] naming the first bad node.
pub(crate) fn check_nodes<F: Float>(nodes: &[ShellNode<F>]) -> Result<(), ShellError> {
    for (node, nd) in nodes.iter().enumerate() {
        let h = nd.h.as_f64();
        let finite = nd.r.is_finite() && nd.z.is_finite() && nd.theta.is_finite();
        if !(finite && h.is_finite() && h > 0.0) {
            return Err(ShellError::Thickness { node, thickness: h });
        }
    }
    Ok(())
}

/// Largest Gauss–Legendre rule per direction (that of [`crate::quadrature`]).
pub const MAX_GAUSS_POINTS: usize = crate::quadrature::MAX_POINTS;

/// A node of the reference meridian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShellNode<F> {
    /// Radius R, in.
    pub r: F,
    /// Axial coordinate Z, in.
    pub z: F,
    /// Angle θ between the r-axis and the shell normal, rad. The normal must lie to the left of
    /// the meridian's running direction, along (−z′, r′) (otherwise det J₀ < 0 and the element is
    /// refused as degenerate); positive pressure pushes along it.
    pub theta: F,
    /// Thickness h, in.
    pub h: F,
}

/// Cubic Lagrange shape functions at ξ and their derivatives (nodes −1, −1/3, 1/3, 1).
pub fn cubic_shape(xi: f64) -> ([f64; 4], [f64; 4]) {
    let nodes = [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0];
    let mut n = [0.0; 4];
    let mut dn = [0.0; 4];
    for i in 0..4 {
        let mut v = 1.0;
        let mut d = 0.0;
        for j in (0..4).filter(|&j| j != i) {
            let denom = nodes[i] - nodes[j];
            d = d * (xi - nodes[j]) / denom + v / denom;
            v *= (xi - nodes[j]) / denom;
        }
        n[i] = v;
        dn[i] = d;
    }
    (n, dn)
}

/// Reference data of one quadrature point.
#[derive(Debug, Clone, Copy)]
struct Point<F> {
    phi: [F; 4],
    dphi: [F; 4],
    eta: F,
    /// J₀⁻¹.
    j0_inv: Matrix2<F>,
    /// Reference radius R(ξ, η).
    radius: F,
    /// Local frame: s tangent, t normal (in global r, z components).
    s: Vector2<F>,
    t: Vector2<F>,
    /// 2π R det J₀ w_ξ w_η.
    weight: F,
    /// g of the reference configuration.
    g_ref: SVector<F, 5>,
    /// Each strain (E_ss, E_θθ, E_st) is exactly quadratic in g: with Δg = g − g_ref,
    /// e_k = c_k + b_k·Δg + ½ ΔgᵀM_k Δg (c_k = 0 up to round-off: the reference is strain-free),
    /// its Taylor data taken once by AD of [`Shell4::point_strains`] at g_ref. Evaluating in Δg
    /// computed from the displacements avoids the cancellation of ½(FᵀF − I) near F = I.
    strain_quadratic: [(F, SVector<F, 5>, SMatrix<F, 5, 5>); 3],
}

/// One cubic shell-of-revolution element with its quadrature.
///
/// Its nodes are read through [`Shell4::nodes`] and cannot be edited after construction (the
/// Gauss-point data are computed from them once):
/// ```compile_fail
/// fn thin_out(el: &mut dualfem::shell::Shell4<f64>) {
///     el.nodes[0].h = 0.0;
/// }
/// ```
#[derive(Debug, Clone)]
pub struct Shell4<F: Float> {
    /// Reference nodes (private: the Gauss-point data are precomputed from them in
    /// [`Shell4::new`], so editing them would leave the element inconsistent).
    nodes: [ShellNode<F>; 4],
    points: Vec<Point<F>>,
}

impl<F: Float> Shell4<F> {
    /// Element with `n_xi` × `n_eta` Gauss points.
    pub fn new(nodes: [ShellNode<F>; 4], n_xi: usize, n_eta: usize) -> Result<Self, ShellError> {
        let (gx, ge) = match (gauss_legendre::<f64>(n_xi), gauss_legendre::<f64>(n_eta)) {
            (Ok(gx), Ok(ge)) => (gx, ge),
            _ => return Err(ShellError::GaussRule { n_xi, n_eta }),
        };
        check_nodes(&nodes)?;
        let mut points = Vec::with_capacity(n_xi * n_eta);
        for (xi, wx) in gx.points() {
            for (eta, we) in ge.points() {
                points.push(Self::point(&nodes, xi, eta, wx * we)?);
            }
        }
        Ok(Self { nodes, points })
    }

    /// The reference nodes.
    pub fn nodes(&self) -> &[ShellNode<F>; 4] {
        &self.nodes
    }

    /// Reference data at (ξ, η) with quadrature weight w.
    fn point(nodes: &[ShellNode<F>; 4], xi: f64, eta: f64, w: f64) -> Result<Point<F>, ShellError> {
        let (n, dn) = cubic_shape(xi);
        let (phi, dphi, eta) = (n.map(F::of), dn.map(F::of), F::of(eta));
        let mut dx_dxi = Vector2::zeros();
        let mut dx_deta = Vector2::zeros();
        let mut radius = F::zero();
        for i in 0..4 {
            let nd = &nodes[i];
            let a = nd.h * F::HALF;
            let d = Vector2::new(nd.theta.cos(), nd.theta.sin());
            dx_dxi += (Vector2::new(nd.r, nd.z) + d * (eta * a)) * dphi[i];
            dx_deta += d * (a * phi[i]);
            radius += (nd.r + d[0] * eta * a) * phi[i];
        }
        let j0 = Matrix2::from_columns(&[dx_dxi, dx_deta]);
        let det = crate::scalar::det2(&j0);
        let degenerate = ShellError::Degenerate {
            det: det.as_f64(),
            radius: radius.as_f64(),
        };
        if !(det.as_f64() > 0.0) || radius.as_f64() <= 0.0 {
            return Err(degenerate);
        }
        let j0_inv = inv2(&j0).ok_or(degenerate)?;
        let s = dx_dxi / dx_dxi.dot(&dx_dxi).sqrt();
        let t = Vector2::new(-s[1], s[0]);
        let weight = F::TWO * F::PI() * radius * det * F::of(w);
        let zero = (F::zero(), SVector::zeros(), SMatrix::zeros());
        let mut p = Point {
            phi,
            dphi,
            eta,
            j0_inv,
            radius,
            s,
            t,
            weight,
            g_ref: SVector::from([dx_dxi[0], dx_dxi[1], dx_deta[0], dx_deta[1], radius]),
            strain_quadratic: [zero; 3],
        };
        let g0 = p.g_ref;
        for k in 0..3 {
            p.strain_quadratic[k] = ad::energy_hessian(
                |g: SVector<Dual2SVec<F, 5>, 5>| Self::point_strains(&p, &g)[k],
                &g0,
            );
        }
        Ok(p)
    }

    /// Reference nodal (R, Z, 0) as an element dof vector.
    pub fn x_ref(&self) -> SVector<F, 12> {
        SVector::from_fn(|k, _| match k % 3 {
            0 => self.nodes[k / 3].r,
            1 => self.nodes[k / 3].z,
            _ => F::zero(),
        })
    }

    /// Strains (E_ss, E_θθ, E_st) at the point (ξ, η), for reporting and tests.
    pub fn strains(&self, x: &SVector<F, 12>, xi: f64, eta: f64) -> Result<[F; 3], ShellError> {
        let p = Self::point(&self.nodes, xi, eta, 1.0)?;
        Ok(Self::point_strains(&p, &self.kinematics(&p, x)))
    }

    /// The kinematic quantities g = (∂x_r/∂ξ, ∂x_z/∂ξ, ∂x_r/∂η, ∂x_z/∂η, r) at a point, from the
    /// current nodal (r, z, α) in x (Eq. 18 deformed).
    #[inline]
    fn kinematics<T: Scalar<F>>(&self, p: &Point<F>, x: &SVector<T, 12>) -> SVector<T, 5> {
        let mut g = SVector::<T, 5>::zeros();
        for i in 0..4 {
            let nd = &self.nodes[i];
            let a = nd.h * F::HALF;
            let ang = x[3 * i + 2] + nd.theta;
            let (c, s) = (ang.cos(), ang.sin());
            let (r, z) = (x[3 * i], x[3 * i + 1]);
            g[0] += (r + c * (p.eta * a)) * p.dphi[i];
            g[1] += (z + s * (p.eta * a)) * p.dphi[i];
            g[2] += c * (a * p.phi[i]);
            g[3] += s * (a * p.phi[i]);
            g[4] += (r + c * (p.eta * a)) * p.phi[i];
        }
        g
    }

    /// Green–Lagrange strains (E_ss, E_θθ, E_st) at a point as functions of g, in the local frame
    /// (Eq. 20 in total form); E_tt is not used (plane stress, §6).
    #[inline]
    fn point_strains<T: Scalar<F>>(p: &Point<F>, g: &SVector<T, 5>) -> [T; 3] {
        let inv = p.j0_inv.map(T::from);
        let jc = Matrix2::new(g[0], g[2], g[1], g[3]);
        let f = jc * inv;
        let c = f.transpose() * f;
        let (s, t) = (p.s.map(T::from), p.t.map(T::from));
        let cs = c * s;
        let e_ss = (s.dot(&cs) - T::one()) * F::HALF;
        let e_st = t.dot(&cs) * F::HALF;
        let ft = g[4] / p.radius;
        let e_tt = (ft * ft - T::one()) * F::HALF;
        [e_ss, e_tt, e_st]
    }

    /// Strain energy density W at a point as a function of g.
    #[inline]
    fn point_energy<W: StrainEnergy<F, 3>, T: Scalar<F>>(
        &self,
        p: &Point<F>,
        m: &W,
        g: &SVector<T, 5>,
    ) -> T {
        let [e_ss, e_tt, e_st] = Self::point_strains(p, g);
        m.energy(&SVector::from([e_ss, e_tt, e_st]))
    }

    /// Number of quadrature points: the history records a law with internal variables keeps.
    pub fn n_points(&self) -> usize {
        self.points.len()
    }

    /// The strains e = (E_ss, E_θθ, E_st) at quadrature point `ip` (the order of the history
    /// records) of the current nodal (r, z, α) `x`, over any scalar (Eqs. 18–20).
    ///
    /// # Panics
    /// If `ip` ≥ [`Self::n_points`].
    pub fn point_strain<T: Scalar<F>>(&self, ip: usize, x: &SVector<T, 12>) -> SVector<T, 3> {
        let p = &self.points[ip];
        SVector::from(Self::point_strains(p, &self.kinematics(p, x)))
    }

    /// The quadrature weight 2π R det J₀ w_ξ w_η of point `ip` (Π_e = Σ W(e_ip) weight_ip).
    ///
    /// # Panics
    /// If `ip` ≥ [`Self::n_points`].
    pub fn point_weight(&self, ip: usize) -> F {
        self.points[ip].weight
    }

    /// Element energy Π_e (Eqs. 28–30 integrated) of a hyperelastic law, generic over the scalar;
    /// x holds the current nodal (r, z, α).
    pub fn energy<W: StrainEnergy<F, 3>, T: Scalar<F>>(&self, m: &W, x: &SVector<T, 12>) -> T {
        let mut e = T::zero();
        for p in &self.points {
            e += self.point_energy(p, m, &self.kinematics(p, x)) * p.weight;
        }
        e
    }

    /// Energy, internal force and tangent by AD of the whole element energy (`Dual2SVec<F, 12>`):
    /// the all-AD reference of a hyperelastic law.
    pub fn force_and_stiffness_ad<W: StrainEnergy<F, 3>>(
        &self,
        m: &W,
        x: &SVector<F, 12>,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>) {
        ad::energy_hessian(|x| self.energy(m, &x), x)
    }

    /// The all-AD reference route for any law, with history: the strains e(x) of every point and
    /// their first and second derivatives in the 12 element dofs by AD (`Dual2SVec<F, 12>` through
    /// the kinematics of Eq. 18 and the strains of Eq. 20), the law's σ and algorithmic tangent by
    /// its own AD, composed by the chain rule only:
    /// f = Σ w (∂e/∂x)ᵀ σ, K = Σ w [(∂e/∂x)ᵀ (∂σ/∂e) (∂e/∂x) + Σ_k σ_k ∂²e_k/∂x²].
    /// An empty `history` is the virgin state.
    pub fn force_and_stiffness_reference<M: ConstitutiveLaw<F, 3>>(
        &self,
        m: &M,
        x: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>) {
        let mut energy = F::zero();
        let mut force = SVector::<F, 12>::zeros();
        let mut k = SMatrix::<F, 12, 12>::zeros();
        let virgin = m.initial_state();
        for (ip, p) in self.points.iter().enumerate() {
            let mut e = SVector::<F, 3>::zeros();
            let mut de = SMatrix::<F, 3, 12>::zeros();
            let mut d2e = [SMatrix::<F, 12, 12>::zeros(); 3];
            for c in 0..3 {
                let (v, g, h) = ad::energy_hessian(
                    |x: SVector<Dual2SVec<F, 12>, 12>| {
                        Self::point_strains(p, &self.kinematics(p, &x))[c]
                    },
                    x,
                );
                e[c] = v;
                de.set_row(c, &g.transpose());
                d2e[c] = h;
            }
            let state = history.get(ip).unwrap_or(&virgin);
            let (w, sigma, c_alg) = m.response(&e, state, dt);
            energy += w * p.weight;
            force += de.transpose() * sigma * p.weight;
            k += de.transpose() * c_alg * de * p.weight;
            for c in 0..3 {
                k += d2e[c] * (sigma[c] * p.weight);
            }
        }
        (energy, force, k)
    }

    /// Energy, internal force and tangent of a law's virgin state with an instantaneous step
    /// (the elastic response; for a viscoelastic law, that of E(0)): point-level AD in g chained
    /// with the exact g(q).
    pub fn force_and_stiffness<M: ConstitutiveLaw<F, 3>>(
        &self,
        m: &M,
        x: &SVector<F, 12>,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>) {
        self.force_and_stiffness_step(m, &(x - self.x_ref()), &[], F::zero())
    }

    /// As [`Self::force_and_stiffness`], from the nodal displacements and rotations q = x − X
    /// directly.
    pub fn force_and_stiffness_displacement<M: ConstitutiveLaw<F, 3>>(
        &self,
        m: &M,
        q: &SVector<F, 12>,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>) {
        self.force_and_stiffness_step(m, q, &[], F::zero())
    }

    /// Cosines and sines of the current directors θ + α and the director changes
    /// d(θ + α) − d(θ) = 2 sin(α/2) (−sin(θ + α/2), cos(θ + α/2)), once per element.
    #[inline]
    fn director_trig(&self, q: &SVector<F, 12>) -> ([(F, F); 4], [(F, F); 4]) {
        let mut cs = [(F::zero(), F::zero()); 4];
        let mut dd = [(F::zero(), F::zero()); 4];
        for i in 0..4 {
            let (theta, alpha) = (self.nodes[i].theta, q[3 * i + 2]);
            let ang = alpha + theta;
            cs[i] = (ang.cos(), ang.sin());
            let half = theta + alpha * F::HALF;
            let two_sin = F::TWO * (alpha * F::HALF).sin();
            dd[i] = (-two_sin * half.sin(), two_sin * half.cos());
        }
        (cs, dd)
    }

    /// Strains e at a point and their g-derivatives ∂e/∂g, from the displacements: Δg = g − g_ref
    /// formed from q without x, then the quadratic Taylor data at g_ref.
    #[inline]
    fn strains_from_displacement(
        &self,
        p: &Point<F>,
        q: &SVector<F, 12>,
        dd: &[(F, F); 4],
    ) -> (SVector<F, 3>, SMatrix<F, 3, 5>) {
        let mut dg = SVector::<F, 5>::zeros();
        for i in 0..4 {
            let a = self.nodes[i].h * F::HALF;
            let (u, w) = (q[3 * i], q[3 * i + 1]);
            let (ddr, ddz) = dd[i];
            dg[0] += (u + ddr * (p.eta * a)) * p.dphi[i];
            dg[1] += (w + ddz * (p.eta * a)) * p.dphi[i];
            dg[2] += ddr * (a * p.phi[i]);
            dg[3] += ddz * (a * p.phi[i]);
            dg[4] += (u + ddr * (p.eta * a)) * p.phi[i];
        }
        let mut e = SVector::<F, 3>::zeros();
        let mut de = SMatrix::<F, 3, 5>::zeros();
        for (k, (c, b, mk)) in p.strain_quadratic.iter().enumerate() {
            let mg = mk * dg;
            e[k] = *c + b.dot(&dg) + dg.dot(&mg) * F::HALF;
            de.set_row(k, &(b + mg).transpose());
        }
        (e, de)
    }

    /// Check the current state: at every quadrature point the meridional deformation keeps its
    /// orientation (det F = det(∂x/∂(ξ, η)) / det J₀ > 0) and the point stays off the far side of
    /// the axis (r ≥ 0); the energy of an inverted state is finite but meaningless.
    pub fn check_current(&self, q: &SVector<F, 12>) -> Result<(), ShellError> {
        let (_, dd) = self.director_trig(q);
        for p in &self.points {
            let mut g = p.g_ref;
            for i in 0..4 {
                let a = self.nodes[i].h * F::HALF;
                let (u, w) = (q[3 * i], q[3 * i + 1]);
                let (ddr, ddz) = dd[i];
                g[0] += (u + ddr * (p.eta * a)) * p.dphi[i];
                g[1] += (w + ddz * (p.eta * a)) * p.dphi[i];
                g[2] += ddr * (a * p.phi[i]);
                g[3] += ddz * (a * p.phi[i]);
                g[4] += (u + ddr * (p.eta * a)) * p.phi[i];
            }
            let det_c = g[0] * g[3] - g[1] * g[2];
            let det_0 = p.g_ref[0] * p.g_ref[3] - p.g_ref[1] * p.g_ref[2];
            let det_f = det_c / det_0;
            if !(det_f.as_f64() > 0.0 && g[4].as_f64() >= 0.0) {
                return Err(ShellError::Inverted {
                    det_f: det_f.as_f64(),
                    radius: g[4].as_f64(),
                });
            }
        }
        Ok(())
    }

    /// Strains (E_ss, E_θθ, E_st) at every quadrature point, from the displacements q.
    pub fn point_strain_vectors(&self, q: &SVector<F, 12>) -> Vec<SVector<F, 3>> {
        let (_, dd) = self.director_trig(q);
        self.points
            .iter()
            .map(|p| self.strains_from_displacement(p, q, &dd).0)
            .collect()
    }

    /// The internal variables at every point at the end of a converged step of length `dt` from
    /// `history` (empty: the virgin state), written into `out` (one record per point).
    pub fn advance_history<M: ConstitutiveLaw<F, 3>>(
        &self,
        m: &M,
        q: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) {
        let (_, dd) = self.director_trig(q);
        let virgin = m.initial_state();
        for (ip, p) in self.points.iter().enumerate() {
            let (e, _) = self.strains_from_displacement(p, q, &dd);
            out[ip] = m.advance(&e, history.get(ip).unwrap_or(&virgin), dt);
        }
    }

    /// Energy, internal force and algorithmic tangent at the end of a step of length `dt` from the
    /// committed `history` (one record per point; empty: the virgin state), from the displacements
    /// and rotations q = x − X directly: the strains are evaluated from Δg(q) without forming x, so
    /// no digit is lost to |X| ≫ |u| (what lets thin shells run in f32). The law's response
    /// (σ, ∂σ/∂e) is its own material-level AD.
    pub fn force_and_stiffness_step<M: ConstitutiveLaw<F, 3>>(
        &self,
        m: &M,
        q: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
    ) -> (F, SVector<F, 12>, SMatrix<F, 12, 12>) {
        let mut energy = F::zero();
        let mut force = SVector::<F, 12>::zeros();
        let mut k = SMatrix::<F, 12, 12>::zeros();
        let (cs, dd) = self.director_trig(q);
        let virgin = m.initial_state();
        for (ip, p) in self.points.iter().enumerate() {
            // strains and their exact g-derivatives from the quadratic Taylor data at g_ref
            let (e, de) = self.strains_from_displacement(p, q, &dd);
            // the law at the point: material-level AD (energy Hessian or stress Jacobian)
            let (w, dw_de, d2w_de) = m.response(&e, history.get(ip).unwrap_or(&virgin), dt);
            let dw = de.transpose() * dw_de;
            let mut d2w = de.transpose() * d2w_de * de;
            for k in 0..3 {
                d2w += p.strain_quadratic[k].2 * dw_de[k];
            }
            // G = ∂g/∂q (5×12)
            let mut gm = SMatrix::<F, 5, 12>::zeros();
            for i in 0..4 {
                let a = self.nodes[i].h * F::HALF;
                let (c, s) = cs[i];
                let (ph, dph) = (p.phi[i], p.dphi[i]);
                gm[(0, 3 * i)] = dph;
                gm[(4, 3 * i)] = ph;
                gm[(1, 3 * i + 1)] = dph;
                gm[(0, 3 * i + 2)] = -dph * p.eta * a * s;
                gm[(1, 3 * i + 2)] = dph * p.eta * a * c;
                gm[(2, 3 * i + 2)] = -ph * a * s;
                gm[(3, 3 * i + 2)] = ph * a * c;
                gm[(4, 3 * i + 2)] = -ph * p.eta * a * s;
            }
            let wt = p.weight;
            energy += w * wt;
            force += gm.transpose() * dw * wt;
            k += gm.transpose() * (d2w * gm) * wt;
            // ∂²g/∂α_i² = −(director terms): the finite-rotation part of the geometric stiffness
            for i in 0..4 {
                let a = self.nodes[i].h * F::HALF;
                let (c, s) = cs[i];
                let (ph, dph) = (p.phi[i], p.dphi[i]);
                let second = -(dw[0] * dph * p.eta * a * c
                    + dw[1] * dph * p.eta * a * s
                    + dw[2] * ph * a * c
                    + dw[3] * ph * a * s
                    + dw[4] * ph * p.eta * a * c);
                k[(3 * i + 2, 3 * i + 2)] += second * wt;
            }
        }
        (energy, force, k)
    }
}
