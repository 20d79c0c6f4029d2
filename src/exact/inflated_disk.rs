//! Inflation of an initially flat, edge-clamped circular Mooney membrane (exact ODE solution).
//!
//! Reference configuration: flat disk of radius a and thickness H; a material point at
//! reference radius ρ ∈ [0, a] moves to (r(ρ), z(ρ)) on an axisymmetric surface. The edge is
//! clamped, r(a) = a, z(a) = 0, and a uniform follower pressure p acts normal to the deformed
//! surface from the concave (lower) side, lifting the pole to z(0) > 0.
//!
//! # Kinematics
//!
//! With s the deformed meridian arc length and θ the angle of the meridian tangent below the
//! horizontal (θ = 0 at the pole, dr/ds = cos θ, dz/ds = −sin θ):
//!
//! λ₁ = ds/dρ (meridional),  λ₂ = r/ρ (hoop),  κ₁ = dθ/ds,  κ₂ = sin θ / r,
//!
//! κ₁, κ₂ the principal curvatures (meridian and parallel, positive for a dome).
//!
//! # Equilibrium (membrane of revolution, no shear, normal load p)
//!
//! Tensions per unit deformed length T₁ = (H/λ₂)W̃₁, T₂ = (H/λ₁)W̃₂ (see [`crate::exact`],
//! W̃ᵢ = ∂W̃/∂λᵢ). Take the band between the parallels s and s + ds:
//!
//! * *tangential* balance: the meridional force 2πrT₁ changes along the band by
//!   d(2πrT₁); the hoop tensions on the two meridional cuts of a sector dφ give an in-plane
//!   resultant T₂ds dφ pointing towards the axis, whose component along the meridian is
//!   −T₂ ds dφ cos θ. Pressure has no tangential component, hence
//!   d(rT₁)/ds = T₂ cos θ;
//! * *normal* balance (Laplace): T₁κ₁ + T₂κ₂ = p.
//!
//! Since rT₁ = ρλ₂·(H/λ₂)W̃₁ = HρW̃₁ and ds = λ₁dρ, the tangential equation becomes the clean
//! d(ρW̃₁)/dρ = W̃₂ cos θ. Expanding with W̃₁ = W̃₁(λ₁, λ₂) and the normal equation with
//! κ₁ = θ′/λ₁, κ₂ = sin θ/(ρλ₂) gives the first-order system in ρ (′ = d/dρ):
//!
//! * λ₂′ = (λ₁ cos θ − λ₂)/ρ                      (from r = ρλ₂, r′ = λ₁ cos θ)
//! * λ₁′ = [W̃₂ cos θ − W̃₁ − W̃₁₂(λ₁ cos θ − λ₂)] / (ρ W̃₁₁)
//! * θ′  = [pλ₁λ₂/H − W̃₂ sin θ/ρ] / W̃₁
//! * z′  = −λ₁ sin θ
//!
//! plus the quadratures V′ = πr²λ₁ sin θ (enclosed volume, V = ∫πr²(−dz)) and
//! E′ = 2πρH W̃ (stored strain energy). These are the equations of Adkins & Rivlin (1952) /
//! Hart-Smith & Crisp (1967) in Lagrangian form; they are also the Euler–Lagrange equations of
//! Π = ∫₀ᵃ 2πρH W̃ dρ − pV, which the energy-balance test checks independently.
//!
//! # Pole series and shooting
//!
//! The system is singular at ρ = 0. For the regular solution with pole stretch λ₀ and
//! reference-length pole curvature k = θ′(0),
//!
//! λ₁ = λ₀ + Aρ² + O(ρ⁴), λ₂ = λ₀ + Bρ² + O(ρ⁴), θ = kρ + O(ρ³), z = −λ₀kρ²/2 + O(ρ⁴),
//!
//! with (w = W̃₁, α = W̃₁₁, β = W̃₁₂ at (λ₀, λ₀), by inserting into the system)
//!
//! k = pλ₀²/(2Hw) (pole equilibrium p = 2T₀κ₀, T₀ = Hw/λ₀, κ₀ = k/λ₀),
//! A = k²[(3β − α)λ₀ − 3w]/(16α),  B = (A − λ₀k²/2)/3.
//!
//! The series starts the integration at ρ₀ = 10⁻⁵a. The integration runs with fixed-step
//! RK4, a quarter of the steps uniform in ln ρ on [ρ₀, a/20] (where the 1/ρ terms live) and the
//! rest uniform in ρ on [a/20, a]. For a given λ₀ the unknown is the dimensionless pole
//! curvature u = κ₀a (equivalently p = 2Hwu/(λ₀a)); it is found from the edge condition
//! λ₂(a) = r(a)/a = 1 by bracketing (starting below the uniform-stretch spherical-cap
//! estimate u = φ/λ₀, sin φ/φ = 1/λ₀, and stepping up) and Illinois regula falsi. The shape
//! is unique for a given λ₀, whereas p(λ₀) need not be monotone (it has a maximum for the
//! neo-Hookean disk and for small C₂/C₁; between C₂/C₁ = 0.04 and 0.06 the maximum disappears),
//! which is why λ₀ is the parameter.
use super::{check_positive, ExactError, Mooney};
use std::f64::consts::PI;

