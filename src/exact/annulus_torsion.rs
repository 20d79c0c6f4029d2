//! A prestressed flat annulus twisted by a rigid hub: the linear plane-stress answer and the
//! partly wrinkled answer of tension-field theory (the problem of P. Stein and J. M. Hedgepeth,
//! *Analysis of partly wrinkled membranes*, NASA TN D-813, 1961, and of M. M. Mikulas, NASA
//! TN D-2456, 1964). Plain `f64`, independent of the FE code.
//!
//! **Problem.** Annulus a < r < b (thickness h, modulus E, Poisson's ratio ν), uniformly
//! prestressed to N_r = N_θ = N₀ by the radial edge displacements u_r = ε₀r, ε₀ = (1 − ν)N₀/(Eh).
//! With both edges then held radially, the hub (r = a, rigid) is turned by a torque M; the outer
//! edge r = b does not turn. Linear kinematics, Hooke's law in plane stress, small rotation.
//!
//! **Scaling.** x = r/a, β = b/a, τ = M/(2πa²N₀); stress resultants in units of N₀,
//! the radial displacement u = u_r·Eh/(aN₀), the rigid rotation of the circle of radius r
//! ω = (u_θ/r)·Eh/N₀, strains in units of N₀/(Eh). The prestress is u = (1 − ν)x.
//!
//! **Equilibrium** (both zones). Moment balance of the ring between the hub and x, and radial
//! balance of an element:
//!
//! (1) N_rθ = τ/x²,  (2) d(x N_r)/dx − N_θ = 0.
//!
//! **Without wrinkling** ([`AnnulusTorsion::plain`]). Torsion does not couple to the radial
//! problem in linear theory: N_r = N_θ = 1 and the shear strain γ = x dω/dx = 2(1 + ν)N_rθ gives,
//! with ω(β) = 0,
//!
//! (3) ω(x) = (1 + ν)τ(1/β² − 1/x²),  θ = (1 + ν)τ(1 − 1/β²),
//!
//! i.e. θ = M/(4πGh)·(1/a² − 1/b²), G = E/(2(1 + ν)), the textbook annulus-in-torsion result.
//! Its principal resultants are 1 ± τ/x²; the minor one first vanishes at the hub when
//! (4) τ = 1 (the onset, independent of ν and β).
//!
//! **Taut zone** R < x < β (both principal resultants ≥ 0, Lamé's solution):
//!
//! (5) N_r = A + B/x², N_θ = A − B/x², u = (1 − ν)A x − (1 + ν)B/x,
//!     minor resultant n₂ = A − √(B² + τ²)/x², ω from (3).
//!
//! The outer edge u(β) = (1 − ν)β gives (6) A = 1 + kB, k = (1 + ν)/((1 − ν)β²).
//!
//! **Wrinkled zone** 1 < x < R (minor resultant zero): a uniaxial field N = σ n⊗n along
//! n = cos φ e_r + sin φ e_θ, so N_r = σ cos²φ, N_θ = σ sin²φ, N_rθ = σ sin φ cos φ and
//! N_rN_θ = N_rθ². With (1), N_r = τ cot φ/x², N_θ = τ tan φ/x²; (2) becomes, for q = cot²φ,
//! x dq/dx = 2(1 + q), so 1 + q = 1/sin²φ ∝ x²:
//!
//! (7) sin φ = p/x: the tension rays are straight lines tangent to a circle of radius p (≤ 1),
//!
//! (8) N_r = τ√(x² − p²)/(p x²), N_θ = τp/(x²√(x² − p²)), σ = N_r + N_θ = τ/(p√(x² − p²)).
//!
//! (That the rays are straight and tangent to one circle is derived here; p is *not* assumed
//! equal to the hub radius. p = 1 would make N_r(a) = 0, σ unbounded at the hub and, by (10)
//! below, u(1) unbounded: it cannot meet a prescribed finite hub displacement, and indeed the
//! solution below has p < 1 for every τ.)
//!
//! Kinematics of the wrinkled zone: along the ray Hooke's law for uniaxial stress,
//! ε_nn = σ; across it the strain is free, ε_tt = −νσ + w with a wrinkling strain w ≤ 0; the
//! ray-frame shear strain vanishes, ε_nt = 0, since the ray-frame shear stress does and shear is
//! elastic. With ε_r = du/dx, ε_θ = u/x, γ = x dω/dx these two conditions are
//!
//! (9) cos²φ du/dx − sin²φ u/x = σ cos 2φ,  γ = 2 tan φ (σ − u/x),
//!
//! (no singularity at φ = 45°). The first is linear with the homogeneous solution
//! √(x² − p²)/x = cos φ; with u(1) = 1 − ν (the hub held radially)
//!
//! (10) u(x) = (√(x² − p²)/x)·[(1 − ν)/√(1 − p²) + (τ/2p)(ln((x² − p²)/(1 − p²))
//!      − p²(x² − 1)/((x² − p²)(1 − p²)))],
//!
//! and integrating γ/x from (9) (the logarithms cancel in the sum),
//!
//! (11) ω(x) − ω(1) = F(x²) − F(1),  F(s) = pK/s + τ(ln(s − p²) − 1)/(2s),
//!      K = (1 − ν)/√(1 − p²) − (τ/2p)(ln(1 − p²) + p²/(1 − p²)).
//!
//! **Interface x = R.** Unknowns: R, p, A, B (and the hub rotation θ). Conditions: (i) the taut
//! minor resultant vanishes at R, (ii) N_r is continuous (N_rθ is by (1), so N_θ = N_rθ²/N_r is
//! too), (iii) the outer edge (6), (iv) u is continuous at R; ω continuous at R then fixes θ.
//! Write t = cot φ(R) = √(R² − p²)/p and S = AR². (i) and (ii) are S² − B² = τ² and
//! S + B = τt, so
//!
//! (12) S = τ(t + 1/t)/2, B = τ(t − 1/t)/2, A = 1 + kB, R² = S/A, p² = R²/(1 + t²) = τ/(2tA),
//!
//! and (iv) is one scalar equation in t:
//!
//! (13) g(t) = u_w(R) − [(1 − ν)AR − (1 + ν)B/R] = 0  (u_w: the wrinkled u of (10)).
//!
//! p² = τ/(2tA) falls with t; p → 1 at t₁ = τ(1 + k)/(1 + √(1 + kτ²(1 + k))) where g → −∞;
//! where R = 1 the zone is empty and g = (1 + ν)(1 − 1/β²)B, positive for t > 1. The root is
//! bracketed in (t₁, t₋), t₋ = τ(1 + k)/(1 + √(1 − τ²(1 − k²))) the smaller t with R = 1, when
//! that exists (only for 1 < τ < 1/√(1 − k²)), else in (t₁, t_hi) with t_hi doubled until
//! g > 0; bisection. The hub rotation and hub stress are then
//!
//! (14) θ = (1 + ν)τ(1/R² − 1/β²) + F(R²) − F(1),  N_r(a)/N₀ = τ√(1 − p²)/p.
//!
//! As τ → 1⁺: t → 1, B → 0, A → 1, R → 1, p → 1/√2 (rays at 45°, the pure-shear state of the
//! hub at onset) and (14) → (3). The solution is admissible: σ > 0, A > 0 so n₂ grows outward
//! from 0 at R, and the tests check w ≤ 0 throughout the wrinkled zone.
//!
//! **Sign convention.** Stresses follow (1) with N_rθ = +τ/x² > 0; in the same polar frame the
//! rotation field is ω(x) with ω(β) = 0 and ω(1) = −θ (θ > 0 is the magnitude of the hub's
//! rotation, in the sense of the torque acting on it). Reversing M flips N_rθ, ω and φ.
//!
//! **Literature.** The numbers here were *not* checked against the cited reports: no copy of
//! TN D-813 or TN D-2456 could be consulted (a web search found none). The derivation above is
//! self-contained, and the tests check every equation it uses; (7) is the classical geometry of
//! straight tension rays tangent to a circle, here derived rather than assumed.

