//! A thin spherical Mooney balloon holding a sealed amount of ideal gas: its states and its
//! breathing frequency (closed forms).
//!
//! Reference radius R, thickness H, density ρ (mass per reference volume), equibiaxial stretch
//! λ, deformed radius r = λR, volume V = (4/3)πr³ = λ³V₀; the membrane alone carries the gauge
//! pressure p(λ) = (4H/R)(1/λ − 1/λ⁷)(C₁ + λ²C₂) ([`super::balloon`]); p_a is the ambient
//! (absolute) pressure.
//!
//! **States.** An amount of gas is its free-air volume V_air (the volume it fills at p_a). Pumped
//! in slowly, the gas is isothermal: (p + p_a) V = p_a V_air, so the state of stretch λ holds
//!
//! V_air/V₀ = (p(λ) + p_a) λ³ / p_a.
//!
//! It rises with λ wherever λp′(λ) + 3(p + p_a) > 0: the sealed balloon has no limit point in the
//! amount as long as its isothermal breathing below is stable.
//!
//! **Breathing.** The uniform radial motion r(t) about a state: kinetic energy ½ M ṙ² with
//! M = 4πR²Hρ; stored energy 4πR²H W(λ), whose equilibrium with p is
//! 4πR²H W′(λ)/R = 4πr² p. Its stiffness in r, with the pressure held, is the membrane's
//! 4πH W″(λ) = 4πR(2λp + λ²p′) less the follower load's p ∂²V/∂r² = 8πrp:
//! k_held = 4πRλ² p′(λ) (zero at the pressure maximum). A gas compressed polytropically about
//! the state, p_abs V^κ = const (κ = 1 isothermal, κ = γ adiabatic), adds
//! −(∂p/∂V)(∂V/∂r)² = κ p_abs/V (4πr²)² = 12πκ p_abs r. So
//!
//! ω² = (λ² p′(λ) + 3κλ (p(λ) + p_a)) / (ρ H R),
//!
//! κ = 0 for the pressure held (ω² → 0 at p_max, negative past it: the snap). The held part
//! λ²p′/(ρHR) = (W″ − 2W′/λ)/(ρR²) is [`balloon_breathing_omega2`] (with HW′ = Rλ²p).
//!
//! **Two balloons sharing their gas.** Two equal balloons joined by a tube hold one amount at one
//! pressure. The symmetric states are the single balloon's (the amount per reference volume 2V₀
//! as above). Exchanging volume at a fixed total, δλ₁ = −δλ₂, leaves the pressure unchanged to
//! first order, so its stiffness is that of each balloon with the pressure held, ∝ p′(λ): the
//! symmetric path loses stability at the pressure maximum λ_max, where no limit point in the
//! amount occurs (a bifurcation). The asymmetric states have p(λ₁) = p(λ₂) with λ₁ < λ_max < λ₂
//! and hold V_air/(2V₀) = (p + p_a)(λ₁³ + λ₂³)/(2p_a); λ₁ is the root of p(λ₁) = p(λ₂) on the
//! rising branch, for every λ₂ > λ_max whose p(λ₂) ≤ p_max.
//!
//! **Their stability** among spherical states: the Hessian of the potential in (r₁, r₂) is
//! diag(k₁, k₂) + c (g₁, g₂)(g₁, g₂)ᵀ with k_i = 4πRλ_i² p′(λ_i) (each balloon, pressure held),
//! g_i = 4πr_i² and the gas's c = p_abs/V, V = V₀(λ₁³ + λ₂³): [[k₁ + c g₁², c g₁g₂], [c g₁g₂,
//! k₂ + c g₂²]]. Its negative eigenvalues are those of the twins (their non-spherical modes are
//! stable, the membranes being in tension): one on the symmetric path past λ_max, and on the
//! asymmetric branch wherever det = k₁k₂ + c(k₁g₂² + k₂g₁²) < 0.
//!
//! The tests check the whole stiffness, held and polytropic, against finite differences of the
//! potential: the stored energy and the gas's work.
use super::balloon::balloon_pressure;
use super::vibration::balloon_breathing_omega2;

