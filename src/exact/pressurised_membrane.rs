//! Small-strain (Föppl) membranes under uniform pressure: the reference curves of Oden & Kubitza
//! Fig. 8 (§6.2), w₀ = C a (p a / E h)^{1/3} for the centre deflection, a the half side of the
//! square or the radius of the circle.
//!
//! Both are solutions of Föppl's membrane equations (the von Kármán plate equations without
//! bending): in-plane strains ε = ∇ˢu + ½∇w⊗∇w, plane-stress Hooke, transverse equilibrium
//! N : ∇∇w + p = 0, edges fixed (u = w = 0).
//! - [`foppl_square_coefficient`]: Föppl's energy (Ritz) method with one term per field, as in
//!   Timoshenko & Woinowsky-Krieger §97 for a square of side 2a:
//!   w = w₀ cos(πx/2a) cos(πy/2a), u = c sin(πx/a) cos(πy/2a), v = c sin(πy/a) cos(πx/2a).
//!   The membrane energy is U = Eh/(2(1−ν²)) ∫ (ε_x² + ε_y² + 2νε_xε_y + ½(1−ν)γ²) =
//!   A c² + B c w₀² + D w₀⁴ (the integrals are taken numerically here, not copied); minimising
//!   over c gives U = k w₀⁴ Eh/(2(1−ν²)a²), k = D − B²/4A, and over w₀ against the work
//!   p w₀ (4a/π)²: C = (8(1 − ν²)/(π² k))^{1/3}. A one-term Ritz solution is too stiff: C is a
//!   lower bound of the true coefficient, which the converged finite-element path gives.
//! - [`hencky_circle`]: Hencky's exact solution for the clamped circular membrane (1915), by
//!   shooting rather than from his series (whose published constants carry known errors, corrected
//!   by Chien and by Campbell). With N_r = (E h p² a²)^{1/3} n(ρ), ρ = r/a, equilibrium and
//!   compatibility reduce to n'' + 3n'/ρ + 1/(8n²) = 0, n'(0) = 0, and u(a) = 0 is
//!   (1 − ν) n(1) + n'(1) = 0; then w₀ = a (pa/Eh)^{1/3} ∫₀¹ ρ/(2n) dρ.
use super::ExactError;

/// Composite Gauss–Legendre nodes and weights on [−1, 1] (`panels` × 6 points).
fn quadrature(panels: usize) -> Vec<(f64, f64)> {
    let g =
        crate::quadrature::GaussLegendre::<f64>::new(6).expect("the 6-point rule is implemented");
    let h = 2.0 / panels as f64;
    let mut out = Vec::with_capacity(6 * panels);
    for k in 0..panels {
        let mid = -1.0 + h * (k as f64 + 0.5);
        for (x, w) in g.points() {
            out.push((mid + 0.5 * h * x, 0.5 * h * w));
        }
    }
    out
}

/// Föppl's one-term energy solution for the square membrane of side 2a: C(ν) in
/// w₀ = C a (pa/Eh)^{1/3} (see the module doc). ν ∈ (−1, ½).
pub fn foppl_square_coefficient(nu: f64) -> Result<f64, ExactError> {
    if !(nu > -1.0 && nu < 0.5) {
        return Err(ExactError::InvalidInput {
            name: "nu",
            value: nu,
        });
    }
    use std::f64::consts::PI;
    let q = quadrature(16);
    // energy density of strains (εx, εy, γ) without the factor Eh/(2(1−ν²))
    let dens = |ex: f64, ey: f64, g: f64| {
        ex * ex + ey * ey + 2.0 * nu * ex * ey + 0.5 * (1.0 - nu) * g * g
    };
    let (mut a, mut b, mut d) = (0.0, 0.0, 0.0);
    for &(x, wx) in &q {
        for &(y, wy) in &q {
            let w = wx * wy;
            let (sx, cx, sy, cy) = (
                (PI * x / 2.0).sin(),
                (PI * x / 2.0).cos(),
                (PI * y / 2.0).sin(),
                (PI * y / 2.0).cos(),
            );
            let (w_x, w_y) = (-PI / 2.0 * sx * cy, -PI / 2.0 * cx * sy);
            let u_x = PI * (PI * x).cos() * cy;
            let u_y = -PI / 2.0 * (PI * x).sin() * sy;
            let v_y = PI * (PI * y).cos() * cx;
            let v_x = -PI / 2.0 * (PI * y).sin() * sx;
            // linear part (c = 1, w₀ = 0) and quadratic part (c = 0, w₀ = 1)
            let (l1, l2, l3) = (u_x, v_y, u_y + v_x);
            let (n1, n2, n3) = (0.5 * w_x * w_x, 0.5 * w_y * w_y, w_x * w_y);
            let ll = dens(l1, l2, l3);
            let nn = dens(n1, n2, n3);
            let both = dens(l1 + n1, l2 + n2, l3 + n3);
            a += w * ll;
            d += w * nn;
            b += w * (both - ll - nn);
        }
    }
    let k = d - b * b / (4.0 * a);
    Ok((8.0 * (1.0 - nu * nu) / (PI * PI * k)).cbrt())
}

