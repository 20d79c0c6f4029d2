//! The flat 3-node membrane triangle in 3-D at finite strain — Oden & Kubitza §2, Eqs. (1)–(11).
//!
//! The element is flat in its reference state; a local orthonormal frame (y₁, y₂) in its plane gives
//! the linear shape functions ψ_N and their constant gradients g_{Nα} = ∂ψ_N/∂y_α. The deformation
//! gradient is the 3×2 matrix F = Σ_N x_N ⊗ g_N, the in-plane Cauchy–Green tensor C = FᵀF
//! (Eq. 6: C_αβ = δ_αβ + 2γ_αβ), and the element energy Π_e = A₀ h₀ W(C).
//!
//! Every route works in displacement form (see [`kinematics`]): F = Q + H with Q = ∂X/∂y and
//! H = ∂u/∂y, and C = I + 2E with E = ½(QᵀH + HᵀQ + HᵀH) formed from u, so that the kinematics
//! lose no digit to |X| ≫ |u| or to C − I on a large flat membrane near its reference state in f32
//! (what remains is the material's own rounding of C = I + 2E, the same in every route). Every
//! route takes the reference positions X and the displacements u; forces and tangents are
//! ∂/∂u = ∂/∂x.
//!
//! Two AD routes give the same force and tangent:
//! - [`Tri3::force_and_stiffness_ad`]: Π_e written once over `Dual2SVec<F, 9>` — the reference;
//! - [`Tri3::force_and_stiffness`]: AD of W with respect to the 3 components of C only
//!   (`Dual2SVec<F, 3>`, ~100× cheaper), chained with the exact quadratic kinematics C(u):
//!   f = A₀h₀ Bᵀ∂W/∂v, K = A₀h₀ (Bᵀ ∂²W/∂v² B + Σ_k ∂W/∂v_k ∂²v_k/∂u²), v = (C₁₁, C₂₂, C₁₂).
//!   The chain rule is generic in W (no material formula is written by hand), so any energy works.
//!
//! Any [`ConstitutiveLaw`] on the membrane strain vector e = (E₁₁, E₂₂, E₁₂) (Green–Lagrange, local
//! frame, tensor shear; σ = (S₁₁, S₂₂, 2S₁₂)), with or without history, through two more routes
//! (one quadrature point: the strain is constant, Eq. 10, so one history record per triangle):
//! - [`Tri3::force_and_stiffness_step`]: the production route, the law's own AD of (σ, ∂σ/∂e)
//!   chained with the exact kinematics, e from the displacements (E = ½(QᵀH + HᵀQ + HᵀH), Q the
//!   reference frame, H = ∂u/∂y) so that no digit is lost to |X| ≫ |u|;
//! - [`Tri3::force_and_stiffness_reference`]: e(u) and its derivatives by AD in the 9 dofs
//!   (`Dual2SVec<F, 9>`), composed with the law's response by the chain rule only.
use crate::ad;
use crate::material::membrane_law::cauchy_green;
use crate::material::{ConstitutiveLaw, MembraneEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::{Matrix2, Matrix3x2, SMatrix, SVector, Vector3};
use num_dual::Dual2SVec;

/// Why a triangle cannot be built or evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Tri3Error {
    /// Reference triangle with (near) zero area.
    #[error("degenerate reference triangle (area {area:.3e})")]
    Degenerate { area: f64 },
    /// A material direction (almost) normal to the triangle: no in-plane axis.
    #[error("material direction normal to the triangle")]
    Direction,
    /// Current configuration with det C ≤ 0: the triangle collapsed to a line or a point.
    #[error("collapsed triangle (det C = {det_c:.3e})")]
    Collapsed { det_c: f64 },
    /// The reference thickness h₀ given is zero, negative or not finite (a negative one would
    /// flip the sign of the internal force and solve the opposite problem).
    #[error("membrane thickness h₀ = {thickness} must be positive and finite")]
    Thickness { thickness: f64 },
    /// The triangle names a node the mesh does not have.
    #[error("triangle names node {node}, the mesh has {nodes} nodes")]
    Node { node: usize, nodes: usize },
}

