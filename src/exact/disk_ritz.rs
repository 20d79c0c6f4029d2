//! Inflated clamped Mooney disk by a spectral Ritz method — an independent cross-check of the
//! shooting solution [`crate::exact::inflated_disk::inflated_disk`] (different formulation, different
//! discretisation, no shared code beyond the problem data).
//!
//! # Formulation
//!
//! Flat disk of radius a, thickness H, incompressible Mooney membrane, clamped rim, follower
//! pressure p from below. Total potential (the pressure on a closed volume with a fixed rim is
//! conservative): Π = 2πH ∫₀ᵃ W̃(λ₁, λ₂) ρ dρ − pV, V = ∫₀ᵃ πr²(−z′) dρ, with
//! λ₁ = √(r′² + z′²), λ₂ = r/ρ. In x = ρ/a, r = a x f(x), z = a ζ(x), P = pa/(2H):
//!
//!   Π/(2πHa²) = ∫₀¹ [x W̃(λ₁, λ₂) − P x² f² (−ζ′)] dx,  λ₁ = √((f + x f′)² + ζ′²), λ₂ = f.
//!
//! # Discretisation
//!
//! f = 1 + (1 − x²) Σ_{k<N} α_k T_k(2x² − 1), ζ = (1 − x²) Σ_{k<N} β_k T_k(2x² − 1): even in x
//! (regular at the pole), clamped at the rim (f(1) = 1, ζ(1) = 0) by construction. The integral
//! is taken by Gauss–Legendre with 3N + 20 points; the local energy density is differentiated
//! by forward AD (num-dual) in (f, f′, ζ′) and chained with the (linear) basis by hand.
//!
//! For a prescribed pole stretch λ₀ = f(0) the unknowns (α, β, P) solve ∇_{α,β}Π = 0 together
//! with f(0) = λ₀ by Newton's method, continued in λ₀ from 1.05 (start: a parabolic cap with the
//! small-strain tension) in equal steps. The solution is analytic in x², so the error decays
//! exponentially with N (test `disk_ritz_converges`; Hart-Smith & Crisp disk, λ₀ = 5.5):
//!
//! | N  | p, kg/cm²      | z(0), cm     |
//! |----|----------------|--------------|
//! | 8  | 0.092711233913 | 9.8210178780 |
//! | 12 | 0.092714021525 | 9.8218204317 |
//! | 16 | 0.092714003936 | 9.8218135693 |
//! | 24 | 0.092714003387 | 9.8218134192 |
//!
//! and the shooting solution (4000 RK4 steps) gives 0.092714003387 and 9.8218134192.
use crate::quadrature::gauss_legendre_f64;
use nalgebra::{DMatrix, DVector, SVector};
use num_dual::{Dual2SVec64, DualNum};

/// Result of [`disk_ritz`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskRitz {
    /// Pressure p.
    pub pressure: f64,
    /// Pole height z(0).
    pub pole_height: f64,
}

/// Mooney W̃(λ₁, λ₂) (incompressible), generic for AD.
fn mooney<T: DualNum<Primitive = f64> + Copy>(c1: f64, c2: f64, l1: T, l2: T) -> T {
    let j2 = (l1 * l2) * (l1 * l2);
    (l1 * l1 + l2 * l2 + j2.recip() - 3.0) * c1
        + ((l1 * l1).recip() + (l2 * l2).recip() + j2 - 3.0) * c2
}

/// Basis values at x: φ_k = (1 − x²)T_k(2x² − 1) and dφ_k/dx.
fn basis(n: usize, x: f64) -> (Vec<f64>, Vec<f64>) {
    let t = 2.0 * x * x - 1.0;
    let (mut tk, mut dk) = (vec![0.0; n], vec![0.0; n]); // T_k(t), dT_k/dt
    for k in 0..n {
        match k {
            0 => {
                tk[0] = 1.0;
                dk[0] = 0.0;
            }
            1 => {
                tk[1] = t;
                dk[1] = 1.0;
            }
            _ => {
                tk[k] = 2.0 * t * tk[k - 1] - tk[k - 2];
                dk[k] = 2.0 * tk[k - 1] + 2.0 * t * dk[k - 1] - dk[k - 2];
            }
        }
    }
    let v = (0..n).map(|k| (1.0 - x * x) * tk[k]).collect();
    let d = (0..n)
        .map(|k| -2.0 * x * tk[k] + (1.0 - x * x) * dk[k] * 4.0 * x)
        .collect();
    (v, d)
}