/// Failures of the annulus-torsion solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TorsionError {
    /// A parameter is out of its admissible range.
    #[error("invalid parameter {name} = {value}")]
    InvalidInput {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The displacement-continuity equation (13) had no bracketed root.
    #[error("no root of the interface condition bracketed for torque ratio {torque_ratio}")]
    NoBracket {
        /// τ = M/(2πa²N₀).
        torque_ratio: f64,
    },
    /// The wrinkled zone would reach the outer edge (possible for ν ≤ 0 or huge τ).
    #[error("the wrinkled zone reaches the outer edge (R/a = {radius_ratio}) at torque ratio {torque_ratio}")]
    WrinkledToEdge {
        /// τ = M/(2πa²N₀).
        torque_ratio: f64,
        /// R/a when the search stopped.
        radius_ratio: f64,
    },
}

/// The annulus: outer-to-hub radius ratio and Poisson's ratio (all else scaled out).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnnulusTorsion {
    /// β = b/a (> 1).
    pub b_over_a: f64,
    /// Poisson's ratio ν, in (−1, ½].
    pub nu: f64,
}

/// Stress resultants at a radius, in units of N₀ (polar components).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stresses {
    /// N_r/N₀.
    pub n_r: f64,
    /// N_θ/N₀.
    pub n_theta: f64,
    /// N_rθ/N₀ = τ/x².
    pub n_rtheta: f64,
}

