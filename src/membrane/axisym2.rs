//! The 2-node axisymmetric membrane element (a conical frustum): the reduced model for
//! axisymmetric scenes, using the same [`MembraneEnergy`] as the triangle, unchanged.
//!
//! Dofs u = (u_r₀, u_z₀, u_r₁, u_z₁), the displacements of the two nodes from their reference
//! meridian positions (R₀, Z₀, R₁, Z₁); every route forms its strains from u ([`strain`]), never
//! from the positions x = X + u (which lose u's low digits in f32 where |X| ≫ |u|). With linear
//! interpolation along ξ ∈ [0, 1] the principal stretches are λ_s = ℓ/L (meridional, constant) and
//! λ_θ = r(ξ)/R(ξ) (hoop); C = diag(λ_s², λ_θ²) and Π_e = 2π h₀ ∫ W(C) R dS, integrated with
//! two Gauss points (exact for the pressure term; the energy converges at second order in h).
//!
//! Any [`ConstitutiveLaw`] on the membrane strain vector takes the same element, with one history
//! record per Gauss point: e = (E_ss, E_θθ, 0), the Green–Lagrange strains in the principal
//! (meridian, hoop) frame; the in-plane shear vanishes identically by symmetry, so the one
//! 3-component law serves the triangle and the frustum unchanged (its third stress is simply not
//! used). From the displacements, E_ss = (ΔX·Δu + ½|Δu|²)/L² and E_θθ = ρ + ½ρ², ρ = u_r/R.
//! [`Axisym2::force_and_stiffness_step`] chains the law's AD with these exact kinematics;
//! [`Axisym2::force_and_stiffness_reference`] takes e(u) and its derivatives by AD.
use crate::ad;
use crate::material::membrane_law::cauchy_green;
use crate::material::{ConstitutiveLaw, MembraneEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};
use num_dual::Dual2SVec;

/// Why a frustum element cannot be built or evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Axisym2Error {
    /// Zero reference length or a node at negative radius.
    #[error("degenerate reference frustum (length {length:.3e}, radii {r0:.3e}, {r1:.3e})")]
    Degenerate { length: f64, r0: f64, r1: f64 },
    /// Current length or hoop radius at a Gauss point not positive.
    #[error("collapsed frustum (λs = {lambda_s:.3e}, λθ = {lambda_theta:.3e})")]
    Collapsed { lambda_s: f64, lambda_theta: f64 },
    /// The reference thickness h₀ given is zero, negative or not finite (a negative one would
    /// flip the sign of the internal force and solve the opposite problem).
    #[error("membrane thickness h₀ = {thickness} must be positive and finite")]
    Thickness { thickness: f64 },
    /// A meridian of fewer than two points: no frustum.
    #[error("a meridian needs at least two points, got {points}")]
    Meridian { points: usize },
}

/// A reference thickness that is positive and finite, else [`Axisym2Error::Thickness`].
pub(crate) fn check_thickness<F: Float>(thickness: F) -> Result<(), Axisym2Error> {
    let t = thickness.as_f64();
    if t.is_finite() && t > 0.0 {
        Ok(())
    } else {
        Err(Axisym2Error::Thickness { thickness: t })
    }
}

/// The frustum's 2-point Gauss rule on [0, 1] (points, weights), from [`crate::quadrature`].
#[inline]
pub(crate) fn gauss2<F: Float>() -> [(F, F); 2] {
    crate::quadrature::unit_rule::<F, 2>()
}

/// Reference geometry of one frustum.
#[derive(Debug, Clone, Copy)]
pub struct Axisym2<F: Float> {
    /// Reference node positions (R₀, Z₀, R₁, Z₁).
    pub x_ref: SVector<F, 4>,
    /// Reference meridian length L.
    pub length: F,
    /// Reference thickness h₀.
    pub thickness: F,
}

impl<F: Float> Axisym2<F> {
    /// Reference frustum between (R₀, Z₀) and (R₁, Z₁); radii ≥ 0, not both zero, the thickness
    /// positive and finite ([`Axisym2Error::Thickness`]).
    pub fn new(x_ref: SVector<F, 4>, thickness: F) -> Result<Self, Axisym2Error> {
        check_thickness(thickness)?;
        let length = ((x_ref[2] - x_ref[0]).powi(2) + (x_ref[3] - x_ref[1]).powi(2)).sqrt();
        let bad = !(length.as_f64() > 0.0 && length.is_finite())
            || x_ref[0] < F::zero()
            || x_ref[2] < F::zero()
            || x_ref[0] + x_ref[2] <= F::zero();
        if bad {
            return Err(Axisym2Error::Degenerate {
                length: length.as_f64(),
                r0: x_ref[0].as_f64(),
                r1: x_ref[2].as_f64(),
            });
        }
        Ok(Self {
            x_ref,
            length,
            thickness,
        })
    }

