//! Thin spherical Mooney balloon under internal pressure (closed form).
//!
//! Reference radius R, thickness H, equibiaxial stretch λ₁ = λ₂ = λ, deformed radius r = λR.
//!
//! **Equilibrium.** Cutting the sphere through a great circle, the pressure on the disk πr²
//! balances the tension around its rim 2πr·T: p = 2T/r. With the equibiaxial tension
//! T = (H/λ) ∂W̃/∂λ₁ = 2H(1 − λ⁻⁶)(C₁ + λ²C₂) (see [`crate::exact`]),
//!
//! p(λ) = 2T/(λR) = (4H/R)(1/λ − 1/λ⁷)(C₁ + λ²C₂).
//!
//! **Energy check.** The stored energy is 4πR²H·W(λ) with W(λ) = C₁(2λ² + λ⁻⁴ − 3) +
//! C₂(2λ⁻² + λ⁴ − 3), the enclosed volume V = (4/3)πR³λ³. Stationarity of 4πR²H·W − pV gives
//! p = 4πR²H W′(λ)/(4πR³λ²) = (H/(Rλ²))·4(λ − λ⁻⁵)(C₁ + λ²C₂), the same formula (checked
//! numerically in the tests).
//!
//! **Pressure maximum.** With u = λ² and α = C₂/C₁, dp/dλ = 0 ⇔
//! G(u) = 7 − u³ + α(u⁴ + 5u) = 0 (multiply dp/dλ by λ⁸/C₁). Neo-Hookean: λ = 7^{1/6}. For
//! 0 < α < α_c there is a maximum then a minimum; α_c ≈ 0.21446 solves G = G′ = 0, i.e.
//! u_c³ = 19 + √396, α_c = 3u_c²/(4u_c³ + 5). For α ≥ α_c the pressure rises monotonically.
use super::{check_positive, ExactError, Mooney};

/// Inflation pressure of a thin spherical Mooney balloon at equibiaxial stretch λ:
/// p(λ) = (4H/R)(1/λ − 1/λ⁷)(C₁ + λ²C₂)  (p = 2T/r with r = λR).
pub fn balloon_pressure(c1: f64, c2: f64, radius: f64, thickness: f64, stretch: f64) -> f64 {
    let l = stretch;
    4.0 * thickness / radius * (1.0 / l - 1.0 / l.powi(7)) * (c1 + l * l * c2)
}

/// Stored strain energy of the balloon, 4πR²H·W(λ, λ) (reference volume × energy density).
pub fn balloon_energy(c1: f64, c2: f64, radius: f64, thickness: f64, stretch: f64) -> f64 {
    4.0 * std::f64::consts::PI * radius * radius * thickness * Mooney { c1, c2 }.w(stretch, stretch)
}

/// First local maximum of [`balloon_pressure`]: (stretch λ_max, pressure p(λ_max)).
///
/// λ_max = √u, u the smallest root > 1 of G(u) = 7 − u³ + α(u⁴ + 5u), α = C₂/C₁ (from
/// dp/dλ = 0); neo-Hookean (C₂ = 0): λ_max = 7^{1/6} ≈ 1.3831,
/// p_max = (4HC₁/R)·(6/7)·7^{−1/6}. The root is found by bisection on G, bracketed by 1 and
/// the minimiser of G (G′(u) = −3u² + α(4u³ + 5)).
///
/// If C₂/C₁ ≥ α_c ≈ 0.21446 there is no maximum (p increases monotonically to ∞) and
/// `(f64::INFINITY, f64::INFINITY)` is returned. C₁ ≤ 0, C₂ < 0, R ≤ 0, H ≤ 0 or a non-finite
/// value: [`ExactError::InvalidInput`] naming it.
pub fn balloon_pressure_maximum(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
) -> Result<(f64, f64), ExactError> {
    check_positive("C1", c1)?;
    if !(c2.is_finite() && c2 >= 0.0) {
        return Err(ExactError::InvalidInput {
            name: "C2",
            value: c2,
        });
    }
    check_positive("radius", radius)?;
    check_positive("thickness", thickness)?;
    let alpha = c2 / c1;
    let stretch = if alpha == 0.0 {
        7f64.powf(1.0 / 6.0)
    } else {
        // G(u) > 0 for all u ≥ 1 once α ≥ 1/4 (7 > u³(1 − αu) ≤ 27/(256α³)).
        if alpha >= 0.25 {
            return Ok((f64::INFINITY, f64::INFINITY));
        }
        let g = |u: f64| 7.0 - u.powi(3) + alpha * (u.powi(4) + 5.0 * u);
        let dg = |u: f64| -3.0 * u * u + alpha * (4.0 * u.powi(3) + 5.0);
        // dg(1) = 9α − 3 < 0, dg(1/α) > 0: a single sign change (α < 1/3).
        let u_min = bisect(dg, 1.0, 1.0 / alpha);
        if g(u_min) >= 0.0 {
            return Ok((f64::INFINITY, f64::INFINITY));
        }
        bisect(|u| -g(u), 1.0, u_min).sqrt()
    };
    Ok((
        stretch,
        balloon_pressure(c1, c2, radius, thickness, stretch),
    ))
}