impl Stresses {
    /// Principal resultants (major, minor).
    pub fn principal(&self) -> (f64, f64) {
        let mean = 0.5 * (self.n_r + self.n_theta);
        let rad = (0.25 * (self.n_r - self.n_theta).powi(2) + self.n_rtheta.powi(2)).sqrt();
        (mean + rad, mean - rad)
    }

    /// Angle φ of the major principal direction from e_r towards e_θ (rad).
    pub fn major_angle(&self) -> f64 {
        0.5 * (2.0 * self.n_rtheta).atan2(self.n_r - self.n_theta)
    }
}

/// Displacements at a radius: u_r·Eh/(aN₀) and the rotation ω = (u_θ/r)·Eh/N₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Displacement {
    /// u_r·Eh/(aN₀) (the prestress (1 − ν)x included).
    pub radial: f64,
    /// ω·Eh/N₀, zero at the outer edge, −θ at the hub (module doc, sign convention).
    pub rotation: f64,
}

/// The wrinkled zone's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wrinkle {
    /// p = ρ/a, radius of the circle the rays are tangent to (7).
    p: f64,
    /// K of (11).
    k: f64,
}

/// The solved state at one torque ratio (plain or tension-field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionField {
    /// The annulus.
    pub annulus: AnnulusTorsion,
    /// τ = M/(2πa²N₀).
    pub torque_ratio: f64,
    /// R/a, outer radius of the wrinkled zone (1: no wrinkled zone).
    pub wrinkle_radius_ratio: f64,
    /// ρ/a, radius of the circle the tension rays are tangent to; `None` without wrinkling.
    pub tangent_radius_ratio: Option<f64>,
    /// Hub rotation θ·Eh/N₀ (magnitude).
    pub hub_rotation_scaled: f64,
    /// N_r(a)/N₀ at the hub.
    pub hub_radial_stress_ratio: f64,
    /// Lamé constant A/N₀ of the taut zone (5).
    pub lame_a: f64,
    /// Lamé constant B/(a²N₀) of the taut zone (5).
    pub lame_b: f64,
    wrinkle: Option<Wrinkle>,
}

/// The interface quantities (12) for a trial t = cot φ(R).
#[derive(Debug, Clone, Copy)]
struct Interface {
    a: f64,
    b: f64,
    r: f64,
    p: f64,
}

/// u(x) of the wrinkled zone (10).
fn wrinkled_radial(nu: f64, tau: f64, p: f64, x: f64) -> f64 {
    let (p2, x2) = (p * p, x * x);
    let c = (x2 - p2).sqrt() / x;
    let bracket = (1.0 - nu) / (1.0 - p2).sqrt()
        + tau / (2.0 * p)
            * (((x2 - 1.0) / (1.0 - p2)).ln_1p() - p2 * (x2 - 1.0) / ((x2 - p2) * (1.0 - p2)));
    c * bracket
}

/// F(s) of (11).
fn rotation_primitive(tau: f64, w: &Wrinkle, s: f64) -> f64 {
    w.p * w.k / s + tau * ((s - w.p * w.p).ln() - 1.0) / (2.0 * s)
}

impl AnnulusTorsion {
    /// The annulus of the issue: b/a = 10, ν = 0.3.
    pub fn standard() -> Self {
        Self {
            b_over_a: 10.0,
            nu: 0.3,
        }
    }

    /// A checked annulus.
    pub fn new(b_over_a: f64, nu: f64) -> Result<Self, TorsionError> {
        let s = Self { b_over_a, nu };
        s.check()?;
        Ok(s)
    }

    fn check(&self) -> Result<(), TorsionError> {
        if !(self.b_over_a.is_finite() && self.b_over_a > 1.0) {
            return Err(TorsionError::InvalidInput {
                name: "b_over_a",
                value: self.b_over_a,
            });
        }
        if !(self.nu > -1.0 && self.nu <= 0.5) {
            return Err(TorsionError::InvalidInput {
                name: "nu",
                value: self.nu,
            });
        }
        Ok(())
    }

    fn check_torque(&self, tau: f64) -> Result<(), TorsionError> {
        self.check()?;
        if !(tau.is_finite() && tau > 0.0) {
            return Err(TorsionError::InvalidInput {
                name: "torque_ratio",
                value: tau,
            });
        }
        Ok(())
    }

    /// k = (1 + ν)/((1 − ν)β²) of (6).
    fn k(&self) -> f64 {
        (1.0 + self.nu) / ((1.0 - self.nu) * self.b_over_a * self.b_over_a)
    }

    /// The torque ratio where wrinkling starts: the plain minor resultant 1 − τ/x² is least at
    /// the hub, so it first vanishes at τ = 1 (4), for every ν and b/a.
    pub fn onset(&self) -> f64 {
        1.0
    }