/// A reference thickness that is positive and finite, else [`Tri3Error::Thickness`].
pub(crate) fn check_thickness<F: Float>(thickness: F) -> Result<(), Tri3Error> {
    let t = thickness.as_f64();
    if t.is_finite() && t > 0.0 {
        Ok(())
    } else {
        Err(Tri3Error::Thickness { thickness: t })
    }
}

/// Reference geometry of one flat membrane triangle.
#[derive(Debug, Clone, Copy)]
pub struct Tri3<F: Float> {
    /// Shape-function gradients g_{Nα} in the local reference frame (row N = node, column α).
    pub g: SMatrix<F, 3, 2>,
    /// Reference area A₀.
    pub area: F,
    /// Reference thickness h₀.
    pub thickness: F,
}

impl<F: Float> Tri3<F> {
    /// Reference geometry from the three reference node positions X_N (any orientation in 3-D),
    /// the local y₁ axis along the first edge. The thickness must be positive and finite
    /// ([`Tri3Error::Thickness`]), the triangle not degenerate ([`Tri3Error::Degenerate`]).
    pub fn new(x_ref: [Vector3<F>; 3], thickness: F) -> Result<Self, Tri3Error> {
        Self::frame(x_ref, thickness, None)
    }

    /// As [`Self::new`] with the local y₁ axis along the projection of `direction` on the plane
    /// of the triangle: a material frame common to all triangles (the fibres of a fabric, say),
    /// so that strains e = (E₁₁, E₂₂, E₁₂) are components in it.
    pub fn with_direction(
        x_ref: [Vector3<F>; 3],
        thickness: F,
        direction: Vector3<F>,
    ) -> Result<Self, Tri3Error> {
        Self::frame(x_ref, thickness, Some(direction))
    }

    fn frame(
        x_ref: [Vector3<F>; 3],
        thickness: F,
        direction: Option<Vector3<F>>,
    ) -> Result<Self, Tri3Error> {
        check_thickness(thickness)?;
        let a = x_ref[1] - x_ref[0];
        let b = x_ref[2] - x_ref[0];
        let n = a.cross(&b);
        let twice_area = n.dot(&n).sqrt();
        let scale = a.dot(&a) + b.dot(&b);
        if !(twice_area.as_f64() > 1e-12 * scale.as_f64()) {
            return Err(Tri3Error::Degenerate {
                area: (twice_area * F::HALF).as_f64(),
            });
        }
        let e1 = match direction {
            None => a / a.dot(&a).sqrt(),
            Some(d) => {
                let nn = n / twice_area;
                let p = d - nn * d.dot(&nn);
                let len = p.dot(&p).sqrt();
                if !(len.as_f64() > 1e-8 * d.dot(&d).sqrt().as_f64()) {
                    return Err(Tri3Error::Direction);
                }
                p / len
            }
        };
        let e2 = n.cross(&e1) / twice_area;
        // local coordinates of node 1 and 2 relative to node 0: D = [y1 - y0, y2 - y0]
        let d = Matrix2::new(a.dot(&e1), b.dot(&e1), a.dot(&e2), b.dot(&e2));
        let dinv = crate::scalar::inv2(&d).ok_or(Tri3Error::Degenerate { area: 0.0 })?;
        // ψ₁ and ψ₂ have gradients = rows of D⁻¹, ψ₀ = 1 − ψ₁ − ψ₂
        let mut g = SMatrix::<F, 3, 2>::zeros();
        for alpha in 0..2 {
            g[(1, alpha)] = dinv[(0, alpha)];
            g[(2, alpha)] = dinv[(1, alpha)];
            g[(0, alpha)] = -dinv[(0, alpha)] - dinv[(1, alpha)];
        }
        Ok(Self {
            g,
            area: twice_area * F::HALF,
            thickness,
        })
    }