    /// Principal stretches (λ_s, λ_θ) = (1 + δ_s, 1 + δ_θ) at ξ from the displacements u, with
    /// δ_θ = ρ = u_r/R and δ_s = 2E_ss/(1 + √(1 + 2E_ss)) (= λ_s − 1 without the cancellation).
    #[inline]
    pub fn stretches<T: Scalar<F>>(&self, u: &SVector<T, 4>, xi: F) -> (T, T) {
        let e = self.strain(u, xi);
        let two_e_ss = e[0] * F::TWO;
        let delta_s = two_e_ss / ((two_e_ss + F::one()).sqrt() + F::one());
        let big_r = self.x_ref[0] * (F::one() - xi) + self.x_ref[2] * xi;
        let rho = (u[0] * (F::one() - xi) + u[2] * xi) / big_r;
        (delta_s + F::one(), rho + F::one())
    }

    /// Element energy Π_e = 2π h₀ L Σ_g w_g R(ξ_g) W(C), C = I + 2E = diag(λ_s², λ_θ²) with the
    /// strains E formed from the displacements u ([`Self::strain`]).
    #[inline]
    pub fn energy<T: Scalar<F>, M: MembraneEnergy<F>>(&self, m: &M, u: &SVector<T, 4>) -> T {
        let mut e = T::zero();
        for (xi, w) in gauss2::<F>() {
            let big_r = self.x_ref[0] * (F::one() - xi) + self.x_ref[2] * xi;
            e += m.energy(&cauchy_green::<F, T>(&self.strain(u, xi))) * (w * big_r);
        }
        e * (F::TWO * F::PI() * self.thickness * self.length)
    }

    /// Energy, internal force and tangent by AD of the element energy in the displacements
    /// (`Dual2SVec<F, 4>`; ∂/∂u = ∂/∂x).
    pub fn force_and_stiffness<M: MembraneEnergy<F>>(
        &self,
        m: &M,
        u: &SVector<F, 4>,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), Axisym2Error> {
        self.admissible(u)?;
        Ok(ad::energy_hessian(|u| self.energy(m, &u), u))
    }

    /// Membrane strains e = (E_ss, E_θθ, 0) at ξ from the displacements u (any scalar), by
    /// [`strain`].
    #[inline]
    pub fn strain<T: Scalar<F>>(&self, u: &SVector<T, 4>, xi: F) -> SVector<T, 3> {
        strain(&self.x_ref, u, xi)
    }

    /// Both stretches positive at both Gauss points, else [`Axisym2Error::Collapsed`].
    pub fn admissible(&self, u: &SVector<F, 4>) -> Result<(), Axisym2Error> {
        for (xi, _) in gauss2::<F>() {
            let (ls, lt) = self.stretches(u, xi);
            if !(ls.as_f64() > 0.0 && lt.as_f64() > 0.0) {
                return Err(Axisym2Error::Collapsed {
                    lambda_s: ls.as_f64(),
                    lambda_theta: lt.as_f64(),
                });
            }
        }
        Ok(())
    }