/// The x in [a, b] where the rising f reaches `target`, by bisection (200 halvings: to round-off).
fn rising_root(f: impl Fn(f64) -> f64, target: f64, mut a: f64, mut b: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) < target {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The balloon's constants (kg, cm, s).
#[derive(Debug, Clone, Copy)]
pub struct SealedBalloon {
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Reference radius R, cm.
    pub radius: f64,
    /// Wall thickness H, cm.
    pub thickness: f64,
    /// Mass density ρ per reference volume, kg·s²/cm⁴.
    pub density: f64,
    /// Ambient absolute pressure p_a, kg/cm².
    pub ambient: f64,
}

impl SealedBalloon {
    /// The gauge pressure p(λ), kg/cm².
    pub fn pressure(&self, stretch: f64) -> f64 {
        balloon_pressure(self.c1, self.c2, self.radius, self.thickness, stretch)
    }

    /// The isothermal amount of the state of stretch λ: V_air/V₀ = (p + p_a) λ³ / p_a.
    pub fn free_air_ratio(&self, stretch: f64) -> f64 {
        (self.pressure(stretch) + self.ambient) * stretch.powi(3) / self.ambient
    }

    /// The stretch that holds the isothermal amount V_air/V₀ = `ratio` (≥ 1 + p(1)/p_a = 1), by
    /// bisection on [1, 100] (the amount rises monotonically for a balloon whose isothermal
    /// breathing is stable); `None` outside that range.
    pub fn stretch_at(&self, ratio: f64) -> Option<f64> {
        if !(ratio >= self.free_air_ratio(1.0) && ratio <= self.free_air_ratio(100.0)) {
            return None;
        }
        Some(rising_root(|l| self.free_air_ratio(l), ratio, 1.0, 100.0))
    }

    /// The stretch of gauge pressure `pressure` on the rising branch [1, λ_max] of p(λ), by
    /// bisection; `None` above p_max or below 0.
    pub fn stretch_at_pressure(&self, pressure: f64) -> Option<f64> {
        let (l_max, p_max) =
            super::balloon::balloon_pressure_maximum(self.c1, self.c2, self.radius, self.thickness)
                .ok()?;
        let top = if l_max.is_finite() { l_max } else { 100.0 };
        if !(pressure >= 0.0 && pressure <= p_max.min(self.pressure(top))) {
            return None;
        }
        Some(rising_root(|l| self.pressure(l), pressure, 1.0, top))
    }

    /// The asymmetric state of two balloons sharing their gas whose larger stretch is `larger`
    /// (> λ_max): (smaller stretch, pressure, V_air/(2V₀)); `None` below λ_max or where p(larger)
    /// exceeds p_max.
    pub fn twin_asymmetric(&self, larger: f64) -> Option<(f64, f64, f64)> {
        let (l_max, _) =
            super::balloon::balloon_pressure_maximum(self.c1, self.c2, self.radius, self.thickness)
                .ok()?;
        if !(larger > l_max) {
            return None;
        }
        let p = self.pressure(larger);
        let smaller = self.stretch_at_pressure(p)?;
        let ratio = (p + self.ambient) * (smaller.powi(3) + larger.powi(3)) / (2.0 * self.ambient);
        Some((smaller, p, ratio))
    }

    /// Negative eigenvalues of the twins' Hessian among spherical states at stretches (λ₁, λ₂)
    /// and their common pressure (see the module doc).
    pub fn twin_negative_eigenvalues(&self, stretch_1: f64, stretch_2: f64) -> usize {
        use std::f64::consts::PI;
        let r = self.radius;
        // p′(λ) from the held breathing ω² = λ²p′/(ρHR) at unit density
        let slope = |l: f64| {
            balloon_breathing_omega2(self.c1, self.c2, r, 1.0, l) * self.thickness * r / (l * l)
        };
        let k = |l: f64| 4.0 * PI * r * l * l * slope(l);
        let g = |l: f64| 4.0 * PI * (r * l).powi(2);
        let p_abs = self.pressure(stretch_1) + self.ambient;
        let volume = 4.0 / 3.0 * PI * r.powi(3) * (stretch_1.powi(3) + stretch_2.powi(3));
        let c = p_abs / volume;
        let (g1, g2) = (g(stretch_1), g(stretch_2));
        let (a, d, b) = (
            k(stretch_1) + c * g1 * g1,
            k(stretch_2) + c * g2 * g2,
            c * g1 * g2,
        );
        let (trace, det) = (a + d, a * d - b * b);
        match (det < 0.0, trace < 0.0) {
            (true, _) => 1,
            (false, true) => 2,
            (false, false) => 0,
        }
    }

    /// ω² of the breathing mode about the state of stretch λ with the gas compressed
    /// polytropically with exponent κ (0: the pressure held), (rad/s)².
    pub fn breathing_omega2(&self, stretch: f64, kappa: f64) -> f64 {
        let l = stretch;
        let p_abs = self.pressure(l) + self.ambient;
        balloon_breathing_omega2(self.c1, self.c2, self.radius, self.density, l)
            + 3.0 * kappa * l * p_abs / (self.density * self.thickness * self.radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::balloon::balloon_energy;
    use std::f64::consts::PI;

    fn balloon() -> SealedBalloon {
        SealedBalloon {
            c1: 1.75,
            c2: 0.15,
            radius: 10.0,
            thickness: 0.127,
            density: 1.12e-6,
            ambient: 1.0332,
        }
    }

    /// k = d²/dr² of the potential about a state, by finite differences of the stored energy
    /// 4πR²HW and of the gas's work: held pressure −p V(r); polytropic gas, whose potential
    /// at p_abs V^κ = C is ∫ (p_abs(V) − p_a) dV.
    #[test]
    fn the_breathing_stiffness_is_the_second_derivative_of_the_potential() {
        let b = balloon();
        let mass = 4.0 * PI * b.radius * b.radius * b.thickness * b.density;
        for l in [1.2, 1.6, 2.5] {
            let r0 = l * b.radius;
            let p = b.pressure(l);
            let v0 = 4.0 / 3.0 * PI * r0.powi(3);
            for kappa in [0.0, 1.0, 1.4] {
                let c = (p + b.ambient) * v0.powf(kappa);
                let gas = |v: f64| -> f64 {
                    // −∫_{V₀}^{V} (p_abs − p_a) dV, p_abs = C V^{−κ}
                    let work = if kappa == 0.0 {
                        (p + b.ambient) * (v - v0)
                    } else if kappa == 1.0 {
                        c * (v / v0).ln()
                    } else {
                        c * (v.powf(1.0 - kappa) - v0.powf(1.0 - kappa)) / (1.0 - kappa)
                    };
                    -(work - b.ambient * (v - v0))
                };
                let potential = |r: f64| {
                    balloon_energy(b.c1, b.c2, b.radius, b.thickness, r / b.radius)
                        + gas(4.0 / 3.0 * PI * r.powi(3))
                };
                let h = 1e-3;
                let first = (potential(r0 + h) - potential(r0 - h)) / (2.0 * h);
                assert!(first.abs() <= 1e-6 * p * v0 / r0, "equilibrium: {first}");
                let k = (potential(r0 + h) - 2.0 * potential(r0) + potential(r0 - h)) / (h * h);
                let omega2 = b.breathing_omega2(l, kappa);
                assert!(
                    (k / mass - omega2).abs() <= 1e-5 * omega2.abs(),
                    "λ {l} κ {kappa}: {} against {omega2}",
                    k / mass
                );
            }
        }
    }

    #[test]
    fn the_stretch_of_an_amount_inverts_the_amount() {
        let b = balloon();
        for l in [1.0, 1.3, 2.0, 4.0] {
            let ratio = b.free_air_ratio(l);
            assert!((b.stretch_at(ratio).unwrap() - l).abs() <= 1e-12);
        }
        assert_eq!(b.stretch_at(0.5), None);
        for l in [1.0, 1.2, 1.4] {
            let at = b.stretch_at_pressure(b.pressure(l)).unwrap();
            assert!((at - l).abs() <= 1e-10, "{at} {l}");
        }
        assert_eq!(b.stretch_at_pressure(1.0), None);
        // the asymmetric twin states: equal pressures, the amount of both balloons
        let (small, p, ratio) = b.twin_asymmetric(2.0).unwrap();
        assert!(small < 1.46 && (b.pressure(small) - p).abs() <= 1e-12);
        let both = (b.free_air_ratio(small) + b.free_air_ratio(2.0)) / 2.0;
        assert!((ratio - both).abs() <= 1e-12 * ratio);
        assert_eq!(b.twin_asymmetric(1.2), None);
        // the symmetric twins lose stability at the pressure maximum, once
        assert_eq!(b.twin_negative_eigenvalues(1.4, 1.4), 0);
        assert_eq!(b.twin_negative_eigenvalues(1.5, 1.5), 1);
        assert_eq!(b.twin_negative_eigenvalues(2.0, 2.0), 1);
    }
}