    /// The linear map Σ_N v_N ⊗ g_N (3×2) of nine nodal values v: the deformation gradient of
    /// positions, Q = ∂X/∂y of the reference positions, H = ∂u/∂y of the displacements.
    #[inline]
    pub fn deformation_gradient<T: Scalar<F>>(&self, v: &SVector<T, 9>) -> Matrix3x2<T> {
        gradient(&self.g, v)
    }

    /// The kinematics of every route (see [`kinematics`]): F = Q + H and e = (E₁₁, E₂₂, E₁₂).
    #[inline]
    pub fn kinematics<T: Scalar<F>>(
        &self,
        x_ref: &SVector<F, 9>,
        u: &SVector<T, 9>,
    ) -> (Matrix3x2<T>, SVector<T, 3>) {
        kinematics(&self.g, x_ref, u)
    }

    /// In-plane right Cauchy–Green tensor C = I + 2E (Eq. 6), E from the displacements.
    #[inline]
    pub fn right_cauchy_green<T: Scalar<F>>(
        &self,
        x_ref: &SVector<F, 9>,
        u: &SVector<T, 9>,
    ) -> Matrix2<T> {
        cauchy_green::<F, T>(&self.strain(x_ref, u))
    }

    /// Element strain energy Π_e = A₀ h₀ W(C), generic over the scalar (Eq. 34), with
    /// C = I + 2E and E formed from the displacements u (the reference positions `x_ref`).
    #[inline]
    pub fn energy<T: Scalar<F>, M: MembraneEnergy<F>>(
        &self,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<T, 9>,
    ) -> T {
        m.energy(&self.right_cauchy_green(x_ref, u)) * (self.area * self.thickness)
    }

    /// det C > 0 with C = FᵀF of the current deformation gradient F = Q + H.
    fn check(&self, f: &Matrix3x2<F>) -> Result<(), Tri3Error> {
        let det_c = crate::scalar::det2(&(f.transpose() * f));
        if det_c.as_f64() > 0.0 && det_c.is_finite() {
            Ok(())
        } else {
            Err(Tri3Error::Collapsed {
                det_c: det_c.as_f64(),
            })
        }
    }

    /// Internal force ∂Π_e/∂u (= ∂Π_e/∂x) and tangent ∂²Π_e/∂u² by AD of the whole element
    /// energy in the displacements (`Dual2SVec<F, 9>`): the reference route, Eq. (48)/(50)
    /// without any hand algebra.
    pub fn force_and_stiffness_ad<M: MembraneEnergy<F>>(
        &self,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), Tri3Error> {
        self.check(&self.kinematics(x_ref, u).0)?;
        Ok(ad::energy_hessian(|u| self.energy(m, x_ref, &u), u))
    }

    /// Internal force and tangent by material-level AD chained with the exact kinematics (the
    /// production route; see the module doc). Agrees with [`Self::force_and_stiffness_ad`] to
    /// round-off.
    pub fn force_and_stiffness<M: MembraneEnergy<F>>(
        &self,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), Tri3Error> {
        let (f, e) = self.kinematics(x_ref, u);
        self.check(&f)?;
        let c = cauchy_green::<F, F>(&e);
        // v = (C11, C22, C12); W as a function of v, the off-diagonal entered symmetrically.
        let v = SVector::<F, 3>::new(c[(0, 0)], c[(1, 1)], c[(0, 1)]);
        let (w, dw, d2w) = ad::material_hessian(
            |v: SVector<Dual2SVec<F, 3>, 3>| m.energy(&Matrix2::new(v[0], v[2], v[2], v[1])),
            &v,
        );
        let scale = self.area * self.thickness;
        let (f0, f1) = (f.column(0).into_owned(), f.column(1).into_owned());
        // B = ∂v/∂u (3×9): ∂C11/∂u_N = 2 g_N0 F₀, ∂C22/∂u_N = 2 g_N1 F₁, ∂C12/∂u_N = g_N0 F₁ + g_N1 F₀
        let mut b = SMatrix::<F, 3, 9>::zeros();
        for n in 0..3 {
            let (ga, gb) = (self.g[(n, 0)], self.g[(n, 1)]);
            for i in 0..3 {
                b[(0, 3 * n + i)] = F::TWO * ga * f0[i];
                b[(1, 3 * n + i)] = F::TWO * gb * f1[i];
                b[(2, 3 * n + i)] = ga * f1[i] + gb * f0[i];
            }
        }
        let force = b.transpose() * dw * scale;
        let db = d2w * b;
        let mut k = b.transpose() * db;
        // geometric part: Σ_k ∂W/∂v_k ∂²v_k/∂x_N∂x_M, each a multiple of the 3×3 identity
        for n in 0..3 {
            for mm in 0..3 {
                let (gn0, gn1, gm0, gm1) = (
                    self.g[(n, 0)],
                    self.g[(n, 1)],
                    self.g[(mm, 0)],
                    self.g[(mm, 1)],
                );
                let s = F::TWO * (dw[0] * gn0 * gm0 + dw[1] * gn1 * gm1)
                    + dw[2] * (gn0 * gm1 + gn1 * gm0);
                for i in 0..3 {
                    k[(3 * n + i, 3 * mm + i)] += s;
                }
            }
        }
        Ok((w * scale, force, k * scale))
    }

