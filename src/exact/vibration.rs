//! Closed-form small vibrations of prestressed Mooney membranes (Oden & Kubitza §3, Eqs. 31–33,
//! specialised), in plain `f64`.
//!
//! **Prestressed clamped disk.** A flat disk of radius R and thickness H stretched equibiaxially
//! by λ and clamped carries the uniform tension (see [`crate::exact`]) T = 2H(1 − λ⁻⁶)(C₁ + λ²C₂)
//! per unit current length, on the current radius a = λR, with mass ρ₀H/λ² per unit current
//! area (ρ₀ per unit reference volume). Linearised about the flat state the transverse motion w
//! obeys T∇²w = (ρ₀H/λ²) ẅ (the in-plane motion decouples), w = 0 at r = a: w = J_m(kr) cos mθ,
//! J_m(ka) = 0, so ω_mn = (j_mn/a) √(T λ²/(ρ₀H)).
//!
//! **Breathing of a pressurised sphere.** A thin Mooney sphere of radius R, thickness H, density
//! ρ₀ at stretch λ under a gas pressure p held constant: kinetic energy ½(4πR²Hρ₀)(Rλ̇)², potential
//! V(λ) = 4πR²H W(λ) − p (4/3)πR³λ³ with W(λ) = C₁(2λ² + λ⁻⁴ − 3) + C₂(2λ⁻² + λ⁴ − 3). Equilibrium
//! V′ = 0 gives p = H W′/(Rλ²); the breathing frequency is ω² = V″/(4πR⁴Hρ₀)
//! = (W″ − 2W′/λ)/(ρ₀R²) = λ² p′(λ)/(ρ₀RH), which vanishes with dp/dλ at the pressure maximum
//! and is negative beyond it (the sphere is unstable under pressure control there).
//! W′ = 4(λ − λ⁻⁵)(C₁ + λ²C₂), W″ = C₁(4 + 20λ⁻⁶) + C₂(12λ⁻⁴ + 12λ²).

/// Zeros j_mn of the Bessel functions J_m (Abramowitz & Stegun Table 9.5), m = 0…5, n = 1…3.
pub const BESSEL_ZEROS: [[f64; 3]; 6] = [
    [
        2.404_825_557_695_773,
        5.520_078_110_286_311,
        8.653_727_912_911_013,
    ],
    [
        3.831_705_970_207_512,
        7.015_586_669_815_619,
        10.173_468_135_062_72,
    ],
    [
        5.135_622_301_840_683,
        8.417_244_140_399_865,
        11.619_841_172_149_06,
    ],
    [
        6.380_161_895_923_984,
        9.761_023_129_981_67,
        13.015_200_721_698_43,
    ],
    [
        7.588_342_434_503_805,
        11.064_709_488_501_19,
        14.372_536_671_617_59,
    ],
    [
        8.771_483_815_959_954,
        12.338_604_197_466_94,
        15.700_174_079_711_67,
    ],
];

/// Tension per unit current length of a Mooney membrane stretched equibiaxially by λ:
/// T = 2H(1 − λ⁻⁶)(C₁ + λ²C₂).
pub fn equibiaxial_tension(c1: f64, c2: f64, thickness: f64, stretch: f64) -> f64 {
    2.0 * thickness * (1.0 - stretch.powi(-6)) * (c1 + stretch * stretch * c2)
}

/// ω_mn (rad/s) of the clamped disk of reference radius R and thickness H stretched by λ:
/// (j_mn/(λR)) √(Tλ²/(ρ₀H)), `None` beyond the tabulated zeros (m ≤ 5, n ≤ 3).
#[allow(clippy::too_many_arguments)]
pub fn prestressed_disk_frequency(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    density: f64,
    stretch: f64,
    m: usize,
    n: usize,
) -> Option<f64> {
    let j = *BESSEL_ZEROS.get(m)?.get(n.checked_sub(1)?)?;
    let t = equibiaxial_tension(c1, c2, thickness, stretch);
    let areal = density * thickness / (stretch * stretch);
    Some(j / (stretch * radius) * (t / areal).sqrt())
}

/// Breathing ω² ((rad/s)²) of the Mooney sphere at stretch λ under constant pressure:
/// (W″ − 2W′/λ)/(ρ₀R²).
pub fn balloon_breathing_omega2(c1: f64, c2: f64, radius: f64, density: f64, stretch: f64) -> f64 {
    let l = stretch;
    let w1 = 4.0 * (l - l.powi(-5)) * (c1 + l * l * c2);
    let w2 = c1 * (4.0 + 20.0 * l.powi(-6)) + c2 * (12.0 * l.powi(-4) + 12.0 * l * l);
    (w2 - 2.0 * w1 / l) / (density * radius * radius)
}
