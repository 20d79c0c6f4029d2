//! Gauss–Legendre quadrature: the crate's one rule, generic over the stored scalar.
//!
//! The n-point rule on [−1, 1] integrates ∫₋₁¹ p(ξ) dξ = Σᵢ wᵢ p(ξᵢ) exactly for every polynomial p
//! of degree ≤ 2n − 1. The nodes ξᵢ are the roots of the Legendre polynomial Pₙ and the weights
//! wᵢ = 2 / ((1 − ξᵢ²) Pₙ′(ξᵢ)²). For n ≤ 3 they are the closed forms (ξ = 0, w = 2; ξ = ±1/√3,
//! w = 1; ξ ∈ {0, ±√(3/5)}, w ∈ {8/9, 5/9}); above, Newton's method on Pₙ (three-term recurrence
//! (k + 1)P_{k+1} = (2k + 1)ξP_k − kP_{k−1}, Pₙ′ = n(ξPₙ − P_{n−1})/(ξ² − 1)) from Tricomi's guess
//! ξ ≈ cos(π(i + ¾)/(n + ½)) converges to full f64 accuracy. The rule is computed in f64, made exactly
//! symmetric (ξ_{n−1−i} = −ξᵢ, w_{n−1−i} = wᵢ, a middle node exactly 0) and rounded once to `F`.
//! Nodes are in ascending order.
//!
//! Rules of 1 … [`MAX_POINTS`] points are implemented; anything else is a typed [`GaussRuleError`],
//! never a silent fallback.
use crate::scalar::Float;

/// Largest number of points of an implemented rule.
pub const MAX_POINTS: usize = 32;

/// A Gauss–Legendre rule outside 1 … [`MAX_POINTS`] points was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("Gauss–Legendre rule with {points} points: 1 … {MAX_POINTS} are implemented")]
pub struct GaussRuleError {
    /// The number of points asked for.
    pub points: usize,
}

/// The n-point Gauss–Legendre rule on [−1, 1], stored in fixed arrays (no allocation; `Copy`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussLegendre<F> {
    n: usize,
    x: [F; MAX_POINTS],
    w: [F; MAX_POINTS],
}

/// The n-point rule on [−1, 1] (see [`GaussLegendre::new`]).
pub fn gauss_legendre<F: Float>(n: usize) -> Result<GaussLegendre<F>, GaussRuleError> {
    GaussLegendre::new(n)
}

/// The n-point rule in f64 for any n ≥ 1, as (ξᵢ, wᵢ) pairs on [−1, 1] (ascending): for the
/// reference solutions in `exact` whose spectral quadratures need more points than the fixed
/// [`GaussLegendre`] holds. The same nodes and weights as [`gauss_legendre`] for n ≤ [`MAX_POINTS`].
pub fn gauss_legendre_f64(n: usize) -> Result<Vec<(f64, f64)>, GaussRuleError> {
    if n == 0 {
        return Err(GaussRuleError { points: n });
    }
    let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
    rule_into(n, &mut x, &mut w);
    Ok(x.into_iter().zip(w).collect())
}

/// Nodes and weights in f64, ascending and exactly symmetric.
fn rule_f64(n: usize) -> ([f64; MAX_POINTS], [f64; MAX_POINTS]) {
    let (mut x, mut w) = ([0.0f64; MAX_POINTS], [0.0f64; MAX_POINTS]);
    rule_into(n, &mut x, &mut w);
    (x, w)
}