/// Default number of RK4 steps used by [`inflated_disk`].
pub const DEFAULT_STEPS: usize = 4000;
/// Series start ρ₀/a.
const RHO0: f64 = 1e-5;

/// RK4 steps of [`inflated_disk_at_pressure`]'s scan for the first crossing (p to ~1e-7).
const SCAN_STEPS: usize = 500;
/// A scan point whose coarse |p − pressure| is below this fraction of the pressure is taken on
/// [`DEFAULT_STEPS`] (1000× the coarse error).
const SCAN_MARGIN: f64 = 1e-4;
/// End of the logarithmic stepping zone, fraction of a.
const RHO_LOG: f64 = 0.05;

/// Exact inflated shape of the clamped disk for one pole stretch.
#[derive(Debug, Clone)]
pub struct DiskSolution {
    /// Inflation pressure p (force per deformed area, acting on the concave side, +z).
    pub pressure: f64,
    /// Pole height z(0) above the clamped plane (> 0).
    pub pole_height: f64,
    /// Deformed meridian (ρ, r(ρ), z(ρ)) from the pole (ρ = 0, r = 0, z = pole height) to the
    /// clamp (a, a, 0), at every RK4 node.
    pub profile: Vec<(f64, f64, f64)>,
    /// Principal stretches (λ₁ meridional, λ₂ hoop) at the profile nodes (λ₀, λ₀ at the pole).
    pub stretches: Vec<(f64, f64)>,
    /// Volume enclosed between the membrane and the clamped plane, V = ∫₀ᵃ πr²(−z′) dρ.
    pub volume: f64,
    /// Stored strain energy E = ∫₀ᵃ 2πρH W̃(λ₁, λ₂) dρ.
    pub strain_energy: f64,
}

/// Exact inflation of an edge-clamped flat disk (radius a, thickness H, Mooney C₁, C₂) to pole
/// stretch λ₀ > 1: solves the membrane-of-revolution equations of the module docs
/// (d(ρW̃₁)/dρ = W̃₂ cos θ, T₁κ₁ + T₂κ₂ = p) by shooting on p for r(a) = a, with
/// [`DEFAULT_STEPS`] RK4 steps (relative accuracy ≈ 1e-11 or better, see the tests).
pub fn inflated_disk(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    pole_stretch: f64,
) -> Result<DiskSolution, ExactError> {
    inflated_disk_with_steps(c1, c2, radius, thickness, pole_stretch, DEFAULT_STEPS)
}