    /// Green–Lagrange strain e = (E₁₁, E₂₂, E₁₂) in the local reference frame from the reference
    /// positions and the displacements (any scalar in u), by [`kinematics`].
    #[inline]
    pub fn strain<T: Scalar<F>>(&self, x_ref: &SVector<F, 9>, u: &SVector<T, 9>) -> SVector<T, 3> {
        self.kinematics(x_ref, u).1
    }

    /// Internal force and algorithmic tangent of any law at the end of a step of length `dt` from
    /// the committed `history` (one record; empty: the virgin state): the law's material-level AD
    /// chained with the exact kinematics, f = A₀h₀ Bᵀσ, K = A₀h₀ (Bᵀ ∂σ/∂e B + Σ_k σ_k ∂²e_k/∂x²),
    /// B = ∂e/∂x (the production route of the law path).
    pub fn force_and_stiffness_step<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[L::State],
        dt: F,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), Tri3Error> {
        let (f, e) = self.kinematics(x_ref, u);
        self.check(&f)?;
        let virgin;
        let state = match history.first() {
            Some(s) => s,
            None => {
                virgin = m.initial_state();
                &virgin
            }
        };
        let (w, sig, dsig) = m.response(&e, state, dt);
        let scale = self.area * self.thickness;
        let (f0, f1) = (f.column(0).into_owned(), f.column(1).into_owned());
        // B = ∂e/∂x: ∂E11/∂x_N = g_N0 F₀, ∂E22/∂x_N = g_N1 F₁, ∂E12/∂x_N = ½(g_N0 F₁ + g_N1 F₀)
        let mut b = SMatrix::<F, 3, 9>::zeros();
        for n in 0..3 {
            let (ga, gb) = (self.g[(n, 0)], self.g[(n, 1)]);
            for i in 0..3 {
                b[(0, 3 * n + i)] = ga * f0[i];
                b[(1, 3 * n + i)] = gb * f1[i];
                b[(2, 3 * n + i)] = (ga * f1[i] + gb * f0[i]) * F::HALF;
            }
        }
        let force = b.transpose() * sig * scale;
        let mut k = b.transpose() * (dsig * b);
        // geometric part: Σ_k σ_k ∂²e_k/∂x_N∂x_M, each a multiple of the 3×3 identity
        for n in 0..3 {
            for mm in 0..3 {
                let (gn0, gn1, gm0, gm1) = (
                    self.g[(n, 0)],
                    self.g[(n, 1)],
                    self.g[(mm, 0)],
                    self.g[(mm, 1)],
                );
                let s = sig[0] * gn0 * gm0
                    + sig[1] * gn1 * gm1
                    + sig[2] * (gn0 * gm1 + gn1 * gm0) * F::HALF;
                for i in 0..3 {
                    k[(3 * n + i, 3 * mm + i)] += s;
                }
            }
        }
        Ok((w * scale, force, k * scale))
    }

    /// The all-AD reference route of the law path: e(u) with its gradient and Hessian in the nine
    /// dofs by AD (`Dual2SVec<F, 9>`), the law's σ and algorithmic tangent by its own AD, composed
    /// by the chain rule only.
    pub fn force_and_stiffness_reference<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[L::State],
        dt: F,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), Tri3Error> {
        self.check(&self.kinematics(x_ref, u).0)?;
        let mut e = SVector::<F, 3>::zeros();
        let mut de = SMatrix::<F, 3, 9>::zeros();
        let mut d2e = [SMatrix::<F, 9, 9>::zeros(); 3];
        for c in 0..3 {
            let (v, g, h) = ad::energy_hessian(
                |u: SVector<Dual2SVec<F, 9>, 9>| self.strain(x_ref, &u)[c],
                u,
            );
            e[c] = v;
            de.set_row(c, &g.transpose());
            d2e[c] = h;
        }
        let virgin = m.initial_state();
        let (w, sig, dsig) = m.response(&e, history.first().unwrap_or(&virgin), dt);
        let scale = self.area * self.thickness;
        let mut k = de.transpose() * dsig * de;
        for c in 0..3 {
            k += d2e[c] * sig[c];
        }
        Ok((w * scale, de.transpose() * sig * scale, k * scale))
    }

    /// The internal variables at the end of a converged step (one record) into `out`.
    pub fn advance_history<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[L::State],
        dt: F,
        out: &mut [L::State],
    ) {
        let e = self.strain(x_ref, u);
        let virgin = m.initial_state();
        out[0] = m.advance(&e, history.first().unwrap_or(&virgin), dt);
    }
}

