//! Pressure on a shell of revolution — Larsen & Popov Eq. (32), with the follower load stiffness
//! of Eqs. (9)–(10) (non-symmetric) from AD, and a dead-load variant for comparison.
use super::element::cubic_shape;
use crate::quadrature::GaussLegendre;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// The 5-point Gauss rule with the cubic shape functions at its points, computed once.
fn pressure_points() -> &'static [(f64, [f64; 4], [f64; 4])] {
    static POINTS: std::sync::OnceLock<Vec<(f64, [f64; 4], [f64; 4])>> = std::sync::OnceLock::new();
    POINTS.get_or_init(|| {
        GaussLegendre::<f64>::new(5)
            .expect("the 5-point rule is implemented")
            .points()
            .map(|(xi, w)| {
                let (n, dn) = cubic_shape(xi);
                (w, n, dn)
            })
            .collect()
    })
}

/// Nodal load of a pressure p on the current midsurface (η = 0) of a cubic element:
/// Q_{u_i}, Q_{w_i} = 2π p ∫ φ_i r (−z′, r′) dξ, rotations unloaded. Positive p pushes toward the
/// side to which (−z′, r′) points (for a meridian running from the apex outward: away from the
/// axis' centre of curvature, i.e. internal pressure). Five Gauss points integrate it exactly
/// (degree 3 + 3 + 2 = 8).
pub fn shell_load<F: Float, T: Scalar<F>>(p: F, x: &SVector<T, 12>) -> SVector<T, 12> {
    let mut out = SVector::<T, 12>::zeros();
    for &(w, n, dn) in pressure_points() {
        let (mut r, mut dr, mut dz) = (T::zero(), T::zero(), T::zero());
        for i in 0..4 {
            r += x[3 * i] * F::of(n[i]);
            dr += x[3 * i] * F::of(dn[i]);
            dz += x[3 * i + 1] * F::of(dn[i]);
        }
        let s = r * (F::TWO * F::PI() * p * F::of(w));
        for i in 0..4 {
            out[3 * i] += -dz * s * F::of(n[i]);
            out[3 * i + 1] += dr * s * F::of(n[i]);
        }
    }
    out
}

/// Follower pressure load and its load stiffness ∂Q/∂x by forward AD (non-symmetric): one
/// directional pass with the scalar dual `Dual<F>` per translational dof (Q does not depend on
/// the rotations, whose columns are zero).
pub fn shell_load_and_stiffness<F: Float>(
    p: F,
    x: &SVector<F, 12>,
) -> (SVector<F, 12>, SMatrix<F, 12, 12>) {
    let q = shell_load(p, x);
    let mut l = SMatrix::<F, 12, 12>::zeros();
    for k in (0..12).filter(|k| k % 3 != 2) {
        let xd = SVector::<num_dual::Dual<F>, 12>::from_fn(|i, _| {
            num_dual::Dual::new(x[i], if i == k { F::one() } else { F::zero() })
        });
        let dq = shell_load(p, &xd);
        for i in 0..12 {
            l[(i, k)] = dq[i].eps;
        }
    }
    (q, l)
}