/// Pressure and pole height of the clamped Mooney disk at pole stretch `pole_stretch`, with
/// `modes` basis functions per field and `steps` continuation steps in the pole stretch.
pub fn disk_ritz(
    c1: f64,
    c2: f64,
    radius: f64,
    thickness: f64,
    pole_stretch: f64,
    modes: usize,
    steps: usize,
) -> Result<DiskRitz, super::ExactError> {
    super::check_positive("radius", radius)?;
    super::check_positive("thickness", thickness)?;
    super::check_positive("c1", c1)?;
    if !(c2 >= 0.0 && pole_stretch > 1.05 && modes >= 2 && steps >= 1) {
        return Err(super::ExactError::InvalidInput {
            name: "pole_stretch",
            value: pole_stretch,
        });
    }
    let n = modes;
    // Gauss–Legendre on [0, 1]
    let quad: Vec<(f64, f64, Vec<f64>, Vec<f64>)> = gauss_legendre_f64(3 * n + 20)
        .map_err(|_| super::ExactError::InvalidInput {
            name: "modes",
            value: n as f64,
        })?
        .into_iter()
        .map(|(xi, wi)| {
            let x = (xi + 1.0) / 2.0;
            let (v, d) = basis(n, x);
            (x, wi / 2.0, v, d)
        })
        .collect();
    // unknowns u = (α_0..α_{n−1}, β_0..β_{n−1}, P)
    let m = 2 * n + 1;
    let residual_and_jacobian = |u: &DVector<f64>, l0: f64| -> (DVector<f64>, DMatrix<f64>) {
        let pp = u[m - 1];
        let mut g = DVector::zeros(m);
        let mut k = DMatrix::zeros(m, m);
        for (x, w, v, d) in &quad {
            let x = *x;
            let (mut f, mut fp, mut zp) = (1.0, 0.0, 0.0);
            for j in 0..n {
                f += u[j] * v[j];
                fp += u[j] * d[j];
                zp += u[n + j] * d[j];
            }
            let e = |q: SVector<Dual2SVec64<3>, 3>| {
                let (f, fp, zp) = (q[0], q[1], q[2]);
                let a = f + fp * x;
                let l1 = (a * a + zp * zp).sqrt();
                mooney(c1, c2, l1, f) * x + f * f * zp * (pp * x * x)
            };
            let (_, ge, he) = num_dual::hessian(e, &SVector::from([f, fp, zp]));
            // dV-part of the gradient (∂/∂P of ∇e): (2x²fζ′, 0, x²f²)
            let gv = [2.0 * x * x * f * zp, 0.0, x * x * f * f];
            // B: rows (f, f′, ζ′), columns unknowns
            let col = |i: usize| -> [f64; 3] {
                if i < n {
                    [v[i], d[i], 0.0]
                } else {
                    [0.0, 0.0, d[i - n]]
                }
            };
            for i in 0..2 * n {
                let bi = col(i);
                g[i] += w * (0..3).map(|a| bi[a] * ge[a]).sum::<f64>();
                k[(i, m - 1)] += w * (0..3).map(|a| bi[a] * gv[a]).sum::<f64>();
                for j in 0..2 * n {
                    let bj = col(j);
                    let mut s = 0.0;
                    for a in 0..3 {
                        for b in 0..3 {
                            s += bi[a] * he[(a, b)] * bj[b];
                        }
                    }
                    k[(i, j)] += w * s;
                }
            }
        }
        // constraint f(0) = λ₀: φ_k(0) = T_k(−1) = (−1)^k
        let mut c = -(l0 - 1.0);
        for j in 0..n {
            let s = if j % 2 == 0 { 1.0 } else { -1.0 };
            c += u[j] * s;
            k[(m - 1, j)] = s;
        }
        g[m - 1] = c;
        (g, k)
    };
    // start: λ₀ = 1.05, parabolic cap ζ = h₀(1 − x²) with a stretch ≈ 1 + (2/3)h₀², uniform
    // hoop excess, pressure from p = 2Tκ with the small-strain biaxial tension T = 12(C₁+C₂)εH
    let l_start = 1.05;
    let eps = l_start - 1.0;
    let h0 = (1.5 * eps).sqrt();
    let mut u = DVector::zeros(m);
    u[0] = eps;
    u[n] = h0;
    u[m - 1] = 12.0 * (c1 + c2) * eps * 2.0 * h0 / 2.0;
    let mut hist: Vec<(f64, DVector<f64>)> = Vec::new();
    for s in 0..=steps {
        let l0 = l_start + (pole_stretch - l_start) * s as f64 / steps as f64;
        if hist.len() >= 2 {
            // linear predictor from the last two solutions
            let (la, ua) = &hist[hist.len() - 2];
            let (lb, ub) = &hist[hist.len() - 1];
            u = ub + (ub - ua) * ((l0 - lb) / (lb - la));
        }
        let mut ok = false;
        for _ in 0..60 {
            let (g, k) = residual_and_jacobian(&u, l0);
            let d = k.lu().solve(&g).ok_or(super::ExactError::NotConverged {
                pole_stretch: l0,
                residual: g.norm(),
            })?;
            // damp large steps (only in the first solve from the rough start)
            let scale = (0.5 / d.amax()).min(1.0);
            u -= &d * scale;
            if scale == 1.0 && d.amax() < 1e-13 {
                ok = true;
                break;
            }
        }
        if !ok {
            let (g, _) = residual_and_jacobian(&u, l0);
            if g.amax() > 1e-10 {
                return Err(super::ExactError::NotConverged {
                    pole_stretch: l0,
                    residual: g.amax(),
                });
            }
        }
        hist.push((l0, u.clone()));
    }
    let pole_height = radius
        * u.rows(n, n)
            .iter()
            .enumerate()
            .map(|(k, b)| if k % 2 == 0 { *b } else { -*b })
            .sum::<f64>();
    Ok(DiskRitz {
        pressure: u[m - 1] * 2.0 * thickness / radius,
        pole_height,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exponential convergence in N and agreement with the shooting solution of
    /// [`crate::exact::inflated_disk`] (Hart-Smith & Crisp disk, λ₀ = 5.5).
    #[test]
    fn disk_ritz_converges() {
        let (c1, c2, a, h) = (1.75, 1.75 / 9.5, 2.54, 0.02);
        let mut ps = Vec::new();
        for n in [8, 12, 16, 24] {
            let r = disk_ritz(c1, c2, a, h, 5.5, n, 40).unwrap();
            eprintln!(
                "N = {n}: p = {:.12}, z0 = {:.10}",
                r.pressure, r.pole_height
            );
            ps.push(r.pressure);
        }
        let shoot = crate::exact::inflated_disk::inflated_disk(c1, c2, a, h, 5.5).unwrap();
        eprintln!(
            "shooting: p = {:.12}, z0 = {:.10}",
            shoot.pressure, shoot.pole_height
        );
        // exponential convergence: the error against N = 24 falls by 153 from N = 8 to 12 and
        // by 33 from 12 to 16 (measured); require at least a decade per refinement
        assert!((ps[2] - ps[3]).abs() < 0.1 * (ps[1] - ps[3]).abs());
        assert!((ps[1] - ps[3]).abs() < 0.1 * (ps[0] - ps[3]).abs());
        // the two independent solutions agree to the converged Ritz accuracy
        assert!((ps[3] - shoot.pressure).abs() < 1e-9 * shoot.pressure);
    }
}