/// The n-point rule written into the first n entries of `x` and `w`.
fn rule_into(n: usize, x: &mut [f64], w: &mut [f64]) {
    match n {
        1 => w[0] = 2.0,
        2 => {
            let a = 1.0 / 3f64.sqrt();
            (x[0], x[1], w[0], w[1]) = (-a, a, 1.0, 1.0);
        }
        3 => {
            let a = 0.6f64.sqrt();
            (x[0], x[1], x[2]) = (-a, 0.0, a);
            (w[0], w[1], w[2]) = (5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0);
        }
        _ => {
            // P_n(ξ) and P_n′(ξ) by the three-term recurrence
            let legendre = |xi: f64| {
                let (mut p0, mut p1) = (1.0f64, xi);
                for k in 2..=n {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * xi * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                (p1, n as f64 * (xi * p1 - p0) / (xi * xi - 1.0))
            };
            // the positive roots (i < n/2, Tricomi's guess, descending) and their mirror images
            for i in 0..n / 2 {
                let mut xi = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                for _ in 0..100 {
                    let (p, dp) = legendre(xi);
                    let dx = p / dp;
                    xi -= dx;
                    if dx.abs() <= 1e-16 {
                        break;
                    }
                }
                let (_, dp) = legendre(xi);
                let wi = 2.0 / ((1.0 - xi * xi) * dp * dp);
                (x[n - 1 - i], w[n - 1 - i]) = (xi, wi);
                (x[i], w[i]) = (-xi, wi);
            }
            if n % 2 == 1 {
                let (_, dp) = legendre(0.0);
                (x[n / 2], w[n / 2]) = (0.0, 2.0 / (dp * dp));
            }
        }
    }
}

impl<F: Float> GaussLegendre<F> {
    /// The n-point rule, 1 ≤ n ≤ [`MAX_POINTS`]; exact for polynomials of degree ≤ 2n − 1.
    pub fn new(n: usize) -> Result<Self, GaussRuleError> {
        if !(1..=MAX_POINTS).contains(&n) {
            return Err(GaussRuleError { points: n });
        }
        let (x, w) = rule_f64(n);
        Ok(Self {
            n,
            x: x.map(F::of),
            w: w.map(F::of),
        })
    }

    /// Number of points n.
    #[allow(clippy::len_without_is_empty)] // a rule has at least one point
    pub fn len(&self) -> usize {
        self.n
    }

    /// The nodes ξᵢ (ascending).
    pub fn nodes(&self) -> &[F] {
        &self.x[..self.n]
    }

    /// The weights wᵢ (they sum to 2).
    pub fn weights(&self) -> &[F] {
        &self.w[..self.n]
    }

    /// The pairs (ξᵢ, wᵢ) on [−1, 1].
    pub fn points(&self) -> impl Iterator<Item = (F, F)> + '_ {
        self.nodes()
            .iter()
            .copied()
            .zip(self.weights().iter().copied())
    }

    /// The rule mapped to [a, b]: x = (a + b)/2 + (b − a)/2 ξ, weight (b − a)/2 w.
    pub fn on(&self, a: F, b: F) -> impl Iterator<Item = (F, F)> + '_ {
        let (c, r) = ((a + b) * F::HALF, (b - a) * F::HALF);
        self.points().map(move |(x, w)| (c + r * x, r * w))
    }

    /// ∫_a^b f(x) dx by the rule.
    pub fn integrate(&self, a: F, b: F, f: impl Fn(F) -> F) -> F {
        self.on(a, b).fold(F::zero(), |s, (x, w)| s + w * f(x))
    }
}