    /// The linear-elastic answer without wrinkling (3): N_r = N_θ = 1, N_rθ = τ/x²
    /// (compressive minor resultant near the hub for τ > 1).
    pub fn plain(&self, torque_ratio: f64) -> Result<TensionField, TorsionError> {
        self.check_torque(torque_ratio)?;
        let beta = self.b_over_a;
        Ok(TensionField {
            annulus: *self,
            torque_ratio,
            wrinkle_radius_ratio: 1.0,
            tangent_radius_ratio: None,
            hub_rotation_scaled: (1.0 + self.nu) * torque_ratio * (1.0 - 1.0 / (beta * beta)),
            hub_radial_stress_ratio: 1.0,
            lame_a: 1.0,
            lame_b: 0.0,
            wrinkle: None,
        })
    }

    /// (12) for a trial t.
    fn interface(&self, tau: f64, t: f64) -> Interface {
        let s = 0.5 * tau * (t + 1.0 / t);
        let b = 0.5 * tau * (t - 1.0 / t);
        let a = 1.0 + self.k() * b;
        let r = (s / a).sqrt();
        Interface {
            a,
            b,
            r,
            p: (tau / (2.0 * t * a)).sqrt(),
        }
    }

    /// g(t) of (13); −∞ where p ≥ 1 (or A ≤ 0), where the wrinkled zone cannot exist.
    fn residual(&self, tau: f64, t: f64) -> f64 {
        let f = self.interface(tau, t);
        if !(f.a > 0.0 && f.p < 1.0) {
            return f64::NEG_INFINITY;
        }
        let nu = self.nu;
        wrinkled_radial(nu, tau, f.p, f.r) - ((1.0 - nu) * f.a * f.r - (1.0 + nu) * f.b / f.r)
    }