/// Hencky's clamped circular membrane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HenckyCircle {
    /// C in w₀ = C a (pa/Eh)^{1/3}.
    pub deflection: f64,
    /// n(0): the centre stress σ = n(0) (E p² a² / h²)^{1/3}.
    pub centre_stress: f64,
    /// n(1): the radial edge stress coefficient.
    pub edge_stress: f64,
}

/// Integrate n'' = −3n'/ρ − 1/(8n²) from the centre with n(0) = n0; returns (n(1), n'(1), ∫ρ/2n)
/// or None if n reaches zero.
fn shoot(n0: f64, steps: usize) -> Option<(f64, f64, f64)> {
    let rho0 = 1e-6;
    let mut y = [
        n0 - rho0 * rho0 / (64.0 * n0 * n0),
        -rho0 / (32.0 * n0 * n0),
        rho0 * rho0 / (4.0 * n0),
    ];
    let rhs = |r: f64, y: &[f64; 3]| {
        [
            y[1],
            -3.0 * y[1] / r - 1.0 / (8.0 * y[0] * y[0]),
            r / (2.0 * y[0]),
        ]
    };
    let h = (1.0 - rho0) / steps as f64;
    for i in 0..steps {
        let r = rho0 + h * i as f64;
        let k1 = rhs(r, &y);
        let add = |y: &[f64; 3], k: &[f64; 3], s: f64| {
            [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]]
        };
        let k2 = rhs(r + h / 2.0, &add(&y, &k1, h / 2.0));
        let k3 = rhs(r + h / 2.0, &add(&y, &k2, h / 2.0));
        let k4 = rhs(r + h, &add(&y, &k3, h));
        for j in 0..3 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        if !(y[0] > 0.0) {
            return None;
        }
    }
    Some((y[0], y[1], y[2]))
}

/// Hencky's solution for Poisson's ratio ν ∈ (−1, ½), by shooting on n(0) (bisection to round-off,
/// RK4 with 4000 steps: coefficients to ~1e-10).
pub fn hencky_circle(nu: f64) -> Result<HenckyCircle, ExactError> {
    if !(nu > -1.0 && nu < 0.5) {
        return Err(ExactError::InvalidInput {
            name: "nu",
            value: nu,
        });
    }
    let steps = 4000;
    let g = |n0: f64| shoot(n0, steps).map(|(n, dn, _)| (1.0 - nu) * n + dn);
    // g < 0 (or n hits zero) for small n0, g > 0 for large n0
    let (mut lo, mut hi) = (0.01, 10.0);
    if g(hi).is_none_or(|v| v <= 0.0) {
        return Err(ExactError::InvalidInput {
            name: "nu",
            value: nu,
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        match g(mid) {
            Some(v) if v > 0.0 => hi = mid,
            _ => lo = mid,
        }
        if hi - lo < 1e-15 * hi {
            break;
        }
    }
    let (n1, _, integral) = shoot(hi, steps).expect("bracketed");
    Ok(HenckyCircle {
        deflection: integral,
        centre_stress: hi,
        edge_stress: n1,
    })
}