/// The rule of `N` points on [0, 1] as a fixed array (x = (1 + ξ)/2, weight w/2), for kernels
/// whose rule is fixed at compile time (the 2-point rule of the frustum, Oden & Kubitza §4).
/// `N` outside 1 … [`MAX_POINTS`] does not compile.
pub fn unit_rule<F: Float, const N: usize>() -> [(F, F); N] {
    const {
        assert!(
            N >= 1 && N <= MAX_POINTS,
            "unit_rule: 1 … MAX_POINTS points"
        )
    };
    let (x, w) = rule_f64(N);
    std::array::from_fn(|i| (F::of(0.5 + 0.5 * x[i]), F::of(0.5 * w[i])))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ wᵢ ξᵢᵏ = ∫₋₁¹ ξᵏ dξ = 2/(k + 1) (k even), 0 (k odd), for every k ≤ 2n − 1, in f64 and
    /// f32; and the rule is not exact at degree 2n (so the test could fail).
    #[test]
    fn exact_for_polynomials_of_degree_2n_minus_1() {
        for n in 1..=MAX_POINTS {
            let g = gauss_legendre::<f64>(n).unwrap();
            let g32 = gauss_legendre::<f32>(n).unwrap();
            assert_eq!(g.len(), n);
            for k in 0..=2 * n {
                let num: f64 = g.points().map(|(x, w)| w * x.powi(k as i32)).sum();
                let num32: f32 = g32.points().map(|(x, w)| w * x.powi(k as i32)).sum();
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                if k < 2 * n {
                    assert!(
                        (num - exact).abs() < 4e-15,
                        "n {n}, ξ^{k}: {num} vs {exact}"
                    );
                    assert!((num32 as f64 - exact).abs() < 2e-6, "f32 n {n}, ξ^{k}");
                } else if n <= 12 {
                    // degree 2n is not integrated exactly: the error of ξ^(2n) is
                    // E_n = 2^(2n+1)(n!)⁴ / ((2n+1)((2n)!)²) = 2^(2n+1) / ((2n+1) C(2n,n)²)
                    let binom = (1..=n).fold(1.0f64, |b, j| b * (n + j) as f64 / j as f64);
                    let e_n = 2f64.powi(2 * n as i32 + 1) / ((2 * n + 1) as f64 * binom * binom);
                    assert!(e_n > 1e-10, "n {n}: E_n = {e_n:e}");
                    assert!(
                        (exact - num - e_n).abs() < 1e-14,
                        "n {n}: error {} vs E_n {e_n:e}",
                        exact - num
                    );
                }
            }
            // ascending, symmetric, inside (−1, 1), positive weights
            let x = g.nodes();
            assert!(x.windows(2).all(|p| p[0] < p[1]));
            assert!((0..n).all(|i| x[i] == -x[n - 1 - i] && x[i].abs() < 1.0));
            assert!(g.weights().iter().all(|&w| w > 0.0));
        }
    }

    #[test]
    fn closed_forms_and_newton_agree_and_mapped_rules_integrate() {
        let g = gauss_legendre::<f64>(2).unwrap();
        assert!((g.nodes()[1] - 1.0 / 3f64.sqrt()).abs() < 1e-16 && g.weights()[0] == 1.0);
        // 10-point rule against the tabulated (Abramowitz & Stegun 25.4) largest node and weight
        let g = gauss_legendre::<f64>(10).unwrap();
        assert!((g.nodes()[9] - 0.973_906_528_517_171_7).abs() < 1e-15);
        assert!((g.weights()[9] - 0.066_671_344_308_688_1).abs() < 1e-15);
        // ∫₁³ x⁵ dx = (3⁶ − 1)/6 with 3 points (degree 5 ≤ 2·3 − 1)
        let g = gauss_legendre::<f64>(3).unwrap();
        assert!((g.integrate(1.0, 3.0, |x| x.powi(5)) - 728.0 / 6.0).abs() < 1e-12);
        // the unit rule: ∫₀¹ x³ dx = 1/4 with 2 points
        let u = unit_rule::<f64, 2>();
        assert!((u.iter().map(|&(x, w)| w * x.powi(3)).sum::<f64>() - 0.25).abs() < 1e-16);
    }

    #[test]
    fn rules_outside_the_implemented_range_are_typed_errors() {
        for n in [0, MAX_POINTS + 1, 1000] {
            assert_eq!(
                gauss_legendre::<f64>(n).err(),
                Some(GaussRuleError { points: n })
            );
        }
    }

    /// The unbounded f64 rule equals the fixed one where both exist, and beyond 32 points still
    /// integrates ξᵏ exactly to degree 2n − 1 (n = 60: k ≤ 119, to 1e-13).
    #[test]
    fn unbounded_rule_matches_the_fixed_one_and_stays_exact_beyond_it() {
        for n in 1..=MAX_POINTS {
            let fixed = gauss_legendre::<f64>(n).unwrap();
            let any = gauss_legendre_f64(n).unwrap();
            assert!(any.iter().copied().eq(fixed.points()), "n = {n}");
        }
        let rule = gauss_legendre_f64(60).unwrap();
        for k in 0..120 {
            let sum: f64 = rule.iter().map(|(x, w)| w * x.powi(k)).sum();
            let exact = if k % 2 == 0 {
                2.0 / (k as f64 + 1.0)
            } else {
                0.0
            };
            assert!(
                (sum - exact).abs() < 1e-13,
                "k = {k}: {sum} against {exact}"
            );
        }
        assert_eq!(gauss_legendre_f64(0), Err(GaussRuleError { points: 0 }));
    }
}
