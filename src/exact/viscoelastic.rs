//! Exact closed-form linear viscoelasticity for a Prony-series (generalised Maxwell) solid,
//! in plain `f64`.
//!
//! Nothing here uses the material or finite-element code of the crate: these are the
//! references against which a recursive (Taylor–Pister–Goudreau) time-stepping
//! implementation is checked.
//!
//! # Relaxation modulus
//!
//! E(t) = E_∞ + Σᵢ Eᵢ exp(−t/τᵢ),  E_∞ ≥ 0, Eᵢ > 0, τᵢ > 0 distinct,
//!
//! so E(0) = E_∞ + ΣEᵢ (instantaneous) and E(∞) = E_∞ (equilibrium). E_∞ = 0 is a fluid
//! (a parallel set of Maxwell elements); E_∞ > 0 a solid.
//!
//! # 1-D stress response
//!
//! Uniaxial stress for a strain history ε(s), ε = 0 for s < 0 (Boltzmann superposition,
//! a Stieltjes integral, so strain jumps are included):
//!
//! σ(t) = ∫_{0⁻}^{t} E(t − s) dε(s).
//!
//! With F(u) = ∫₀^u E(v) dv = E_∞u + Σᵢ Eᵢτᵢ(1 − exp(−u/τᵢ)) every piecewise-linear history
//! has a closed-form response (see [`PronySeries::stress_piecewise_linear`]).
//!
//! # Creep compliance by exact interconversion
//!
//! The creep compliance J is defined by ε(t) = ∫ J(t − s) dσ(s); in the Laplace domain
//! (f̄(s) = ∫₀^∞ f(t)e^{−st} dt) the two are related by s Ē(s) · s J̄(s) = 1. Here
//!
//! Ê(s) := sĒ(s) = E_∞ + Σᵢ Eᵢ s/(s + 1/τᵢ),  Ê′(s) = Σᵢ (Eᵢ/τᵢ)/(s + 1/τᵢ)² > 0.
//!
//! Ê increases strictly between its poles −1/τᵢ, from −∞ to +∞, so it has exactly one root
//! strictly between consecutive poles; on (−1/τ_max, 0] it rises from −∞ to Ê(0) = E_∞, so
//! for a solid there is one more root in (−1/τ_max, 0), and for a fluid that root is s = 0;
//! on (−∞, −1/τ_min) it is > E(0) > 0. The roots sⱼ < 0 (the *retardation* rates) therefore
//! interlace the poles, and ρⱼ = −1/sⱼ are the retardation times. They are found here by
//! bisection on each bracket after multiplying Ê by the linear factors of its two bracketing
//! poles (so the bracketing function is finite, with opposite signs at the bracket ends).
//!
//! J̄(s) = 1/(s Ê(s)) then has simple poles at the sⱼ with residues 1/(sⱼÊ′(sⱼ)) and
//!
//! * solid (E_∞ > 0): a simple pole at 0 with residue 1/E_∞,
//! * fluid (E_∞ = 0): Ê(s) = sG(s), G(s) = Σᵢ Eᵢ/(s + 1/τᵢ), a double pole at 0 giving
//!   t/η + Σᵢ Eᵢτᵢ² / η² with the zero-rate viscosity η = G(0) = Σᵢ Eᵢτᵢ,
//!
//! so that (J_∞ = 1/E_∞ for a solid)
//!
//! J(t) = J₀ + Σⱼ Jⱼ (1 − exp(−t/ρⱼ)) [+ t/η for a fluid],
//! J₀ = 1/E(0),  Jⱼ = −1/(sⱼÊ′(sⱼ)) = ρⱼ/Ê′(−1/ρⱼ) > 0.
//!
//! (J₀ = J(0) follows from the initial-value theorem: sJ̄(s) → 1/E(0) as s → ∞.)
//!
//! # Data
//!
//! [`PronySeries::larsen_popov_pmma`] is the four-term PMMA series of Larsen & Popov (1974).