    /// Energy, internal force and algorithmic tangent of any law at the end of a step of length
    /// `dt` from the committed `history` (one record per Gauss point; empty: virgin), the law's AD
    /// chained with the exact strain derivatives: ∂E_ss/∂u = (ΔX + Δu)/L² (±), ∂²E_ss/∂u² constant,
    /// ∂E_θθ/∂u = (1 + ρ) N/R, ∂²E_θθ/∂u² = N Nᵀ/R².
    pub fn force_and_stiffness_step<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        u: &SVector<F, 4>,
        history: &[L::State],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), Axisym2Error> {
        self.admissible(u)?;
        let virgin = m.initial_state();
        let l2 = self.length * self.length;
        let (dr, dz) = (
            self.x_ref[2] - self.x_ref[0] + u[2] - u[0],
            self.x_ref[3] - self.x_ref[1] + u[3] - u[1],
        );
        let b0 = SVector::<F, 4>::new(-dr, -dz, dr, dz) / l2;
        let scale = F::TWO * F::PI() * self.thickness * self.length;
        let (mut energy, mut force, mut k) = (F::zero(), SVector::zeros(), SMatrix::zeros());
        for (ip, (xi, w)) in gauss2::<F>().into_iter().enumerate() {
            let big_r = self.x_ref[0] * (F::one() - xi) + self.x_ref[2] * xi;
            let e = self.strain(u, xi);
            let (psi, sig, dsig) = m.response(&e, history.get(ip).unwrap_or(&virgin), dt);
            let n = SVector::<F, 4>::new((F::one() - xi) / big_r, F::zero(), xi / big_r, F::zero());
            let rho = (u[0] * (F::one() - xi) + u[2] * xi) / big_r;
            let b1 = n * (F::one() + rho);
            let wt = w * big_r * scale;
            energy += psi * wt;
            force += (b0 * sig[0] + b1 * sig[1]) * wt;
            let (d00, d01, d11) = (dsig[(0, 0)], dsig[(0, 1)], dsig[(1, 1)]);
            k += (b0 * b0.transpose() * d00
                + (b0 * b1.transpose() + b1 * b0.transpose()) * d01
                + b1 * b1.transpose() * d11
                + n * n.transpose() * sig[1])
                * wt;
            // ∂²E_ss/∂u² = [[I, −I], [−I, I]]/L²
            let g = sig[0] / l2 * wt;
            for a in 0..2 {
                k[(a, a)] += g;
                k[(2 + a, 2 + a)] += g;
                k[(a, 2 + a)] -= g;
                k[(2 + a, a)] -= g;
            }
        }
        Ok((energy, force, k))
    }

    /// The all-AD reference route of the law path: e(u) and its derivatives by AD
    /// (`Dual2SVec<F, 4>`), the law's own AD, the chain rule.
    pub fn force_and_stiffness_reference<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        u: &SVector<F, 4>,
        history: &[L::State],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), Axisym2Error> {
        self.admissible(u)?;
        let virgin = m.initial_state();
        let scale = F::TWO * F::PI() * self.thickness * self.length;
        let (mut energy, mut force, mut k) = (F::zero(), SVector::zeros(), SMatrix::zeros());
        for (ip, (xi, w)) in gauss2::<F>().into_iter().enumerate() {
            let big_r = self.x_ref[0] * (F::one() - xi) + self.x_ref[2] * xi;
            let mut e = SVector::<F, 3>::zeros();
            let mut de = SMatrix::<F, 3, 4>::zeros();
            let mut d2e = [SMatrix::<F, 4, 4>::zeros(); 3];
            for c in 0..3 {
                let (v, g, h) =
                    ad::energy_hessian(|u: SVector<Dual2SVec<F, 4>, 4>| self.strain(&u, xi)[c], u);
                e[c] = v;
                de.set_row(c, &g.transpose());
                d2e[c] = h;
            }
            let (psi, sig, dsig) = m.response(&e, history.get(ip).unwrap_or(&virgin), dt);
            let wt = w * big_r * scale;
            energy += psi * wt;
            force += de.transpose() * sig * wt;
            k += de.transpose() * dsig * de * wt;
            for c in 0..3 {
                k += d2e[c] * (sig[c] * wt);
            }
        }
        Ok((energy, force, k))
    }

    /// The internal variables at both Gauss points at the end of a converged step, into `out`.
    pub fn advance_history<L: ConstitutiveLaw<F, 3>>(
        &self,
        m: &L,
        u: &SVector<F, 4>,
        history: &[L::State],
        dt: F,
        out: &mut [L::State],
    ) {
        let virgin = m.initial_state();
        for (ip, (xi, _)) in gauss2::<F>().into_iter().enumerate() {
            out[ip] = m.advance(&self.strain(u, xi), history.get(ip).unwrap_or(&virgin), dt);
        }
    }
}

/// The frustum's kinematics in displacement form, shared by every route (production, element
/// AD, the hand kernel of [`crate::membrane::hand`]): the membrane strains e = (E_ss, E_θθ, 0) at
/// ξ of the frustum with reference nodes `x_ref` = (R₀, Z₀, R₁, Z₁) and displacements u,
/// E_ss = (ΔX·Δu + ½|Δu|²)/L² and E_θθ = ρ + ½ρ², ρ = u_r(ξ)/R(ξ). The positions X + u are never
/// formed (their rounding would cost u its low digits where |X| ≫ |u|, as in f32).
#[inline]
pub fn strain<F: Float, T: Scalar<F>>(
    x_ref: &SVector<F, 4>,
    u: &SVector<T, 4>,
    xi: F,
) -> SVector<T, 3> {
    let (dr0, dz0) = (x_ref[2] - x_ref[0], x_ref[3] - x_ref[1]);
    let (du, dw) = (u[2] - u[0], u[3] - u[1]);
    let l2 = dr0 * dr0 + dz0 * dz0;
    let e_ss = (du * dr0 + dw * dz0 + (du * du + dw * dw) * F::HALF) / l2;
    let big_r = x_ref[0] * (F::one() - xi) + x_ref[2] * xi;
    let rho = (u[0] * (F::one() - xi) + u[2] * xi) / big_r;
    SVector::from([e_ss, rho + rho * rho * F::HALF, T::zero()])
}