/// [`inflated_disk`] with an explicit number of RK4 steps (≥ 8), for convergence studies.
pub fn inflated_disk_with_steps(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    pole_stretch: f64,
    steps: usize,
) -> Result<DiskSolution, ExactError> {
    check_positive("C1", c1)?;
    if !(c2.is_finite() && c2 >= 0.0) {
        return Err(ExactError::InvalidInput {
            name: "C2",
            value: c2,
        });
    }
    check_positive("radius", radius)?;
    check_positive("thickness", thickness)?;
    if !(pole_stretch.is_finite() && pole_stretch > 1.0) {
        return Err(ExactError::InvalidInput {
            name: "pole_stretch",
            value: pole_stretch,
        });
    }
    if steps < 8 {
        return Err(ExactError::InvalidInput {
            name: "steps",
            value: steps as f64,
        });
    }
    let shooter = Shooter {
        m: Mooney { c1, c2 },
        a: radius,
        h: thickness,
        l0: pole_stretch,
        steps,
        rho0: RHO0,
        second_order: true,
    };
    let l0 = pole_stretch;
    let f = |u: f64| shooter.shoot(u, None).map(|y| y[1] - 1.0);

    // Uniform-stretch spherical cap: arc λ₀a = R_c φ, chord a = R_c sin φ.
    let phi = {
        let (mut lo, mut hi) = (0.0, PI);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if mid.sin() / mid > 1.0 / l0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let guess = phi / l0;

    // Bracket: F(lo) > 0 (too flat), F(hi) ≤ 0 or the shot curls over (too curved).
    let mut lo = 0.25 * guess;
    let mut flo = f(lo);
    let mut tries = 0;
    while !matches!(flo, Some(v) if v > 0.0) {
        lo *= 0.5;
        flo = f(lo);
        tries += 1;
        if tries > 60 {
            return Err(ExactError::NoBracket { pole_stretch });
        }
    }
    let mut flo = flo.unwrap();
    let mut hi;
    let mut fhi;
    tries = 0;
    loop {
        hi = lo * 1.1;
        fhi = f(hi);
        match fhi {
            Some(v) if v > 0.0 => {
                lo = hi;
                flo = v;
            }
            _ => break,
        }
        tries += 1;
        if tries > 400 {
            return Err(ExactError::NoBracket { pole_stretch });
        }
    }

    // Illinois regula falsi (bisection while the upper end is a failed, curled-over shot).
    let mut best = (lo, flo);
    let mut side = 0i32;
    for _ in 0..200 {
        let x = match fhi {
            Some(fh) => {
                let x = (lo * fh - hi * flo) / (fh - flo);
                if x > lo && x < hi {
                    x
                } else {
                    0.5 * (lo + hi)
                }
            }
            None => 0.5 * (lo + hi),
        };
        let fx = f(x);
        if let Some(v) = fx {
            if v.abs() < best.1.abs() {
                best = (x, v);
            }
            if v.abs() < 1e-14 {
                break;
            }
        }
        match fx {
            Some(v) if v > 0.0 => {
                lo = x;
                flo = v;
                if side == 1 {
                    if let Some(fh) = fhi.as_mut() {
                        *fh *= 0.5;
                    }
                }
                side = 1;
            }
            _ => {
                hi = x;
                fhi = fx;
                if side == -1 {
                    flo *= 0.5;
                }
                side = -1;
            }
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
    }
    let (u, res) = best;
    if res.is_nan() || res.abs() >= 1e-11 {
        return Err(ExactError::NotConverged {
            pole_stretch,
            residual: res.abs(),
        });
    }

    let mut rec = Record::default();
    let y = shooter
        .shoot(u, Some(&mut rec))
        .ok_or(ExactError::NotConverged {
            pole_stretch,
            residual: f64::NAN,
        })?;
    let z_end = y[3];
    let w = shooter.m.w1(l0, l0);
    let pressure = 2.0 * thickness * w * u / (l0 * radius);
    let profile = rec
        .nodes
        .iter()
        .map(|&(rho, r, z)| (rho, r, z - z_end))
        .collect();
    Ok(DiskSolution {
        pressure,
        pole_height: -z_end,
        profile,
        stretches: rec.stretches,
        volume: y[4],
        strain_energy: y[5],
    })
}

/// The exact shape at the pressure `pressure` — the first crossing of p(λ₀) = `pressure` for
/// λ₀ ∈ (1, stretch_max], the state a load-controlled path reaches first: scans 40 equal
/// intervals of λ₀ for the first sign change of p(λ₀) − `pressure`, then refines it by Illinois
/// regula falsi to |Δp| ≤ 1e-13·p (p(λ₀) is smooth; λ₀ is the shooting parameter, the pressure
/// is not, since p(λ₀) need not be monotone). [`ExactError::NotReached`] if the scan never
/// reaches it.
pub fn inflated_disk_at_pressure(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    pressure: f64,
    stretch_max: f64,
) -> Result<DiskSolution, ExactError> {
    check_positive("pressure", pressure)?;
    if !(stretch_max.is_finite() && stretch_max > 1.0) {
        return Err(ExactError::InvalidInput {
            name: "stretch_max",
            value: stretch_max,
        });
    }
    let g_with = |l: f64, steps: usize| {
        inflated_disk_with_steps(c1, c2, radius, thickness, l, steps).map(|s| s.pressure - pressure)
    };
    let g = |l: f64| g_with(l, DEFAULT_STEPS);
    let n = 40;
    let lam = |i: usize| 1.0 + (stretch_max - 1.0) * i as f64 / n as f64;
    // The scan on SCAN_STEPS RK4 steps (p to ~1e-7 relative, 8× cheaper), with every point
    // whose coarse |p − pressure| is within SCAN_MARGIN·pressure taken on DEFAULT_STEPS: a sign
    // the coarse p could get wrong is never read from it, so the first sign change is the one
    // the full-accuracy scan finds, and its ends are evaluated on DEFAULT_STEPS, as that scan's
    // were: the refinement below starts from the same bracket and gives the same solution.
    let sign_at = |l: f64| -> Result<f64, ExactError> {
        let coarse = g_with(l, SCAN_STEPS)?;
        if coarse.abs() > SCAN_MARGIN * pressure {
            Ok(coarse)
        } else {
            g(l)
        }
    };
    // p(1⁺) = 0 < pressure: start below it
    let mut lo = (1.0, -pressure);
    let mut bracket = None;
    for i in 1..=n {
        if sign_at(lam(i))? >= 0.0 {
            let hi = (lam(i), g(lam(i))?);
            // (a coarse sign beyond the margin that the accurate p contradicts would be a
            // broken margin: the scan then goes on from the accurate value)
            if hi.1 >= 0.0 {
                if i > 1 && lo.0 != lam(i - 1) {
                    lo = (lam(i - 1), g(lam(i - 1))?);
                }
                bracket = Some((lo, hi));
                break;
            }
            lo = hi;
        }
    }
    let Some((mut a, mut b)) = bracket else {
        return Err(ExactError::NotReached {
            pressure,
            stretch_max,
        });
    };
    // Illinois regula falsi on g(λ₀) = p(λ₀) − pressure, g(a) < 0 ≤ g(b)
    let mut side = 0i8;
    for _ in 0..200 {
        let l = (a.0 * b.1 - b.0 * a.1) / (b.1 - a.1);
        let gl = g(l)?;
        if gl.abs() <= 1e-13 * pressure || (b.0 - a.0) <= 1e-14 * l {
            return inflated_disk(c1, c2, radius, thickness, l);
        }
        if gl < 0.0 {
            a = (l, gl);
            if side == -1 {
                b.1 *= 0.5;
            }
            side = -1;
        } else {
            b = (l, gl);
            if side == 1 {
                a.1 *= 0.5;
            }
            side = 1;
        }
    }
    let l = 0.5 * (a.0 + b.0);
    inflated_disk(c1, c2, radius, thickness, l)
}

/// First local maximum of the disk pressure p(λ₀) for λ₀ ∈ (1, stretch_max]: returns
/// (λ₀ at the maximum, p_max). Scans 40 equal intervals of λ₀, then refines the first
/// interior maximum by golden-section search (λ₀ to ~1e-7, p to ~1e-13 relative).
/// [`ExactError::NoMaximum`] if p increases over the whole scan.
pub fn disk_pressure_maximum(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    stretch_max: f64,
) -> Result<(f64, f64), ExactError> {
    if !(stretch_max.is_finite() && stretch_max > 1.0) {
        return Err(ExactError::InvalidInput {
            name: "stretch_max",
            value: stretch_max,
        });
    }
    let p = |l: f64| inflated_disk(c1, c2, radius, thickness, l).map(|s| s.pressure);
    let n = 40;
    let lam = |i: usize| 1.0 + (stretch_max - 1.0) * i as f64 / n as f64;
    let mut prev = (1.0, 0.0);
    let mut cur = (lam(1), p(lam(1))?);
    for i in 2..=n {
        let next = (lam(i), p(lam(i))?);
        if cur.1 >= prev.1 && cur.1 > next.1 {
            // golden section on [prev, next]
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let (mut a, mut b) = (prev.0, next.0);
            let mut x1 = b - g * (b - a);
            let mut x2 = a + g * (b - a);
            let (mut f1, mut f2) = (p(x1)?, p(x2)?);
            while b - a > 1e-7 * b {
                if f1 > f2 {
                    b = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = b - g * (b - a);
                    f1 = p(x1)?;
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = a + g * (b - a);
                    f2 = p(x2)?;
                }
            }
            return Ok(if f1 > f2 { (x1, f1) } else { (x2, f2) });
        }
        prev = cur;
        cur = next;
    }
    Err(ExactError::NoMaximum { stretch_max })
}

#[derive(Default)]
struct Record {
    nodes: Vec<(f64, f64, f64)>,
    stretches: Vec<(f64, f64)>,
}

impl Record {
    fn push(&mut self, rho: f64, y: &State) {
        self.nodes.push((rho, rho * y[1], y[3]));
        self.stretches.push((y[0], y[1]));
    }
}

/// State [λ₁, λ₂, θ, z, V, E].
type State = [f64; 6];

struct Shooter {
    m: Mooney,
    a: f64,
    h: f64,
    l0: f64,
    steps: usize,
    /// series start ρ₀/a
    rho0: f64,
    /// include the O(ρ²) series terms (off only in a test)
    second_order: bool,
}

impl Shooter {
    /// dy/dρ of the module-doc system; `q` = p/H.
    #[inline]
    fn rhs(&self, q: f64, rho: f64, y: &State) -> State {
        let [l1, l2, th, ..] = *y;
        let (s, c) = th.sin_cos();
        let m = &self.m;
        let w1 = m.w1(l1, l2);
        let w2 = m.w1(l2, l1);
        let w11 = m.w11(l1, l2);
        let w12 = m.w12(l1, l2);
        let rl2 = l1 * c - l2; // ρ λ₂′
        let r = rho * l2;
        [
            (w2 * c - w1 - w12 * rl2) / (rho * w11),
            rl2 / rho,
            (q * l1 * l2 - w2 * s / rho) / w1,
            -l1 * s,
            PI * r * r * l1 * s,
            2.0 * PI * rho * self.h * m.w(l1, l2),
        ]
    }

    /// Integrate from the pole series to ρ = a for dimensionless pole curvature u = κ₀a.
    /// `None` if the meridian curls over (θ ≥ π), a stretch becomes non-positive or the state
    /// non-finite (all signs of a far too large curvature).
    fn shoot(&self, u: f64, mut rec: Option<&mut Record>) -> Option<State> {
        let (a, l0, m) = (self.a, self.l0, &self.m);
        let w = m.w1(l0, l0);
        let al = m.w11(l0, l0);
        let be = m.w12(l0, l0);
        let k = u * l0 / a;
        let q = 2.0 * w * k / (l0 * l0); // p/H from k = pλ₀²/(2Hw)
        let (ca, cb) = if self.second_order {
            let ca = k * k * ((3.0 * be - al) * l0 - 3.0 * w) / (16.0 * al);
            (ca, (ca - 0.5 * l0 * k * k) / 3.0)
        } else {
            (0.0, 0.0)
        };
        let rho0 = self.rho0 * a;
        let r2 = rho0 * rho0;
        let mut y: State = [
            l0 + ca * r2,
            l0 + cb * r2,
            k * rho0,
            -0.5 * l0 * k * r2,
            0.25 * PI * l0.powi(3) * k * r2 * r2,
            PI * r2 * self.h * m.w(l0, l0),
        ];
        if let Some(rec) = rec.as_deref_mut() {
            rec.nodes.push((0.0, 0.0, 0.0));
            rec.stretches.push((l0, l0));
            rec.push(rho0, &y);
        }
        let ok =
            |y: &State| y.iter().all(|v| v.is_finite()) && y[0] > 0.0 && y[1] > 0.0 && y[2] < PI;
        let n1 = (self.steps / 4).max(2);
        let n2 = (self.steps - n1).max(2);
        // Phase 1: t = ln ρ, dy/dt = ρ f(ρ, y).
        let (t0, t1) = (rho0.ln(), (RHO_LOG * a).ln());
        let dt = (t1 - t0) / n1 as f64;
        let g = |t: f64, y: &State| {
            let rho = t.exp();
            let d = self.rhs(q, rho, y);
            d.map(|v| v * rho)
        };
        for i in 0..n1 {
            let t = t0 + dt * i as f64;
            y = rk4(&g, t, &y, dt);
            if !ok(&y) {
                return None;
            }
            if let Some(rec) = rec.as_deref_mut() {
                rec.push((t + dt).exp(), &y);
            }
        }
        // Phase 2: uniform in ρ.
        let rb = RHO_LOG * a;
        let h = (a - rb) / n2 as f64;
        let f = |rho: f64, y: &State| self.rhs(q, rho, y);
        for i in 0..n2 {
            let rho = rb + h * i as f64;
            y = rk4(&f, rho, &y, h);
            if !ok(&y) {
                return None;
            }
            if let Some(rec) = rec.as_deref_mut() {
                let rho_next = if i + 1 == n2 {
                    a
                } else {
                    rb + h * (i + 1) as f64
                };
                rec.push(rho_next, &y);
            }
        }
        Some(y)
    }
}

#[inline]
fn rk4(f: &impl Fn(f64, &State) -> State, x: f64, y: &State, h: f64) -> State {
    let add = |y: &State, k: &State, s: f64| -> State { std::array::from_fn(|i| y[i] + s * k[i]) };
    let k1 = f(x, y);
    let k2 = f(x + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(x + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(x + h, &add(y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    // The paper's disk (Hart-Smith & Crisp / Oden–Kubitza scene): kg/cm², cm.
    const C1: f64 = 1.75;
    const C2: f64 = 1.75 / 9.5;
    const A: f64 = 2.54;
    const H: f64 = 0.02;

    #[test]
    fn the_state_at_a_pressure_is_the_state_of_its_stretch() {
        // round trip: the pressure of λ₀ = 5.5 gives back λ₀ = 5.5 and the same shape
        let at = inflated_disk(C1, C2, A, H, 5.5).unwrap();
        let back = inflated_disk_at_pressure(C1, C2, A, H, at.pressure, 12.0).unwrap();
        assert!(
            (back.stretches[0].0 - 5.5).abs() < 1e-8,
            "{:?}",
            back.stretches[0]
        );
        assert!((back.pole_height - at.pole_height).abs() < 1e-8 * at.pole_height);
        assert!((back.pressure / at.pressure - 1.0).abs() < 1e-12);
        // the paper's profile pressure lies past 5.5 (0.0927 < 0.097)
        let p = inflated_disk_at_pressure(C1, C2, A, H, 0.097, 12.0).unwrap();
        assert!(p.stretches[0].0 > 5.5 && p.stretches[0].0 < 7.0);
        // a pressure not reached below the scanned stretch, and bad input
        assert!(matches!(
            inflated_disk_at_pressure(C1, C2, A, H, 0.097, 3.0),
            Err(ExactError::NotReached { .. })
        ));
        for bad in [0.0, -1.0, f64::NAN] {
            assert!(inflated_disk_at_pressure(C1, C2, A, H, bad, 12.0).is_err());
        }
        assert!(inflated_disk_at_pressure(C1, C2, A, H, 0.097, 1.0).is_err());
    }

    #[test]
    fn exact_disk_boundary_conditions_and_shape() {
        for &l0 in &[1.01, 1.5, 3.0, 5.5, 8.0] {
            let s = inflated_disk(C1, C2, A, H, l0).unwrap();
            let &(rho, r, z) = s.profile.last().unwrap();
            assert_eq!(rho, A);
            assert!((r - A).abs() < 1e-11 * A, "r(a) = {r}");
            assert!(z.abs() < 1e-15);
            assert_eq!(s.profile[0], (0.0, 0.0, s.pole_height));
            assert!(s.pressure > 0.0 && s.pole_height > 0.0);
            // z decreases monotonically from the pole to the clamp (dome)
            for w in s.profile.windows(2) {
                assert!(w[1].2 <= w[0].2 + 1e-15);
            }
            // pole series: λ₁ = λ₂ = λ₀ at the pole
            assert!((s.stretches[1].0 - l0).abs() < 1e-6 && (s.stretches[1].1 - l0).abs() < 1e-6);
            // hoop stretch at the clamp is 1
            assert!((s.stretches.last().unwrap().1 - 1.0).abs() < 1e-11);
        }
    }

    /// Halving the RK4 step: differences drop by ≈ 16 (fourth order).
    #[test]
    fn exact_disk_step_convergence() {
        for &(c2, l0) in &[(C2, 5.5), (C2, 2.0), (0.0, 3.0)] {
            let sol: Vec<_> = [1000, 2000, 4000, 8000]
                .iter()
                .map(|&n| inflated_disk_with_steps(C1, c2, A, H, l0, n).unwrap())
                .collect();
            let dp: Vec<f64> = sol
                .windows(2)
                .map(|w| (w[1].pressure - w[0].pressure).abs())
                .collect();
            let dz: Vec<f64> = sol
                .windows(2)
                .map(|w| (w[1].pole_height - w[0].pole_height).abs())
                .collect();
            let dv: Vec<f64> = sol
                .windows(2)
                .map(|w| (w[1].volume - w[0].volume).abs())
                .collect();
            println!(
                "C2 = {c2:.4}, lambda0 = {l0}: p(1000,2000,4000,8000) = {:.14e} {:.14e} {:.14e} {:.14e}",
                sol[0].pressure, sol[1].pressure, sol[2].pressure, sol[3].pressure
            );
            let e = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{x:.3e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            println!(
                "  |dp| = {}\n  |dz0| = {}\n  |dV| = {}",
                e(&dp),
                e(&dz),
                e(&dv)
            );
            let p = sol[3].pressure;
            // error of the default (4000 steps) solution, estimated by Richardson
            assert!(dp[2] < 1e-10 * p, "dp {dp:?}");
            assert!(dz[2] < 1e-10 * sol[3].pole_height, "dz {dz:?}");
            // fourth-order convergence where above round-off
            if dp[0] > 1e-12 * p {
                let ratio = dp[0] / dp[1];
                assert!(ratio > 10.0 && ratio < 25.0, "ratio {ratio}");
            }
        }
    }

    /// The O(ρ²) pole series: starting the integration at ρ₀ = 1e-3a instead of 1e-5a changes
    /// the edge state by O(ρ₀⁴) with the series, by O(ρ₀²) with the leading term only.
    #[test]
    fn exact_disk_pole_series_start() {
        let l0 = 5.5;
        let s = inflated_disk(C1, C2, A, H, l0).unwrap();
        let mk = |rho0: f64, second_order: bool| Shooter {
            m: Mooney { c1: C1, c2: C2 },
            a: A,
            h: H,
            l0,
            steps: DEFAULT_STEPS,
            rho0,
            second_order,
        };
        let w = mk(RHO0, true).m.w1(l0, l0);
        let u = s.pressure * l0 * A / (2.0 * H * w);
        let base = mk(RHO0, true).shoot(u, None).unwrap();
        assert!((base[1] - 1.0).abs() < 1e-11);
        let far = mk(1e-3, true).shoot(u, None).unwrap();
        let crude = mk(1e-3, false).shoot(u, None).unwrap();
        let d2 = (far[1] - base[1]).abs();
        let d0 = (crude[1] - base[1]).abs();
        println!("edge hoop stretch change, start at 1e-3 a: with O(rho^2) series {d2:.3e}, leading term only {d0:.3e}");
        assert!(d2 < 1e-10 && d0 > 100.0 * d2);
    }

    /// λ₀ → 1: p → 0 like (λ₀ − 1)^{3/2} and the pole height like (λ₀ − 1)^{1/2} (the
    /// neo-Hookean sheet behaves as a Föppl–Hencky membrane), with O(λ₀ − 1) corrections; the
    /// shape is a shallow cap: pole height within 2 % of the uniform-stretch spherical cap,
    /// z₀ ≈ a√(6(λ₀ − 1))/2, and profile within a few % of the paraboloid z₀(1 − ρ²/a²).
    #[test]
    fn exact_disk_small_deflection_limit() {
        let eps = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6];
        let mut cp = vec![];
        for &e in &eps {
            let s = inflated_disk(C1, 0.0, A, H, 1.0 + e).unwrap();
            let z0 = s.pole_height;
            let maxdev = s
                .profile
                .iter()
                .map(|&(rho, _, z)| (z / z0 - (1.0 - (rho / A).powi(2))).abs())
                .fold(0.0, f64::max);
            let cap = 0.5 * A * (6.0 * e).sqrt();
            println!(
                "eps = {e:.0e}: p = {:.6e}, p/eps^1.5 = {:.8}, z0/(a eps^0.5) = {:.8}, z0/z_cap = {:.5}, max |z/z0 - (1 - rho^2/a^2)| = {maxdev:.4}",
                s.pressure,
                s.pressure / e.powf(1.5),
                z0 / (A * e.sqrt()),
                z0 / cap
            );
            assert!(maxdev < 0.05);
            assert!((z0 / cap - 1.0).abs() < 0.02);
            cp.push((s.pressure / e.powf(1.5), z0 / e.sqrt()));
        }
        // successive differences shrink ~10× per decade of ε (Richardson-type limit)
        for i in 0..eps.len() - 2 {
            let r1 = (cp[i + 1].0 - cp[i].0) / (cp[i + 2].0 - cp[i + 1].0);
            let r2 = (cp[i + 1].1 - cp[i].1) / (cp[i + 2].1 - cp[i + 1].1);
            assert!(r1 > 7.0 && r1 < 13.0 && r2 > 7.0 && r2 < 13.0, "{r1} {r2}");
        }
    }

    /// Energy balance along the loading path: ∫ p dV = E(λ₀*). Integrated in s = √(λ₀ − 1)
    /// (p ∝ s³, V ∝ s near the flat state, both smooth in s) with 10-point Gauss–Legendre on
    /// three panels ending at λ₀ = 1.5, 3, 5.5; dV/ds by fourth-order central differences.
    #[test]
    fn exact_disk_energy_balance() {
        let steps = 2000;
        let solve = |s: f64| inflated_disk_with_steps(C1, C2, A, H, 1.0 + s * s, steps).unwrap();
        let g = crate::quadrature::gauss_legendre::<f64>(10).unwrap();
        let (x, w) = (g.nodes(), g.weights());
        let ds = 0.5f64.sqrt(); // s panels [0, √.5], [√.5, √2], [√2, √4.5]
        let mut work = 0.0;
        for panel in 0..3 {
            let (sa, sb) = (panel as f64 * ds, (panel + 1) as f64 * ds);
            for j in 0..10 {
                let s = 0.5 * (sa + sb) + 0.5 * (sb - sa) * x[j];
                let h = 1e-3 * s.min(0.25);
                let v = |t: f64| solve(s + t * h).volume;
                let dvds = (8.0 * (v(1.0) - v(-1.0)) - (v(2.0) - v(-2.0))) / (12.0 * h);
                work += 0.5 * (sb - sa) * w[j] * solve(s).pressure * dvds;
            }
            let lend = 1.0 + sb * sb;
            let e = solve(sb).strain_energy;
            let rel = (work - e).abs() / e;
            println!(
                "lambda0 = {lend:.2}: int p dV = {work:.12e}, E = {e:.12e}, rel diff = {rel:.2e}"
            );
            assert!(rel < 1e-5, "energy balance at {lend}: {rel}");
        }
    }

    /// The paper's case; the numbers requested by the brief. With C₂ = C₁/9.5 the disk's
    /// p(λ₀) has no interior maximum on (1, 8] (it rises with an inflection, unlike the free
    /// balloon with the same constants); the neo-Hookean disk does have one.
    #[test]
    fn exact_disk_paper_case() {
        let s = inflated_disk(C1, C2, A, H, 5.5).unwrap();
        println!(
            "paper disk lambda0 = 5.5: p = {:.10e} kg/cm^2, pole height = {:.10} cm, V = {:.8e} cm^3",
            s.pressure, s.pole_height, s.volume
        );
        let pr = |c2: f64, l: f64| inflated_disk(C1, c2, A, H, l).unwrap().pressure;
        // scan (1, 8]
        let scan: Vec<(f64, f64)> = (1..=70)
            .map(|i| {
                let l = 1.0 + 0.1 * i as f64;
                (l, pr(C2, l))
            })
            .collect();
        let slopes: Vec<(f64, f64)> = scan
            .windows(2)
            .map(|w| (0.5 * (w[0].0 + w[1].0), (w[1].1 - w[0].1) / 0.1))
            .collect();
        let min_slope =
            slopes
                .iter()
                .cloned()
                .fold((0.0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
        println!(
            "paper disk: p(lambda0) increasing on (1,8]: max p = p(8) = {:.10e}; flattest at lambda0 ~ {:.2} (dp/dlambda0 = {:.4e})",
            scan.last().unwrap().1, min_slope.0, min_slope.1
        );
        assert!(slopes.iter().all(|&(_, d)| d > 0.0));
        assert!(matches!(
            disk_pressure_maximum(C1, C2, A, H, 8.0),
            Err(ExactError::NoMaximum { .. })
        ));
        // neo-Hookean disk: a genuine maximum, stationary and the largest value on the scan
        let (lm, pm) = disk_pressure_maximum(C1, 0.0, A, H, 8.0).unwrap();
        println!(
            "neo-Hookean disk (C1 = 1.75): first max of p at lambda0 = {lm:.8}, p = {pm:.10e}"
        );
        let d = 1e-3;
        let (pl, pu) = (pr(0.0, lm - d), pr(0.0, lm + d));
        assert!(pl < pm && pu < pm);
        assert!(
            ((pu - pl) / (2.0 * d)).abs() < 1e-6 * pm,
            "slope at the maximum"
        );
        for i in 1..=70 {
            assert!(pr(0.0, 1.0 + 0.1 * i as f64) <= pm * (1.0 + 1e-13));
        }
    }
}