    /// The tension-field (partly wrinkled) answer (module doc, (7)–(14)); below the onset the
    /// plain answer with R/a = 1.
    pub fn wrinkled(&self, torque_ratio: f64) -> Result<TensionField, TorsionError> {
        self.check_torque(torque_ratio)?;
        let tau = torque_ratio;
        if tau <= self.onset() {
            return self.plain(tau);
        }
        let k = self.k();
        let beta = self.b_over_a;
        let t1 = tau * (1.0 + k) / (1.0 + (1.0 + k * tau * tau * (1.0 + k)).sqrt());
        let disc = 1.0 - tau * tau * (1.0 - k * k);
        let mut lo = t1;
        let mut hi = if disc > 0.0 {
            tau * (1.0 + k) / (1.0 + disc.sqrt())
        } else {
            let mut hi = (2.0 * t1).max(1.0);
            let mut found = false;
            for _ in 0..200 {
                if self.residual(tau, hi) > 0.0 {
                    found = true;
                    break;
                }
                let r = self.interface(tau, hi).r;
                if !(r < beta) {
                    return Err(TorsionError::WrinkledToEdge {
                        torque_ratio: tau,
                        radius_ratio: r,
                    });
                }
                lo = hi;
                hi *= 2.0;
            }
            if !found {
                return Err(TorsionError::NoBracket { torque_ratio: tau });
            }
            hi
        };
        if !(hi > lo && self.residual(tau, hi) > 0.0) {
            return Err(TorsionError::NoBracket { torque_ratio: tau });
        }
        for _ in 0..400 {
            let mid = 0.5 * (lo + hi);
            if !(mid > lo && mid < hi) {
                break;
            }
            if self.residual(tau, mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let f = self.interface(tau, 0.5 * (lo + hi));
        if !(f.p < 1.0 && f.a > 0.0 && f.r >= 1.0) {
            return Err(TorsionError::NoBracket { torque_ratio: tau });
        }
        if !(f.r < beta) {
            return Err(TorsionError::WrinkledToEdge {
                torque_ratio: tau,
                radius_ratio: f.r,
            });
        }
        let (nu, p) = (self.nu, f.p);
        let p2 = p * p;
        let w = Wrinkle {
            p,
            k: (1.0 - nu) / (1.0 - p2).sqrt()
                - tau / (2.0 * p) * ((1.0 - p2).ln() + p2 / (1.0 - p2)),
        };
        let zone = rotation_primitive(tau, &w, f.r * f.r) - rotation_primitive(tau, &w, 1.0);
        let theta = (1.0 + nu) * tau * (1.0 / (f.r * f.r) - 1.0 / (beta * beta)) + zone;
        Ok(TensionField {
            annulus: *self,
            torque_ratio: tau,
            wrinkle_radius_ratio: f.r,
            tangent_radius_ratio: Some(p),
            hub_rotation_scaled: theta,
            hub_radial_stress_ratio: tau * (1.0 - p2).sqrt() / p,
            lame_a: f.a,
            lame_b: f.b,
            wrinkle: Some(w),
        })
    }
}

impl TensionField {
    /// Whether x (= r/a) lies in [1, b/a] (with a round-off margin); `InvalidInput` otherwise.
    fn check_radius(&self, x: f64) -> Result<f64, TorsionError> {
        let beta = self.annulus.b_over_a;
        if !(x >= 1.0 - 1e-12 && x <= beta * (1.0 + 1e-12)) {
            return Err(TorsionError::InvalidInput {
                name: "r_over_a",
                value: x,
            });
        }
        Ok(x.clamp(1.0, beta))
    }

    /// The wrinkled zone's constants if x lies in it.
    fn wrinkled_at(&self, x: f64) -> Option<Wrinkle> {
        self.wrinkle.filter(|_| x < self.wrinkle_radius_ratio)
    }

    /// Whether a wrinkled zone exists.
    pub fn is_wrinkled(&self) -> bool {
        self.wrinkle.is_some()
    }

    /// Stress resultants at x = r/a in [1, b/a]: (8) in the wrinkled zone, (5) in the taut one.
    pub fn stresses(&self, r_over_a: f64) -> Result<Stresses, TorsionError> {
        let x = self.check_radius(r_over_a)?;
        let tau = self.torque_ratio;
        let x2 = x * x;
        let n_rtheta = tau / x2;
        Ok(match self.wrinkled_at(x) {
            Some(w) => {
                let c = (x2 - w.p * w.p).sqrt();
                Stresses {
                    n_r: tau * c / (w.p * x2),
                    n_theta: tau * w.p / (x2 * c),
                    n_rtheta,
                }
            }
            None => Stresses {
                n_r: self.lame_a + self.lame_b / x2,
                n_theta: self.lame_a - self.lame_b / x2,
                n_rtheta,
            },
        })
    }

    /// Displacements at x = r/a: (10), (11) in the wrinkled zone, (5), (3) in the taut one.
    pub fn displacement(&self, r_over_a: f64) -> Result<Displacement, TorsionError> {
        let x = self.check_radius(r_over_a)?;
        let AnnulusTorsion { b_over_a: beta, nu } = self.annulus;
        let tau = self.torque_ratio;
        Ok(match self.wrinkled_at(x) {
            Some(w) => Displacement {
                radial: wrinkled_radial(nu, tau, w.p, x),
                rotation: -self.hub_rotation_scaled + rotation_primitive(tau, &w, x * x)
                    - rotation_primitive(tau, &w, 1.0),
            },
            None => Displacement {
                radial: (1.0 - nu) * self.lame_a * x - (1.0 + nu) * self.lame_b / x,
                rotation: (1.0 + nu) * tau * (1.0 / (beta * beta) - 1.0 / (x * x)),
            },
        })
    }

    /// The wrinkling strain w = ε_tt + νσ across the rays (units N₀/(Eh)), ≤ 0 for an admissible
    /// tension field; 0 in the taut zone. From ε_θ = σ sin²φ + ε_tt cos²φ.
    pub fn wrinkling_strain(&self, r_over_a: f64) -> Result<f64, TorsionError> {
        let x = self.check_radius(r_over_a)?;
        let Some(w) = self.wrinkled_at(x) else {
            return Ok(0.0);
        };
        let nu = self.annulus.nu;
        let tau = self.torque_ratio;
        let s2 = (w.p / x).powi(2);
        let sigma = tau / (w.p * (x * x - w.p * w.p).sqrt());
        let eps_theta = wrinkled_radial(nu, tau, w.p, x) / x;
        Ok((eps_theta - sigma * s2) / (1.0 - s2) + nu * sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TAUS: [f64; 4] = [2.0, 5.0, 10.0, 20.0];

    fn solved(tau: f64) -> TensionField {
        AnnulusTorsion::standard().wrinkled(tau).unwrap()
    }

    /// Radii across a zone (open interval).
    fn radii(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
        (1..n).map(move |i| lo + (hi - lo) * i as f64 / n as f64)
    }

    /// The numbers of the issue (visible with `--nocapture`), and their basic shape.
    #[test]
    fn annulus_torsion_table() {
        let an = AnnulusTorsion::standard();
        println!("onset tau = {}", an.onset());
        println!("tau   R/a        rho/a      theta*Eh/N0  plain       Nr(a)/N0   A          B");
        for tau in TAUS {
            let s = an.wrinkled(tau).unwrap();
            let pl = an.plain(tau).unwrap();
            println!(
                "{tau:<5} {:<10.6} {:<10.6} {:<12.6} {:<11.6} {:<10.6} {:<10.6} {:<10.6}",
                s.wrinkle_radius_ratio,
                s.tangent_radius_ratio.unwrap(),
                s.hub_rotation_scaled,
                pl.hub_rotation_scaled,
                s.hub_radial_stress_ratio,
                s.lame_a,
                s.lame_b
            );
            assert!(s.is_wrinkled());
            assert!(s.wrinkle_radius_ratio > 1.0 && s.wrinkle_radius_ratio < an.b_over_a);
            let p = s.tangent_radius_ratio.unwrap();
            assert!(p > 0.0 && p < 1.0);
            // wrinkling softens the hub
            assert!(s.hub_rotation_scaled > pl.hub_rotation_scaled);
            assert!(s.hub_radial_stress_ratio > 1.0);
        }
    }

    /// N_r, N_θ, N_rθ continuous at R; the taut minor resultant is zero there.
    #[test]
    fn annulus_torsion_interface_continuity() {
        for tau in TAUS {
            let s = solved(tau);
            let r = s.wrinkle_radius_ratio;
            let inner = s.stresses(r * (1.0 - 1e-12)).unwrap();
            let outer = s.stresses(r).unwrap();
            let scale = inner.n_r.abs().max(1.0);
            assert!((inner.n_r - outer.n_r).abs() < 1e-9 * scale, "tau {tau}");
            assert!((inner.n_theta - outer.n_theta).abs() < 1e-9 * scale);
            assert!((inner.n_rtheta - outer.n_rtheta).abs() < 1e-9 * scale);
            assert!(outer.principal().1.abs() < 1e-9 * scale);
            let (ui, uo) = (
                s.displacement(r * (1.0 - 1e-12)).unwrap(),
                s.displacement(r).unwrap(),
            );
            assert!((ui.radial - uo.radial).abs() < 1e-8 * uo.radial.abs().max(1.0));
            assert!((ui.rotation - uo.rotation).abs() < 1e-8 * s.hub_rotation_scaled);
        }
    }

    /// Minor resultant zero in the wrinkled zone (with σ > 0), ≥ 0 in the taut zone;
    /// N_rθ x² = τ everywhere; the wrinkling strain ≤ 0 (admissible tension field).
    #[test]
    fn annulus_torsion_principal_resultants() {
        for tau in TAUS {
            let s = solved(tau);
            let (r, beta) = (s.wrinkle_radius_ratio, s.annulus.b_over_a);
            for x in radii(1.0, r, 40).chain([1.0]) {
                let st = s.stresses(x).unwrap();
                let (n1, n2) = st.principal();
                assert!(n1 > 0.0);
                assert!(n2.abs() < 1e-12 * n1, "tau {tau} x {x}: {n2}");
                assert!((st.n_rtheta * x * x - tau).abs() < 1e-12 * tau);
                // the ray angle (7)
                let p = s.tangent_radius_ratio.unwrap();
                assert!((st.major_angle().sin() - p / x).abs() < 1e-10);
                assert!(
                    s.wrinkling_strain(x).unwrap() <= 1e-12 * n1,
                    "tau {tau} x {x}"
                );
            }
            for x in radii(r, beta, 40).chain([beta]) {
                let st = s.stresses(x).unwrap();
                assert!(st.principal().1 >= 0.0, "tau {tau} x {x}");
                assert!((st.n_rtheta * x * x - tau).abs() < 1e-12 * tau);
                assert_eq!(s.wrinkling_strain(x).unwrap(), 0.0);
            }
        }
    }

    /// Radial equilibrium (2) by central differences of the stress functions, both zones.
    #[test]
    fn annulus_torsion_radial_equilibrium() {
        let h = 1e-5;
        for tau in TAUS {
            let s = solved(tau);
            let (r, beta) = (s.wrinkle_radius_ratio, s.annulus.b_over_a);
            let xnr = |x: f64| x * s.stresses(x).unwrap().n_r;
            for x in radii(1.0 + 2.0 * h, r - 2.0 * h, 20).chain(radii(r + 2.0 * h, beta, 20)) {
                let d = (xnr(x + h) - xnr(x - h)) / (2.0 * h);
                let nt = s.stresses(x).unwrap().n_theta;
                assert!((d - nt).abs() < 1e-6 * nt.abs().max(1.0), "tau {tau} x {x}");
            }
        }
    }

    /// Kinematics by differences of the displacement functions: in the wrinkled zone
    /// ε_nn = σ and ε_nt = 0 along the rays; in the taut zone Hooke's law for all three
    /// components. Also the edge conditions u(1) = 1 − ν, u(β) = (1 − ν)β, ω(β) = 0,
    /// ω(1) = −θ.
    #[test]
    fn annulus_torsion_kinematics() {
        let h = 1e-5;
        for tau in TAUS {
            let s = solved(tau);
            let nu = s.annulus.nu;
            let (r, beta) = (s.wrinkle_radius_ratio, s.annulus.b_over_a);
            let d = |x: f64| s.displacement(x).unwrap();
            let strains = |x: f64| {
                let er = (d(x + h).radial - d(x - h).radial) / (2.0 * h);
                let et = d(x).radial / x;
                let g = x * (d(x + h).rotation - d(x - h).rotation) / (2.0 * h);
                (er, et, g)
            };
            let p = s.tangent_radius_ratio.unwrap();
            for x in radii(1.0 + 2.0 * h, r - 2.0 * h, 20) {
                let (er, et, g) = strains(x);
                let (sn, cs) = (p / x, (1.0 - (p / x).powi(2)).sqrt());
                let st = s.stresses(x).unwrap();
                let sigma = st.principal().0;
                let enn = er * cs * cs + et * sn * sn + g * sn * cs;
                let ent = (et - er) * sn * cs + 0.5 * g * (cs * cs - sn * sn);
                let tol = 1e-6 * sigma.max(1.0);
                assert!(
                    (enn - sigma).abs() < tol,
                    "tau {tau} x {x}: {enn} vs {sigma}"
                );
                assert!(ent.abs() < tol, "tau {tau} x {x}: {ent}");
            }
            for x in radii(r + 2.0 * h, beta - 2.0 * h, 20) {
                let (er, et, g) = strains(x);
                let st = s.stresses(x).unwrap();
                let tol = 1e-6 * st.n_r.abs().max(1.0);
                assert!((er - (st.n_r - nu * st.n_theta)).abs() < tol);
                assert!((et - (st.n_theta - nu * st.n_r)).abs() < tol);
                assert!((g - 2.0 * (1.0 + nu) * st.n_rtheta).abs() < tol);
            }
            assert!((d(1.0).radial - (1.0 - nu)).abs() < 1e-12);
            assert!((d(beta).radial - (1.0 - nu) * beta).abs() < 1e-10 * beta);
            assert!(d(beta).rotation.abs() < 1e-12);
            assert!((d(1.0).rotation + s.hub_rotation_scaled).abs() < 1e-12);
        }
    }

    /// The closed form (11) of the wrinkled zone's rotation against Simpson quadrature of
    /// γ/x = 2 tan φ (σ − u/x)/x from (9) and (10).
    #[test]
    fn annulus_torsion_rotation_quadrature() {
        for tau in TAUS {
            let s = solved(tau);
            let (nu, p, r) = (
                s.annulus.nu,
                s.tangent_radius_ratio.unwrap(),
                s.wrinkle_radius_ratio,
            );
            let f = |x: f64| {
                let c = (x * x - p * p).sqrt();
                let sigma = tau / (p * c);
                2.0 * (p / c) * (sigma - wrinkled_radial(nu, tau, p, x) / x) / x
            };
            let n = 2000;
            let h = (r - 1.0) / n as f64;
            let mut sum = f(1.0) + f(r);
            for i in 1..n {
                sum += f(1.0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let quad = sum * h / 3.0;
            let beta = s.annulus.b_over_a;
            let theta = (1.0 + nu) * tau * (1.0 / (r * r) - 1.0 / (beta * beta)) + quad;
            assert!(
                (theta - s.hub_rotation_scaled).abs() < 1e-8 * theta,
                "tau {tau}: {theta} vs {}",
                s.hub_rotation_scaled
            );
        }
    }

    /// The plain θ against θ = M/(4πGh)(1/a² − 1/b²) in dimensional form, and the onset: the
    /// plain minor resultant first vanishes at the hub at τ = 1.
    #[test]
    fn annulus_torsion_plain_and_onset() {
        use std::f64::consts::PI;
        let an = AnnulusTorsion::new(10.0, 0.3).unwrap();
        let (e, h, a, n0) = (3.0e9, 5.0e-5, 0.02, 15.0);
        let b = an.b_over_a * a;
        let g = e / (2.0 * (1.0 + an.nu));
        for tau in [0.5, 1.0, 2.0, 7.0] {
            let m = tau * 2.0 * PI * a * a * n0;
            let theta = m / (4.0 * PI * g * h) * (1.0 / (a * a) - 1.0 / (b * b));
            let pl = an.plain(tau).unwrap();
            assert!(
                (pl.hub_rotation_scaled - theta * e * h / n0).abs() < 1e-12 * theta * e * h / n0
            );
            // ω(1) = −θ and the uniform radial state
            let st = pl.stresses(3.0).unwrap();
            assert_eq!((st.n_r, st.n_theta), (1.0, 1.0));
            assert!(
                (pl.displacement(1.0).unwrap().rotation + pl.hub_rotation_scaled).abs() < 1e-12
            );
        }
        let t0 = an.onset();
        let minor = |tau: f64, x: f64| an.plain(tau).unwrap().stresses(x).unwrap().principal().1;
        assert!(minor(t0, 1.0).abs() < 1e-12);
        for x in radii(1.0, 10.0, 30) {
            assert!(minor(t0, x) > 0.0);
        }
        assert!(minor(t0 * (1.0 + 1e-6), 1.0) < 0.0);
        // below the onset the tension-field answer is the plain one
        for tau in [0.3, 1.0] {
            assert_eq!(an.wrinkled(tau).unwrap(), an.plain(tau).unwrap());
        }
    }

    /// τ → onset⁺: R/a → 1, ρ/a → 1/√2, and θ, N_r(a) → the plain answer.
    #[test]
    fn annulus_torsion_onset_limit() {
        let an = AnnulusTorsion::standard();
        let mut last_gap = f64::INFINITY;
        for eps in [1e-2, 1e-3, 1e-5, 1e-7] {
            let tau = an.onset() * (1.0 + eps);
            let s = an.wrinkled(tau).unwrap();
            let pl = an.plain(tau).unwrap();
            let gap = s.wrinkle_radius_ratio - 1.0;
            assert!(gap > 0.0 && gap < last_gap && gap < eps, "eps {eps}: {gap}");
            last_gap = gap;
            let p = s.tangent_radius_ratio.unwrap();
            assert!((p - 0.5f64.sqrt()).abs() < 2.0 * eps, "eps {eps}: {p}");
            let dth = (s.hub_rotation_scaled - pl.hub_rotation_scaled) / pl.hub_rotation_scaled;
            assert!(dth > -1e-12 && dth < 10.0 * eps, "eps {eps}: {dth}");
            assert!((s.hub_radial_stress_ratio - 1.0).abs() < 10.0 * eps);
        }
    }

    /// R/a, θ and N_r(a) rise with τ; other annuli solve too; ν < 0 on a narrow annulus can
    /// wrinkle to the edge (typed error or a valid state, never a panic).
    #[test]
    fn annulus_torsion_monotonic_and_other_annuli() {
        let an = AnnulusTorsion::standard();
        let mut prev = an.wrinkled(1.0).unwrap();
        for i in 1..=120 {
            let tau = 1.0 + 0.25 * i as f64;
            let s = an.wrinkled(tau).unwrap();
            assert!(
                s.wrinkle_radius_ratio > prev.wrinkle_radius_ratio,
                "tau {tau}"
            );
            assert!(s.hub_rotation_scaled > prev.hub_rotation_scaled);
            assert!(s.hub_radial_stress_ratio > prev.hub_radial_stress_ratio);
            prev = s;
        }
        for (beta, nu) in [(2.0, 0.5), (50.0, 0.0), (4.0, -0.5), (10.0, 0.3)] {
            let an = AnnulusTorsion::new(beta, nu).unwrap();
            for tau in [1.0 + 1e-4, 1.5, 3.0, 6.0] {
                match an.wrinkled(tau) {
                    Ok(s) => {
                        let r = s.wrinkle_radius_ratio;
                        assert!(r > 1.0 && r < beta);
                        let inner = s.stresses(r * (1.0 - 1e-12)).unwrap();
                        let outer = s.stresses(r).unwrap();
                        assert!((inner.n_r - outer.n_r).abs() < 1e-8 * outer.n_r);
                        let du = s.displacement(r * (1.0 - 1e-12)).unwrap().radial
                            - s.displacement(r).unwrap().radial;
                        assert!(du.abs() < 1e-7 * outer.n_r.max(1.0), "{beta} {nu} {tau}");
                        assert!(s.displacement(beta).unwrap().rotation.abs() < 1e-12);
                    }
                    Err(e) => assert!(matches!(e, TorsionError::WrinkledToEdge { .. })),
                }
            }
        }
    }

    /// Bad input is a typed error.
    #[test]
    fn annulus_torsion_errors() {
        let an = AnnulusTorsion::standard();
        for tau in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                an.wrinkled(tau),
                Err(TorsionError::InvalidInput {
                    name: "torque_ratio",
                    ..
                })
            ));
            assert!(an.plain(tau).is_err());
        }
        assert!(matches!(
            AnnulusTorsion::new(1.0, 0.3),
            Err(TorsionError::InvalidInput {
                name: "b_over_a",
                ..
            })
        ));
        for nu in [-1.0, 0.51, f64::NAN] {
            assert!(matches!(
                AnnulusTorsion::new(10.0, nu),
                Err(TorsionError::InvalidInput { name: "nu", .. })
            ));
        }
        let bad = AnnulusTorsion {
            b_over_a: 0.5,
            nu: 0.3,
        };
        assert!(bad.wrinkled(2.0).is_err());
        let s = an.wrinkled(5.0).unwrap();
        assert!(matches!(
            s.stresses(0.9),
            Err(TorsionError::InvalidInput {
                name: "r_over_a",
                ..
            })
        ));
        assert!(s.displacement(10.5).is_err());
    }
}