/// Invalid Prony data, strain history or load fraction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ViscoError {
    /// E_∞ is negative or not finite.
    #[error("equilibrium modulus E_inf = {value} must be finite and >= 0")]
    InvalidEquilibriumModulus {
        /// Offending value.
        value: f64,
    },
    /// A term modulus Eᵢ is non-positive or not finite.
    #[error("Prony modulus E_{index} = {value} must be finite and > 0")]
    InvalidModulus {
        /// Index of the term (as given).
        index: usize,
        /// Offending value.
        value: f64,
    },
    /// A relaxation time τᵢ is non-positive or not finite.
    #[error("relaxation time tau_{index} = {value} must be finite and > 0")]
    InvalidRelaxationTime {
        /// Index of the term (as given).
        index: usize,
        /// Offending value.
        value: f64,
    },
    /// Two relaxation times coincide (relative difference ≤ 1e-12).
    #[error("relaxation times tau_{first} and tau_{second} coincide ({tau})")]
    DuplicateRelaxationTime {
        /// Index of the first term.
        first: usize,
        /// Index of the second term.
        second: usize,
        /// The repeated time.
        tau: f64,
    },
    /// E_∞ = 0 and no terms: E(t) ≡ 0.
    #[error("zero relaxation modulus (E_inf = 0 and no Prony terms)")]
    ZeroModulus,
    /// A strain-history point is not finite or its time is smaller than the previous one.
    #[error("strain history point {index} = ({time}, {strain}) is not finite or not ordered")]
    InvalidHistory {
        /// Index of the offending point.
        index: usize,
        /// Its time.
        time: f64,
        /// Its strain.
        strain: f64,
    },
    /// A load fraction outside (0, 1].
    #[error("load fraction {value} must be in (0, 1]")]
    InvalidLoadFraction {
        /// Offending value.
        value: f64,
    },
}

/// Prony-series relaxation modulus E(t) = E_∞ + Σᵢ Eᵢ exp(−t/τᵢ) (validated data).
#[derive(Debug, Clone, PartialEq)]
pub struct PronySeries {
    e_inf: f64,
    terms: Vec<(f64, f64)>,
}

impl PronySeries {
    /// Validate and build the series from E_∞ and the terms (Eᵢ, τᵢ).
    ///
    /// Requires E_∞ finite and ≥ 0, every Eᵢ and τᵢ finite and > 0, τᵢ pairwise distinct
    /// (|τₐ − τ_b| > 1e-12·max(τₐ, τ_b)), and E(t) ≢ 0. The terms are kept in the given order.
    pub fn new(e_inf: f64, terms: Vec<(f64, f64)>) -> Result<Self, ViscoError> {
        if !(e_inf.is_finite() && e_inf >= 0.0) {
            return Err(ViscoError::InvalidEquilibriumModulus { value: e_inf });
        }
        for (index, &(e, tau)) in terms.iter().enumerate() {
            if !(e.is_finite() && e > 0.0) {
                return Err(ViscoError::InvalidModulus { index, value: e });
            }
            if !(tau.is_finite() && tau > 0.0) {
                return Err(ViscoError::InvalidRelaxationTime { index, value: tau });
            }
        }
        for (a, &(_, ta)) in terms.iter().enumerate() {
            for (b, &(_, tb)) in terms.iter().enumerate().skip(a + 1) {
                if (ta - tb).abs() <= 1e-12 * ta.max(tb) {
                    return Err(ViscoError::DuplicateRelaxationTime {
                        first: a,
                        second: b,
                        tau: ta,
                    });
                }
            }
        }
        if e_inf == 0.0 && terms.is_empty() {
            return Err(ViscoError::ZeroModulus);
        }
        Ok(Self { e_inf, terms })
    }

    /// PMMA of Larsen & Popov (1974), psi and hours: E_∞ = 1.25e5 psi,
    /// (Eᵢ, τᵢ) = (0.9765e5, 20), (0.8102e5, 200), (0.5776e5, 2000), (0.8939e5, 20000);
    /// E(0) = 4.5082e5 psi (the paper rounds to 4.5e5).
    pub fn larsen_popov_pmma() -> Self {
        Self::new(
            1.25e5,
            vec![
                (0.9765e5, 20.0),
                (0.8102e5, 200.0),
                (0.5776e5, 2000.0),
                (0.8939e5, 20000.0),
            ],
        )
        .expect("valid PMMA data")
    }

    /// Equilibrium modulus E_∞ = E(∞).
    pub fn equilibrium(&self) -> f64 {
        self.e_inf
    }

    /// The terms (Eᵢ, τᵢ) in the given order.
    pub fn terms(&self) -> &[(f64, f64)] {
        &self.terms
    }

    /// Instantaneous (glassy) modulus E(0) = E_∞ + Σᵢ Eᵢ.
    pub fn instantaneous(&self) -> f64 {
        self.e_inf + self.terms.iter().map(|&(e, _)| e).sum::<f64>()
    }