/// Bisection for f(lo) < 0 < f(hi), to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Inflation pressure of a thin spherical balloon of any incompressible W(I₁, I₂) at equibiaxial
/// stretch λ, p(λ) = (4H/R)(1/λ − 1/λ⁷)(W₁ + λ²W₂) with W_k = ∂W/∂I_k at I₁ = 2λ² + λ⁻⁴,
/// I₂ = λ⁴ + 2λ⁻² (for Mooney, W₁ = C₁, W₂ = C₂: [`balloon_pressure`]).
pub fn balloon_pressure_invariants(
    dw: impl Fn(f64, f64) -> (f64, f64),
    radius: f64,
    thickness: f64,
    stretch: f64,
) -> f64 {
    let l = stretch;
    let (w1, w2) = dw(2.0 * l * l + l.powi(-4), l.powi(4) + 2.0 * l.powi(-2));
    4.0 * thickness / radius * (1.0 / l - 1.0 / l.powi(7)) * (w1 + l * l * w2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// p from the closed form equals dE/dV of the stored energy (central differences).
    #[test]
    fn exact_balloon_energy_derivative() {
        let (r, h) = (2.0, 0.05);
        for &(c1, c2) in &[(1.0, 0.0), (1.75, 1.75 / 9.5), (0.7, 0.3)] {
            for &l in &[1.05, 1.38, 2.0, 3.7, 6.0] {
                let d = 1e-5 * l;
                let de = (balloon_energy(c1, c2, r, h, l + d)
                    - balloon_energy(c1, c2, r, h, l - d))
                    / (2.0 * d);
                let dv = 4.0 * PI * r.powi(3) * l * l;
                let p = balloon_pressure(c1, c2, r, h, l);
                assert!(
                    (de / dv - p).abs() < 1e-8 * p,
                    "{c1} {c2} {l}: {} vs {p}",
                    de / dv
                );
                // p = 2T/r with the tension of the module docs
                let t = super::super::mooney_tension(c1, c2, h, l, l);
                assert!((2.0 * t / (l * r) - p).abs() < 1e-13 * p);
            }
        }
    }

    #[test]
    fn exact_balloon_maximum() {
        let (r, h) = (1.0, 0.1);
        // neo-Hookean closed form
        let (l, p) = balloon_pressure_maximum(1.0, 0.0, r, h).unwrap();
        assert!((l - 7f64.powf(1.0 / 6.0)).abs() < 1e-15);
        assert!((p - 0.4 * 6.0 / 7.0 * 7f64.powf(-1.0 / 6.0)).abs() < 1e-15);
        // Mooney: a stationary point that is a local maximum, the first one
        for &alpha in &[1e-8, 0.01, 1.0 / 9.5, 0.2, 0.214] {
            let (l, p) = balloon_pressure_maximum(1.0, alpha, r, h).unwrap();
            assert!(l.is_finite() && l > 1.0, "alpha {alpha}");
            let d = 1e-5;
            let pp = |x: f64| balloon_pressure(1.0, alpha, r, h, x);
            let dp = (pp(l + d) - pp(l - d)) / (2.0 * d);
            assert!(dp.abs() < 1e-8, "alpha {alpha}: dp {dp}");
            assert!(pp(l + 1e-3) < p && pp(l - 1e-3) < p);
            // first: p increases monotonically on (1, l)
            let mut prev = 0.0;
            for i in 1..=200 {
                let x = 1.0 + (l - 1.0) * i as f64 / 200.0;
                assert!(pp(x) >= prev);
                prev = pp(x);
            }
        }
        // critical ratio α_c from G = G' = 0
        let uc = (19.0 + 396f64.sqrt()).cbrt();
        let ac = 3.0 * uc * uc / (4.0 * uc.powi(3) + 5.0);
        assert!((ac - 0.2144).abs() < 1e-4);
        assert!(balloon_pressure_maximum(1.0, ac * (1.0 - 1e-6), r, h)
            .unwrap()
            .0
            .is_finite());
        assert_eq!(
            balloon_pressure_maximum(1.0, ac * (1.0 + 1e-6), r, h),
            Ok((f64::INFINITY, f64::INFINITY))
        );
        assert_eq!(
            balloon_pressure_maximum(1.0, 0.5, r, h).unwrap().0,
            f64::INFINITY
        );
        let (l, p) = balloon_pressure_maximum(1.75, 1.75 / 9.5, 2.54, 0.02).unwrap();
        // bad constants are typed errors naming the parameter
        for (c1, c2, name) in [
            (0.0, 0.1, "C1"),
            (-1.0, 0.1, "C1"),
            (1.0, -0.1, "C2"),
            (1.0, f64::NAN, "C2"),
        ] {
            assert!(matches!(
                balloon_pressure_maximum(c1, c2, r, h),
                Err(ExactError::InvalidInput { name: n, .. }) if n == name
            ));
        }
        // the scenes' balloon (C₂ = C₁/9.5, R = 2.54, H = 0.02): the maximum found by a direct
        // golden-section search of p(λ) on (1, 3), independent of the root-finding above
        let pp = |x: f64| balloon_pressure(1.75, 1.75 / 9.5, 2.54, 0.02, x);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (1.0 + 1e-9, 3.0);
        for _ in 0..120 {
            let (x1, x2) = (b - g * (b - a), a + g * (b - a));
            if pp(x1) < pp(x2) {
                a = x1
            } else {
                b = x2
            }
        }
        let l_search = 0.5 * (a + b);
        // a maximum is flat: λ to √ε relative, p to ε relative
        assert!((l - l_search).abs() < 1e-6 * l, "{l} vs {l_search}");
        assert!(
            (p - pp(l_search)).abs() < 1e-13 * p,
            "{p} vs {}",
            pp(l_search)
        );
        assert!((p - pp(l)).abs() < 1e-15 * p);
    }
}