/// The linear map Σ_N v_N ⊗ g_N (3×2) of nine nodal values v (positions or displacements).
#[inline]
pub fn gradient<F: Float, T: Scalar<F>>(g: &SMatrix<F, 3, 2>, v: &SVector<T, 9>) -> Matrix3x2<T> {
    Matrix3x2::from_fn(|i, alpha| {
        v[i] * g[(0, alpha)] + v[3 + i] * g[(1, alpha)] + v[6 + i] * g[(2, alpha)]
    })
}

/// The triangle's kinematics in displacement form, shared by every route (production, element
/// AD, the hand kernels of [`crate::membrane::hand`]): with Q = Σ X_N ⊗ g_N (orthonormal
/// columns, the reference frame) and H = Σ u_N ⊗ g_N, the deformation gradient F = Q + H and the
/// Green–Lagrange strain e = (E₁₁, E₂₂, E₁₂), E = ½(QᵀH + HᵀQ + HᵀH) (Eq. 6, C = I + 2E). The
/// positions x = X + u are never formed: their rounding would cost u its low digits where
/// |X| ≫ |u| (f32 on a large flat membrane near its reference state), and C − I would cancel
/// what is left.
#[inline]
pub fn kinematics<F: Float, T: Scalar<F>>(
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<T, 9>,
) -> (Matrix3x2<T>, SVector<T, 3>) {
    let q = gradient(g, x_ref);
    let h = gradient(g, u);
    let (h0, h1) = (h.column(0).into_owned(), h.column(1).into_owned());
    let qh = |a: usize, hc: &Vector3<T>| hc[0] * q[(0, a)] + hc[1] * q[(1, a)] + hc[2] * q[(2, a)];
    let e11 = qh(0, &h0) + h0.dot(&h0) * F::HALF;
    let e22 = qh(1, &h1) + h1.dot(&h1) * F::HALF;
    let e12 = (qh(0, &h1) + qh(1, &h0) + h0.dot(&h1)) * F::HALF;
    let f = Matrix3x2::from_fn(|i, a| h[(i, a)] + q[(i, a)]);
    (f, SVector::from([e11, e22, e12]))
}