    /// True if E_∞ = 0 (a fluid: unbounded creep at the rate 1/η, η = ΣEᵢτᵢ).
    pub fn is_fluid(&self) -> bool {
        self.e_inf == 0.0
    }

    /// Relaxation modulus E(t) = E_∞ + Σᵢ Eᵢ exp(−t/τᵢ) (for t ≥ 0).
    pub fn relaxation_modulus(&self, t: f64) -> f64 {
        self.e_inf
            + self
                .terms
                .iter()
                .map(|&(e, tau)| e * (-t / tau).exp())
                .sum::<f64>()
    }

    /// F(u) = ∫₀^u E(v) dv = E_∞u + Σᵢ Eᵢτᵢ(1 − exp(−u/τᵢ)) (u ≥ 0; uses expm1).
    pub fn integrated_modulus(&self, u: f64) -> f64 {
        self.e_inf * u
            + self
                .terms
                .iter()
                .map(|&(e, tau)| -e * tau * (-u / tau).exp_m1())
                .sum::<f64>()
    }

    /// Ê(s) = sĒ(s) = E_∞ + Σᵢ Eᵢ s/(s + 1/τᵢ), the Carson transform of E (s ≠ −1/τᵢ).
    pub fn carson_modulus(&self, s: f64) -> f64 {
        self.e_inf
            + self
                .terms
                .iter()
                .map(|&(e, tau)| e * s * tau / (s * tau + 1.0))
                .sum::<f64>()
    }

