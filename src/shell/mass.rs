//! Consistent mass of the cubic shell-of-revolution element (Larsen & Popov's element with Oden &
//! Kubitza's §3, Eq. 19): T = ½ ∫_{V₀} ρ₀ v·v dV₀, dV₀ = 2π R det J₀ dξ dη, with the velocity of
//! the degenerate-solid kinematics (Eq. 18 deformed, differentiated in time)
//!
//! v(ξ, η) = Σ φ_i [(u̇_i, ẇ_i) + η (h_i/2) α̇_i t_i],  t_i = (−sin(θ_i + α_i), cos(θ_i + α_i)),
//!
//! so the rotational entries depend on the current rotations α_i (the director turns with the
//! section). [`shell_kinetic_energy`] is written once over the scalar; [`shell_mass`] is its
//! Hessian in the velocities by AD at the current α; [`shell_mass_closed_form`] sums the products
//! of shape functions by hand, for the tests. Quadrature: 6 × 3 Gauss points (exact for straight
//! elements of constant thickness; the integrand of a curved element is a polynomial of degree 14
//! in ξ, integrated to degree 11).
use super::element::cubic_shape;
use super::Shell4;
use crate::ad;
use crate::discrete::mass::{check_density, ConsistentMass, DensityError};
use crate::quadrature::GaussLegendre;
use crate::scalar::{Float, Scalar};
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

/// Reference quadrature data of the mass: (φ(ξ), η, weight 2π R det J₀ w_ξ w_η).
fn mass_points<F: Float>(el: &Shell4<F>) -> Vec<([F; 4], F, F)> {
    let mut out = Vec::with_capacity(18);
    let rule = |n| GaussLegendre::<f64>::new(n).expect("6- and 3-point rules are implemented");
    let (gx, ge) = (rule(6), rule(3));
    for (xi, wx) in gx.points() {
        let (n, dn) = cubic_shape(xi);
        for (eta, we) in ge.points() {
            let (phi, dphi, e) = (n.map(F::of), dn.map(F::of), F::of(eta));
            let mut dx_dxi = Vector2::zeros();
            let mut dx_deta = Vector2::zeros();
            let mut radius = F::zero();
            for i in 0..4 {
                let nd = &el.nodes()[i];
                let a = nd.h * F::HALF;
                let d = Vector2::new(nd.theta.cos(), nd.theta.sin());
                dx_dxi += (Vector2::new(nd.r, nd.z) + d * (e * a)) * dphi[i];
                dx_deta += d * (a * phi[i]);
                radius += (nd.r + d[0] * e * a) * phi[i];
            }
            let det = crate::scalar::det2(&Matrix2::from_columns(&[dx_dxi, dx_deta]));
            out.push((phi, e, F::TWO * F::PI() * radius * det * F::of(wx * we)));
        }
    }
    out
}

/// Kinetic energy of the element for nodal velocities v = (u̇_i, ẇ_i, α̇_i) at the current
/// rotations α_i = `u[3i + 2]`.
pub fn shell_kinetic_energy<F: Float, T: Scalar<F>>(
    el: &Shell4<F>,
    density: F,
    u: &SVector<F, 12>,
    v: &SVector<T, 12>,
) -> T {
    let mut sum = T::zero();
    for (phi, eta, w) in mass_points(el) {
        let (mut vr, mut vz) = (T::zero(), T::zero());
        for i in 0..4 {
            let nd = &el.nodes()[i];
            let ang = nd.theta + u[3 * i + 2];
            let a = nd.h * F::HALF * eta;
            vr += (v[3 * i] - v[3 * i + 2] * (a * ang.sin())) * phi[i];
            vz += (v[3 * i + 1] + v[3 * i + 2] * (a * ang.cos())) * phi[i];
        }
        sum += (vr * vr + vz * vz) * w;
    }
    sum * (F::HALF * density)
}

/// Consistent mass at the current rotations, M_e = ∂²T/∂v² by AD of [`shell_kinetic_energy`];
/// the density must be positive and finite ([`DensityError`]).
pub fn shell_mass<F: Float>(
    el: &Shell4<F>,
    density: F,
    u: &SVector<F, 12>,
) -> Result<SMatrix<F, 12, 12>, DensityError> {
    check_density(density)?;
    Ok(ad::energy_hessian(
        |v| shell_kinetic_energy(el, density, u, &v),
        &SVector::zeros(),
    )
    .2)
}

/// Hand-summed mass: with N_i^c the velocity shape vectors (φ_i e_r, φ_i e_z, φ_i η h_i/2 t_i),
/// M_ab = Σ_points w ρ₀ N_a·N_b (density checked as by [`shell_mass`]).
pub fn shell_mass_closed_form<F: Float>(
    el: &Shell4<F>,
    density: F,
    u: &SVector<F, 12>,
) -> Result<SMatrix<F, 12, 12>, DensityError> {
    check_density(density)?;
    let mut m = SMatrix::<F, 12, 12>::zeros();
    for (phi, eta, w) in mass_points(el) {
        let shape = |k: usize| -> Vector2<F> {
            let i = k / 3;
            match k % 3 {
                0 => Vector2::new(phi[i], F::zero()),
                1 => Vector2::new(F::zero(), phi[i]),
                _ => {
                    let nd = &el.nodes()[i];
                    let ang = nd.theta + u[3 * i + 2];
                    Vector2::new(-ang.sin(), ang.cos()) * (phi[i] * eta * nd.h * F::HALF)
                }
            }
        };
        for a in 0..12 {
            for b in 0..12 {
                m[(a, b)] += shape(a).dot(&shape(b)) * (w * density);
            }
        }
    }
    Ok(m)
}

impl<F: Float> ConsistentMass<F, 12> for Shell4<F> {
    fn consistent_mass(
        &self,
        density: F,
        u: &SVector<F, 12>,
    ) -> Result<SMatrix<F, 12, 12>, DensityError> {
        shell_mass(self, density, u)
    }
}