    /// Ê′(s) = Σᵢ (Eᵢ/τᵢ)/(s + 1/τᵢ)² = Σᵢ Eᵢτᵢ/(sτᵢ + 1)².
    fn carson_modulus_derivative(&self, s: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(e, tau)| e * tau / (s * tau + 1.0).powi(2))
            .sum()
    }

    /// Stress for a strain step ε₀ applied at t = 0: σ(t) = E(t)ε₀ (0 for t < 0).
    pub fn stress_step_strain(&self, eps0: f64, t: f64) -> f64 {
        if t < 0.0 {
            0.0
        } else {
            eps0 * self.relaxation_modulus(t)
        }
    }

    /// Stress for a constant strain rate ε̇ from t = 0 (ε = ε̇t):
    /// σ(t) = ε̇ F(t) = ε̇[E_∞t + Σᵢ Eᵢτᵢ(1 − exp(−t/τᵢ))] (0 for t < 0).
    pub fn stress_constant_rate(&self, rate: f64, t: f64) -> f64 {
        if t < 0.0 {
            0.0
        } else {
            rate * self.integrated_modulus(t)
        }
    }

    /// Exact stress σ(t) = ∫ E(t − s) dε(s) for a piecewise-linear strain history.
    ///
    /// `strain_history` holds points (tₖ, εₖ) with non-decreasing times. The strain is 0
    /// before t₀ (so a non-zero ε₀ is a jump at t₀), linear between consecutive points, a
    /// jump where two consecutive times are equal, and constant (= ε of the last point)
    /// after the last point. The response is right-continuous: at a jump time it is the
    /// post-jump value. Closed form, summed over the jumps and segments up to t:
    ///
    /// * a jump Δε at tₖ ≤ t contributes Δε·E(t − tₖ);
    /// * a segment [tₖ, tₖ₊₁] with rate r = Δε/Δt contributes r[F(t − tₖ) − F(t − b)],
    ///   b = min(t, tₖ₊₁), evaluated without cancellation as
    ///   r[E_∞(b − tₖ) + Σᵢ Eᵢτᵢ e^{−(t−b)/τᵢ}(1 − e^{−(b−tₖ)/τᵢ})].
    ///
    /// An empty history gives 0.
    pub fn stress_piecewise_linear(
        &self,
        strain_history: &[(f64, f64)],
        t: f64,
    ) -> Result<f64, ViscoError> {
        for (index, &(time, strain)) in strain_history.iter().enumerate() {
            let ordered = index == 0 || time >= strain_history[index - 1].0;
            if !(time.is_finite() && strain.is_finite() && ordered) {
                return Err(ViscoError::InvalidHistory {
                    index,
                    time,
                    strain,
                });
            }
        }
        let Some(&(t0, eps0)) = strain_history.first() else {
            return Ok(0.0);
        };
        if t < t0 {
            return Ok(0.0);
        }
        // initial jump from 0 to ε₀ at t₀
        let mut sigma = eps0 * self.relaxation_modulus(t - t0);
        for w in strain_history.windows(2) {
            let ((ta, ea), (tb, eb)) = (w[0], w[1]);
            if ta > t {
                break;
            }
            if tb == ta {
                // jump at ta ≤ t
                sigma += (eb - ea) * self.relaxation_modulus(t - ta);
                continue;
            }
            let rate = (eb - ea) / (tb - ta);
            let b = tb.min(t);
            let len = b - ta; // ≥ 0
            let lag = t - b; // ≥ 0
            let mut seg = self.e_inf * len;
            for &(e, tau) in &self.terms {
                seg += -e * tau * (-lag / tau).exp() * (-len / tau).exp_m1();
            }
            sigma += rate * seg;
        }
        Ok(sigma)
    }

    /// The creep compliance by exact interconversion (see the module documentation).
    pub fn creep_compliance(&self) -> CreepCompliance {
        // poles p_k = −1/τ_k sorted increasingly: τ ascending ⇒ −1/τ ascending
        let mut taus: Vec<f64> = self.terms.iter().map(|&(_, tau)| tau).collect();
        taus.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
        let mut roots = Vec::with_capacity(taus.len());
        // one root strictly between consecutive poles −1/τ_k < −1/τ_{k+1}
        for k in 0..taus.len().saturating_sub(1) {
            let (ta, tb) = (taus[k], taus[k + 1]);
            // f(s) = Ê(s)(sτa + 1)(sτb + 1), finite on the closed bracket
            let f = |s: f64| {
                let (fa, fb) = (s * ta + 1.0, s * tb + 1.0);
                let mut v = self.e_inf * fa * fb;
                for &(e, tau) in &self.terms {
                    let num = e * s * tau;
                    v += if tau == ta {
                        num * fb
                    } else if tau == tb {
                        num * fa
                    } else {
                        num * fa * fb / (s * tau + 1.0)
                    };
                }
                v
            };
            roots.push(bisect(f, -1.0 / ta, -1.0 / tb));
        }
        // solid: one more root in (−1/τ_max, 0); fluid: that root is s = 0 (no retardation)
        if let (false, Some(&tm)) = (self.is_fluid(), taus.last()) {
            let f = |s: f64| {
                let fm = s * tm + 1.0;
                let mut v = self.e_inf * fm;
                for &(e, tau) in &self.terms {
                    let num = e * s * tau;
                    v += if tau == tm {
                        num
                    } else {
                        num * fm / (s * tau + 1.0)
                    };
                }
                v
            };
            roots.push(bisect(f, -1.0 / tm, 0.0));
        }
        let mut terms: Vec<(f64, f64)> = roots
            .iter()
            .map(|&s| {
                let rho = -1.0 / s;
                (rho / self.carson_modulus_derivative(s), rho)
            })
            .collect();
        terms.sort_by(|a, b| a.1.partial_cmp(&b.1).expect("finite"));
        let fluidity = if self.is_fluid() {
            1.0 / self.terms.iter().map(|&(e, tau)| e * tau).sum::<f64>()
        } else {
            0.0
        };
        CreepCompliance {
            j0: 1.0 / self.instantaneous(),
            terms,
            fluidity,
        }
    }

    /// Quasi-elastic life for a load fraction, see [`CreepCompliance::quasi_elastic_life`].
    pub fn quasi_elastic_life(&self, load_fraction: f64) -> Result<Option<f64>, ViscoError> {
        self.creep_compliance().quasi_elastic_life(load_fraction)
    }
}

/// Bisection on [lo, hi] with f(lo), f(hi) of opposite signs, to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    debug_assert!(flo * f(hi) < 0.0, "root not bracketed");
    let lo_neg = flo < 0.0;
    for _ in 0..2100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            return mid;
        }
        if (fm < 0.0) == lo_neg {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Creep compliance J(t) = J₀ + Σⱼ Jⱼ(1 − exp(−t/ρⱼ)) + t·`fluidity`.
#[derive(Debug, Clone, PartialEq)]
pub struct CreepCompliance {
    /// Instantaneous compliance J₀ = J(0) = 1/E(0).
    pub j0: f64,
    /// Retardation terms (Jⱼ, ρⱼ), Jⱼ > 0, sorted by increasing retardation time ρⱼ.
    pub terms: Vec<(f64, f64)>,
    /// 1/η for a fluid (η = ΣEᵢτᵢ), 0 for a solid.
    pub fluidity: f64,
}

impl CreepCompliance {
    /// J(t) = J₀ + Σⱼ Jⱼ(1 − exp(−t/ρⱼ)) + t/η (for t ≥ 0; uses expm1).
    pub fn eval(&self, t: f64) -> f64 {
        self.j0
            + self
                .terms
                .iter()
                .map(|&(j, rho)| -j * (-t / rho).exp_m1())
                .sum::<f64>()
            + t * self.fluidity
    }

    /// J′(t) = Σⱼ (Jⱼ/ρⱼ) exp(−t/ρⱼ) + 1/η.
    pub fn rate(&self, t: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(j, rho)| j / rho * (-t / rho).exp())
            .sum::<f64>()
            + self.fluidity
    }

    /// J(∞) = J₀ + ΣJⱼ (= 1/E_∞ for a solid), +∞ for a fluid.
    pub fn long_term(&self) -> f64 {
        if self.fluidity > 0.0 {
            f64::INFINITY
        } else {
            self.j0 + self.terms.iter().map(|&(j, _)| j).sum::<f64>()
        }
    }

    /// Carson transform sJ̄(s) = J₀ + Σⱼ Jⱼ/(1 + sρⱼ) + 1/(ηs) (s > 0); Ê(s)·sJ̄(s) = 1.
    pub fn carson_compliance(&self, s: f64) -> f64 {
        self.j0
            + self
                .terms
                .iter()
                .map(|&(j, rho)| j / (1.0 + s * rho))
                .sum::<f64>()
            + self.fluidity / s
    }

    /// Quasi-elastic life: the time t with J(t)/J(0) = 1/`load_fraction`.
    ///
    /// "Quasi-elastic" estimate: an elastic structure whose critical load is proportional to
    /// the modulus, loaded at a fraction f = P/P_cr(E(0)) of its instantaneous critical load,
    /// is treated at each time as elastic with the effective modulus E_eff(t) = 1/J(t); it
    /// loses stability once E_eff has fallen to f·E(0), i.e. J(t)/J(0) = 1/f. J is increasing,
    /// so the root is unique; it is found by bisection on log t (relative accuracy ~1e-14).
    ///
    /// Returns `Ok(Some(0.0))` for f = 1, `Ok(None)` if the structure never fails,
    /// J(∞)/J(0) = E(0)/E_∞ ≤ 1/f (never for a fluid), and an error for f ∉ (0, 1].
    pub fn quasi_elastic_life(&self, load_fraction: f64) -> Result<Option<f64>, ViscoError> {
        let f = load_fraction;
        if !(f > 0.0 && f <= 1.0) {
            return Err(ViscoError::InvalidLoadFraction { value: f });
        }
        if f == 1.0 {
            return Ok(Some(0.0));
        }
        let target = 1.0 / f;
        if self.long_term() / self.j0 <= target {
            return Ok(None);
        }
        let g = |t: f64| self.eval(t) / self.j0 - target;
        // characteristic times: retardation times, else the Maxwell time J0/fluidity
        let (mut lo, mut hi) = match (self.terms.first(), self.terms.last()) {
            (Some(&(_, a)), Some(&(_, b))) => (a, b),
            _ => {
                let tm = self.j0 / self.fluidity;
                (tm, tm)
            }
        };
        while g(hi) < 0.0 {
            hi *= 10.0;
        }
        let mut shrink = 0;
        while g(lo) >= 0.0 {
            lo /= 10.0;
            shrink += 1;
            if shrink > 600 || lo == 0.0 {
                return Ok(Some(lo));
            }
        }
        let (mut a, mut b) = (lo.ln(), hi.ln());
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b || (b - a) < 1e-15 {
                break;
            }
            if g(m.exp()) < 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        Ok(Some((0.5 * (a + b)).exp()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_a^b f on geometrically graded panels (first width h0, ratio q) from a towards b.
    fn graded(f: &impl Fn(f64) -> f64, a: f64, b: f64, h0: f64, gl: &[(f64, f64)]) -> f64 {
        let q = 1.3;
        let (mut x, mut h, mut sum) = (a, h0, 0.0);
        while x < b {
            let y = (x + h).min(b);
            let (c, r) = (0.5 * (x + y), 0.5 * (y - x));
            sum += r * gl.iter().map(|&(u, w)| w * f(c + r * u)).sum::<f64>();
            x = y;
            h *= q;
        }
        sum
    }

    /// Stieltjes ∫_{0⁻}^t E(t − s) dJ(s) = J₀E(t) + ∫₀^t E(t − s)J′(s) ds, by quadrature
    /// graded from both ends (J′ varies near s = 0, E(t − s) near s = t).
    fn stieltjes_e_dj(p: &PronySeries, c: &CreepCompliance, t: f64) -> f64 {
        let gl: Vec<(f64, f64)> = crate::quadrature::gauss_legendre(20)
            .unwrap()
            .points()
            .collect();
        let tmin = p
            .terms()
            .iter()
            .map(|&(_, tau)| tau)
            .chain(c.terms.iter().map(|&(_, r)| r))
            .fold(f64::INFINITY, f64::min);
        let h0 = (1e-3 * tmin).min(t / 4.0);
        let integrand = |s: f64| p.relaxation_modulus(t - s) * c.rate(s);
        let mirrored = |u: f64| p.relaxation_modulus(u) * c.rate(t - u);
        c.j0 * p.relaxation_modulus(t)
            + graded(&integrand, 0.0, 0.5 * t, h0, &gl)
            + graded(&mirrored, 0.0, 0.5 * t, h0, &gl)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn visco_pmma_moduli_and_retardation_interlacing() {
        let p = PronySeries::larsen_popov_pmma();
        // E(0) = 1.25e5 + 3.2582e5 = 4.5082e5 psi (paper: ≈ 4.5e5), tol 1e-15 relative
        assert!(rel(p.instantaneous(), 4.5082e5) < 1e-14);
        assert!(rel(p.relaxation_modulus(0.0), 4.5082e5) < 1e-14);
        assert_eq!(p.equilibrium(), 1.25e5);
        assert!(rel(p.relaxation_modulus(1e9), 1.25e5) < 1e-15);
        let c = p.creep_compliance();
        assert_eq!(c.terms.len(), 4);
        assert_eq!(c.fluidity, 0.0);
        // interlacing: τᵢ < ρᵢ < τᵢ₊₁ (ρ₄ > τ₄), all Jⱼ > 0
        let taus = [20.0, 200.0, 2000.0, 20000.0];
        for (k, &(j, rho)) in c.terms.iter().enumerate() {
            assert!(j > 0.0);
            assert!(rho > taus[k]);
            if k + 1 < taus.len() {
                assert!(rho < taus[k + 1]);
            }
            // Ê(−1/ρ) = 0 relative to E(0), tol 1e-13
            assert!(p.carson_modulus(-1.0 / rho).abs() < 1e-13 * p.instantaneous());
        }
    }

    /// J(0)E(0) = 1, J(∞)E_∞ = 1 (J(∞) = J₀ + ΣJⱼ from the residues) and the Carson
    /// identity Ê(s)·sJ̄(s) = 1 for s over 10 decades, tol 1e-13.
    #[test]
    fn visco_interconversion_identities() {
        let p = PronySeries::larsen_popov_pmma();
        let c = p.creep_compliance();
        assert!((c.eval(0.0) * p.instantaneous() - 1.0).abs() < 1e-15);
        assert!((c.long_term() * p.equilibrium() - 1.0).abs() < 1e-13);
        assert!((c.eval(1e9) * p.equilibrium() - 1.0).abs() < 1e-13);
        for k in -8..=2 {
            let s = 10f64.powi(k);
            assert!((p.carson_modulus(s) * c.carson_compliance(s) - 1.0).abs() < 1e-13);
        }
    }

    /// ∫_{0⁻}^t E(t − s) dJ(s) = 1 (Stieltjes, includes the jump J₀ at 0), Gauss–Legendre
    /// on graded panels, tol 1e-10 at t = 1 … 1e5 h.
    #[test]
    fn visco_convolution_identity_pmma() {
        let p = PronySeries::larsen_popov_pmma();
        let c = p.creep_compliance();
        for t in [1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
            let v = stieltjes_e_dj(&p, &c, t);
            assert!((v - 1.0).abs() < 1e-10, "t = {t}: {v}");
        }
        // a fluid with three terms, same identity
        let f = PronySeries::new(0.0, vec![(3.0, 0.5), (2.0, 7.0), (1.0, 60.0)]).unwrap();
        let cf = f.creep_compliance();
        assert!(cf.fluidity > 0.0 && cf.terms.len() == 2);
        for t in [0.1, 1.0, 10.0, 100.0, 1e3] {
            let v = stieltjes_e_dj(&f, &cf, t);
            assert!((v - 1.0).abs() < 1e-10, "fluid t = {t}: {v}");
        }
    }

    /// One term, E_∞ > 0: standard linear solid,
    /// J(t) = 1/E_∞ − (1/E_∞ − 1/E₀) exp(−tE_∞/(E₀τ)), tol 1e-14 relative.
    #[test]
    fn visco_standard_linear_solid() {
        let (einf, e1, tau) = (2.0, 3.0, 5.0);
        let e0 = einf + e1;
        let c = PronySeries::new(einf, vec![(e1, tau)])
            .unwrap()
            .creep_compliance();
        assert_eq!(c.terms.len(), 1);
        assert!(rel(c.terms[0].1, e0 * tau / einf) < 1e-14);
        for t in [0.0, 0.3, 1.0, 5.0, 20.0, 100.0] {
            let exact = 1.0 / einf - (1.0 / einf - 1.0 / e0) * (-t * einf / (e0 * tau)).exp();
            assert!(rel(c.eval(t), exact) < 1e-14, "t = {t}");
        }
    }

    /// E_∞ = 0, one term: Maxwell fluid J(t) = 1/E₁ + t/(E₁τ), tol 1e-14 relative.
    #[test]
    fn visco_maxwell_fluid() {
        let (e1, tau) = (4.0, 2.5);
        let p = PronySeries::new(0.0, vec![(e1, tau)]).unwrap();
        let c = p.creep_compliance();
        assert!(p.is_fluid() && c.terms.is_empty());
        for t in [0.0, 0.1, 1.0, 10.0, 1e4] {
            assert!(rel(c.eval(t), 1.0 / e1 + t / (e1 * tau)) < 1e-14, "t = {t}");
        }
        assert_eq!(c.long_term(), f64::INFINITY);
        // a fluid never reaches J∞/J0 ≤ 1/f: always a finite life, J(t)/J(0) = 1 + t/τ
        let life = c.quasi_elastic_life(0.5).unwrap().unwrap();
        assert!(rel(life, tau) < 1e-12);
    }

    /// Piecewise-linear response equals the step and ramp closed forms (and their
    /// superpositions) on those histories, tol 1e-13 relative.
    #[test]
    fn visco_piecewise_linear_step_ramp() {
        let p = PronySeries::larsen_popov_pmma();
        let eps0 = 2e-3;
        let step = [(0.0, 0.0), (0.0, eps0)];
        let step_first_point = [(0.0, eps0)];
        for t in [0.0, 1.0, 50.0, 3e3, 1e5] {
            let exact = p.stress_step_strain(eps0, t);
            assert!(rel(p.stress_piecewise_linear(&step, t).unwrap(), exact) < 1e-13);
            let v = p.stress_piecewise_linear(&step_first_point, t).unwrap();
            assert!(rel(v, exact) < 1e-13);
        }
        // ramp to T then hold: rate·(F(t) − F(t − T)) for t > T
        let (rate, tt) = (1e-6, 500.0);
        let ramp = [(0.0, 0.0), (tt, rate * tt)];
        for t in [0.5, 10.0, 200.0, 500.0, 800.0, 1e4] {
            let mut exact = p.stress_constant_rate(rate, t);
            if t > tt {
                exact -= p.stress_constant_rate(rate, t - tt);
            }
            let v = p.stress_piecewise_linear(&ramp, t).unwrap();
            assert!(rel(v, exact) < 1e-13, "ramp t = {t}");
        }
        // triangle with an extra intermediate point and a jump down at 3T (delayed start)
        let t0 = 100.0;
        let tri = [
            (t0, 0.0),
            (t0 + 0.4 * tt, 0.4 * rate * tt),
            (t0 + tt, rate * tt),
            (t0 + 2.0 * tt, 0.0),
            (t0 + 3.0 * tt, 0.0),
            (t0 + 3.0 * tt, -eps0),
        ];
        for t in [50.0, 300.0, 1200.0, 1600.0, 5000.0] {
            let r = |u: f64| p.stress_constant_rate(rate, u - t0);
            let exact = r(t) - 2.0 * r(t - tt) + r(t - 2.0 * tt)
                - p.stress_step_strain(eps0, t - t0 - 3.0 * tt);
            let v = p.stress_piecewise_linear(&tri, t).unwrap();
            assert!(
                (v - exact).abs() < 1e-13 * p.instantaneous() * eps0,
                "t = {t}"
            );
        }
        assert_eq!(p.stress_piecewise_linear(&[], 3.0).unwrap(), 0.0);
    }

    #[test]
    fn visco_quasi_elastic_life_pmma() {
        let p = PronySeries::larsen_popov_pmma();
        let c = p.creep_compliance();
        for f in [0.6, 0.7, 0.8, 0.9] {
            let t = c.quasi_elastic_life(f).unwrap().unwrap();
            // J(t)/J(0) = 1/f, tol 1e-12
            assert!((c.eval(t) / c.j0 * f - 1.0).abs() < 1e-12, "f = {f}");
        }
        // E(0)/E∞ = 3.607 < 1/0.25: never
        assert_eq!(c.quasi_elastic_life(0.25).unwrap(), None);
        assert_eq!(c.quasi_elastic_life(1.0).unwrap(), Some(0.0));
        assert!(matches!(
            p.quasi_elastic_life(1.5),
            Err(ViscoError::InvalidLoadFraction { .. })
        ));
    }

    #[test]
    fn visco_typed_errors() {
        use ViscoError::*;
        let bad = |e, v: Vec<(f64, f64)>| PronySeries::new(e, v).unwrap_err();
        assert!(matches!(
            bad(-1.0, vec![(1.0, 1.0)]),
            InvalidEquilibriumModulus { .. }
        ));
        assert!(matches!(
            bad(f64::NAN, vec![]),
            InvalidEquilibriumModulus { .. }
        ));
        assert!(matches!(
            bad(1.0, vec![(1.0, 1.0), (0.0, 2.0)]),
            InvalidModulus { index: 1, .. }
        ));
        assert!(matches!(
            bad(1.0, vec![(f64::INFINITY, 2.0)]),
            InvalidModulus { index: 0, .. }
        ));
        assert!(matches!(
            bad(1.0, vec![(1.0, -2.0)]),
            InvalidRelaxationTime { index: 0, .. }
        ));
        assert!(matches!(
            bad(1.0, vec![(1.0, f64::NAN)]),
            InvalidRelaxationTime { index: 0, .. }
        ));
        assert!(matches!(
            bad(1.0, vec![(1.0, 3.0), (2.0, 5.0), (1.0, 3.0)]),
            DuplicateRelaxationTime {
                first: 0,
                second: 2,
                ..
            }
        ));
        assert_eq!(bad(0.0, vec![]), ZeroModulus);
        let p = PronySeries::larsen_popov_pmma();
        assert!(matches!(
            p.stress_piecewise_linear(&[(0.0, 0.0), (2.0, 1.0), (1.0, 1.0)], 3.0),
            Err(InvalidHistory { index: 2, .. })
        ));
        assert!(matches!(
            p.stress_piecewise_linear(&[(0.0, f64::NAN)], 3.0),
            Err(InvalidHistory { index: 0, .. })
        ));
        // elastic (no terms) is valid: J ≡ 1/E∞
        let el = PronySeries::new(2.0, vec![]).unwrap().creep_compliance();
        assert!(el.terms.is_empty() && (el.eval(7.0) - 0.5).abs() < 1e-16);
    }

    /// Prints the reported PMMA numbers (`--nocapture`).
    #[test]
    fn visco_pmma_report() {
        let p = PronySeries::larsen_popov_pmma();
        let c = p.creep_compliance();
        println!("E(0) = {:.6e} psi", p.instantaneous());
        println!("J0 = {:.10e} 1/psi", c.j0);
        for &(j, rho) in &c.terms {
            println!("rho = {rho:.10e} h, J = {j:.10e} 1/psi");
        }
        for t in [1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
            let conv = stieltjes_e_dj(&p, &c, t) - 1.0;
            println!(
                "J({t:e})/J0 = {:.10}  (int E dJ - 1 = {conv:.1e})",
                c.eval(t) / c.j0
            );
        }
        for f in [0.6, 0.7, 0.8, 0.9] {
            let life = c.quasi_elastic_life(f).unwrap().unwrap();
            println!("life({f}) = {life:.10e} h");
        }
        assert!(c.eval(1e5) / c.j0 > 1.0);
    }
}
