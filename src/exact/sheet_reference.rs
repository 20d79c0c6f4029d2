//! Independent reference for the clamped rubber sheet of Oden & Kubitza §6.3
//! ([`crate::scenes::sheet`]): biquadratic (Q9) Lagrange elements, own assembly, own banded
//! Cholesky, own Newton. Nothing from `membrane`, `assemble` or `solve` is used.
//!
//! # Problem
//!
//! A square sheet of side 2a = 20 cm and thickness H = 0.127 cm, incompressible Mooney solid
//! (C₁ = 1.75, C₂ = 0.15 kg/cm²). Two opposite edges sit in rigid grips that are pulled apart to
//! twice the original length, with no lateral slip (clamped); the other two edges are free. The
//! sheet stays flat, so the unknowns are the in-plane displacements u(X, Y). By symmetry the
//! quarter 0 ≤ X, Y ≤ a is solved:
//!
//! * X = 0 (centre line): u_x = 0; Y = 0 (centre line): u_y = 0;
//! * X = a (grip): u_x = (λ − 1)a with λ = 2, u_y = 0 (clamped; the sliding-grip variant leaves
//!   u_y free and gives homogeneous uniaxial tension);
//! * Y = a: traction free.
//!
//! With F = I + ∇u (2 × 2), C = FᵀF, I = tr C = |F|², J = det F and the thickness stretch from
//! incompressibility λ₃ = 1/√det C = 1/J, the Mooney energy per unit reference volume is
//!
//! W(F) = C₁(I + J⁻² − 3) + C₂(I J⁻² + J² − 3)
//!
//! (I₁ = tr C + λ₃², I₂ = λ₃⁻² + λ₃² tr C). The equilibrium state minimises
//! Π(u) = ∫ H W(F) dA over the quarter subject to the displacement conditions. The first
//! Piola tension and its derivative are
//!
//! P = 2W_I F + W_J cof F,
//! A = ∂P/∂F = 2W_I 𝟙 + 2W_IJ (F ⊗ cof F + cof F ⊗ F) + W_JJ cof F ⊗ cof F + W_J ∂²J/∂F²,
//!
//! W_I = C₁ + C₂J⁻², W_J = −2C₁J⁻³ − 2C₂IJ⁻³ + 2C₂J, W_IJ = −2C₂J⁻³, W_JJ = 6C₁J⁻⁴ + 6C₂IJ⁻⁴ + 2C₂.
//!
//! **Edge force.** The total grip force of the whole sheet is twice the quarter's, and the
//! quarter's is the consistent reaction Σ_{grip nodes} R_x with R = ∫ H Pᵢ_A ∂N/∂X_A dA the
//! internal nodal force, i.e. dΠ_h/d(grip displacement): an energy quantity, so it converges
//! at the energy rate.
//!
//! # Discretisation
//!
//! n × n tensor-product Q9 elements on the quarter, straight-sided rectangles (mid-side and
//! centre nodes at the midpoints, so the map is affine), 4 × 4 Gauss quadrature. The solution is
//! singular at the corner (a, a) where the clamped grip meets the free edge (the other corners
//! are regular: reflection about the centre lines turns them into interior points of a straight
//! clamped or free edge). Element edges are graded toward X = a and Y = a by
//! x_k = a(1 − (1 − k/n)^p), p = [`GRADING`] = 3; refining n with p fixed is a systematic
//! refinement in h = 1/n, so Richardson extrapolation in 1/n applies with the observed order
//! estimated from three levels (not assumed).
//!
//! Load stepping: the grip displacement is raised in [`STEPS`] equal steps; step 1 starts from
//! the homogeneous field u_x = s(λ − 1)X, later steps from the previous solution scaled by the
//! ratio of the loads (exact for the prescribed values, so Newton increments vanish on the
//! constrained dofs). Newton on the full tangent, solved by a banded Cholesky factorisation
//! (failure = loss of positive definiteness, reported as an error), halving the step while any
//! Gauss point has J ≤ 0; converged when the largest free residual is below 10⁻¹⁰ H C₁ a and
//! the increment below 10⁻¹² a.
//!
//! # Convergence (a = 10 cm, p = 3, 10 load steps)
//!
//! Total grip force F_n of the whole sheet, kg; q and F∞ from three-level Richardson
//! extrapolation ending at that row ([`richardson`]):
//!
//! | n  | dofs   | F_n (kg)       | F_n − F_n/2 | observed q | F∞ (kg)        | ∣F∞ − F_n∣ |
//! |----|--------|----------------|-------------|------------|----------------|-----------|
//! | 2  | 50     | 16.7721507737  |             |            |                |           |
//! | 4  | 162    | 16.7650974310  | −7.05e−3    |            |                |           |
//! | 8  | 578    | 16.7646165071  | −4.81e−4    | 3.874      | 16.7645813164  | 3.5e−5    |
//! | 16 | 2178   | 16.7645869101  | −2.96e−5    | 4.022      | 16.7645849692  | 1.9e−6    |
//! | 32 | 8450   | 16.7645850557  | −1.85e−6    | 3.996      | 16.7645849317  | 1.2e−7    |
//! | 64 | 33282  | 16.7645849397  | −1.16e−7    | 3.999      | 16.7645849320  | 7.7e−9    |
//!
//! The observed order settles at 4 (the energy rate h^{2k} of quadratic elements: the grading
//! removes the corner's pollution). Cross-checks (not in the tests): a uniform mesh (p = 1)
//! converges at q ≈ 2.1 to 16.764583 (n = 4, 8, 16) and p = 2 at q ≈ 3.8 to 16.7645849; 5 or
//! 20 load steps give the same forces to all printed digits. Recorded:
//! F = [`EDGE_FORCE_KG`] = 16.764584932 kg, with [`EDGE_FORCE_ERR_KG`] = 1.2 × 10⁻⁷ kg (the
//! last difference ∣F₆₄ − F₃₂∣, fifteen times the extrapolation correction). The CST scene
//! converges to the same value: its own extrapolation from n = 8, 16, 32 (q = 1.80) is
//! 16.76451 ± 0.0016 kg. The paper's 16.32 kg is for Fig. 9's geometry, which the text does
//! not give (see [`crate::scenes::sheet`]).
use super::{check_positive, ExactError};

/// Edge-grading exponent p of x_k = a(1 − (1 − k/n)^p).
pub const GRADING: f64 = 3.0;
/// Load steps to the final stretch.
pub const STEPS: usize = 10;

/// Richardson-extrapolated total grip force of the 20 cm clamped sheet, kg (from
/// [`convergence_study`] with n = 16, 32, 64; recomputed by the ignored test).
pub const EDGE_FORCE_KG: f64 = 16.764_584_932;
/// Error bound of [`EDGE_FORCE_KG`], kg: the last difference ∣F₆₄ − F₃₂∣ = 1.16 × 10⁻⁷,
/// fifteen times the extrapolation correction ∣F∞ − F₆₄∣ = 7.7 × 10⁻⁹.
pub const EDGE_FORCE_ERR_KG: f64 = 1.2e-7;

/// The sheet (kg, cm).
#[derive(Debug, Clone, Copy)]
pub struct SheetProblem {
    /// Half the side length, a, cm.
    pub half: f64,
    /// Thickness H, cm.
    pub thickness: f64,
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Final length / initial length.
    pub stretch: f64,
    /// Whether the grips hold the edge laterally (true) or let it slide (false).
    pub clamped: bool,
}

impl SheetProblem {
    /// §6.3 with a 20 cm square and clamped grips, as in [`crate::scenes::sheet`].
    pub fn paper() -> Self {
        Self {
            half: 10.0,
            thickness: 0.127,
            c1: 1.75,
            c2: 0.15,
            stretch: 2.0,
            clamped: true,
        }
    }
}

/// One discretisation level.
#[derive(Debug, Clone, Copy)]
pub struct Level {
    /// Q9 elements per side of the quarter.
    pub n: usize,
    /// Displacement unknowns (constrained ones included).
    pub dofs: usize,
    /// Total grip force of the whole sheet at the final stretch, kg.
    pub edge_force_kg: f64,
    /// Newton iterations over all load steps.
    pub iterations: usize,
}

/// Three-level Richardson extrapolation in h = 1/n with n, 2n, 4n.
#[derive(Debug, Clone, Copy)]
pub struct Extrapolation {
    /// Observed order q = log₂((F_n − F_2n)/(F_2n − F_4n)).
    pub order: f64,
    /// F_4n + (F_4n − F_2n)/(2^q − 1).
    pub value: f64,
    /// |value − F_4n|, the size of the correction.
    pub error: f64,
}

/// Richardson extrapolation of three values on meshes n, 2n, 4n; `None` if the differences do
/// not have one sign (no asymptotic regime).
pub fn richardson(f: [f64; 3]) -> Option<Extrapolation> {
    let (d1, d2) = (f[0] - f[1], f[1] - f[2]);
    if !(d1 * d2 > 0.0) || !(d1.abs() > d2.abs()) {
        return None;
    }
    let order = (d1 / d2).log2();
    let value = f[2] + (f[2] - f[1]) / (2f64.powf(order) - 1.0);
    Some(Extrapolation {
        order,
        value,
        error: (value - f[2]).abs(),
    })
}

/// Mooney energy W(F) per reference volume, its gradient P (row-major F₁₁, F₁₂, F₂₁, F₂₂) and
/// Hessian A; `None` if J ≤ 0.
fn mooney(c1: f64, c2: f64, f: &[f64; 4]) -> Option<(f64, [f64; 4], [[f64; 4]; 4])> {
    let j = f[0] * f[3] - f[1] * f[2];
    if !(j > 0.0) || !j.is_finite() {
        return None;
    }
    let i = f.iter().map(|x| x * x).sum::<f64>();
    let g = [f[3], -f[2], -f[1], f[0]]; // cof F = ∂J/∂F
    let (j2, j3, j4) = (j * j, j * j * j, j * j * j * j);
    let w = c1 * (i + 1.0 / j2 - 3.0) + c2 * (i / j2 + j2 - 3.0);
    let wi = c1 + c2 / j2;
    let wj = -2.0 * c1 / j3 - 2.0 * c2 * i / j3 + 2.0 * c2 * j;
    let wij = -2.0 * c2 / j3;
    let wjj = 6.0 * c1 / j4 + 6.0 * c2 * i / j4 + 2.0 * c2;
    let mut p = [0.0; 4];
    let mut a = [[0.0; 4]; 4];
    for r in 0..4 {
        p[r] = 2.0 * wi * f[r] + wj * g[r];
        for s in 0..4 {
            a[r][s] = 2.0 * wij * (f[r] * g[s] + g[r] * f[s]) + wjj * g[r] * g[s];
        }
        a[r][r] += 2.0 * wi;
    }
    // ∂²J/∂F₁₁∂F₂₂ = 1, ∂²J/∂F₁₂∂F₂₁ = −1
    a[0][3] += wj;
    a[3][0] += wj;
    a[1][2] -= wj;
    a[2][1] -= wj;
    Some((w, p, a))
}

/// Symmetric banded matrix, lower band stored row by row: row i holds columns i − bw ..= i.
struct Band {
    n: usize,
    bw: usize,
    v: Vec<f64>,
}

impl Band {
    fn new(n: usize, bw: usize) -> Self {
        Self {
            n,
            bw,
            v: vec![0.0; n * (bw + 1)],
        }
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j <= i && i - j <= self.bw);
        i * (self.bw + 1) + j + self.bw - i
    }
    /// In-place Cholesky A = LLᵀ; `false` if A is not positive definite.
    fn cholesky(&mut self) -> bool {
        let bw = self.bw;
        for i in 0..self.n {
            let j0 = i.saturating_sub(bw);
            for j in j0..=i {
                let k0 = j0.max(j.saturating_sub(bw));
                let (ri, rj) = (self.idx(i, k0), self.idx(j, k0));
                let len = j - k0;
                let mut s = self.v[self.idx(i, j)];
                s -= self.v[ri..ri + len]
                    .iter()
                    .zip(&self.v[rj..rj + len])
                    .map(|(a, b)| a * b)
                    .sum::<f64>();
                let ij = self.idx(i, j);
                if i == j {
                    if !(s > 0.0) {
                        return false;
                    }
                    self.v[ij] = s.sqrt();
                } else {
                    self.v[ij] = s / self.v[self.idx(j, j)];
                }
            }
        }
        true
    }
    /// Solve LLᵀx = b in place (after [`Self::cholesky`]).
    fn solve(&self, b: &mut [f64]) {
        let bw = self.bw;
        for i in 0..self.n {
            let k0 = i.saturating_sub(bw);
            let r = self.idx(i, k0);
            let s: f64 = self.v[r..r + (i - k0)]
                .iter()
                .zip(&b[k0..i])
                .map(|(a, x)| a * x)
                .sum();
            b[i] = (b[i] - s) / self.v[self.idx(i, i)];
        }
        for i in (0..self.n).rev() {
            b[i] /= self.v[self.idx(i, i)];
            let xi = b[i];
            let k0 = i.saturating_sub(bw);
            let r = self.idx(i, k0);
            for (bk, l) in b[k0..i].iter_mut().zip(&self.v[r..r + (i - k0)]) {
                *bk -= l * xi;
            }
        }
    }
}

/// Element edge coordinates on [0, a], graded toward a.
fn graded_edges(a: f64, n: usize, grading: f64) -> Vec<f64> {
    (0..=n)
        .map(|k| a * (1.0 - (1.0 - k as f64 / n as f64).powf(grading)))
        .collect()
}

/// Q9 node coordinates along one axis: edges and their midpoints, 2n + 1 values.
fn node_coords(a: f64, n: usize, grading: f64) -> Vec<f64> {
    let e = graded_edges(a, n, grading);
    let mut x = Vec::with_capacity(2 * n + 1);
    for k in 0..n {
        x.push(e[k]);
        x.push(0.5 * (e[k] + e[k + 1]));
    }
    x.push(a);
    x
}

/// 1-D quadratic Lagrange basis on [−1, 1] (nodes −1, 0, 1) and derivatives.
fn lagrange2(t: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)],
        [t - 0.5, -2.0 * t, t + 0.5],
    )
}

const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

struct Discretisation {
    prob: SheetProblem,
    n: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    /// Prescribed dofs with their value at full load.
    fixed: Vec<Option<f64>>,
    /// Quarter-sheet grip dofs (x components on X = a).
    grip: Vec<usize>,
}

impl Discretisation {
    fn new(prob: SheetProblem, n: usize, grading: f64) -> Self {
        let x = node_coords(prob.half, n, grading);
        let y = node_coords(prob.half, n, grading);
        let m = 2 * n + 1;
        let mut fixed = vec![None; 2 * m * m];
        let mut grip = Vec::new();
        let pull = (prob.stretch - 1.0) * prob.half;
        for j in 0..m {
            for i in 0..m {
                let node = j * m + i;
                if i == 0 {
                    fixed[2 * node] = Some(0.0);
                }
                if j == 0 {
                    fixed[2 * node + 1] = Some(0.0);
                }
                if i == m - 1 {
                    fixed[2 * node] = Some(pull);
                    grip.push(2 * node);
                    if prob.clamped {
                        fixed[2 * node + 1] = Some(0.0);
                    }
                }
            }
        }
        Self {
            prob,
            n,
            x,
            y,
            fixed,
            grip,
        }
    }

    fn dofs(&self) -> usize {
        self.fixed.len()
    }

    fn bandwidth(&self) -> usize {
        let m = 2 * self.n + 1;
        2 * (2 * m + 2) + 1
    }

    /// Energy, internal force and (optionally) banded tangent; `None` if some J ≤ 0.
    fn evaluate(&self, u: &[f64], tangent: Option<&mut Band>) -> Option<(f64, Vec<f64>)> {
        let (h, c1, c2) = (self.prob.thickness, self.prob.c1, self.prob.c2);
        let m = 2 * self.n + 1;
        let mut r = vec![0.0; u.len()];
        let mut energy = 0.0;
        let mut band = tangent;
        for ej in 0..self.n {
            for ei in 0..self.n {
                let (x0, x1) = (self.x[2 * ei], self.x[2 * ei + 2]);
                let (y0, y1) = (self.y[2 * ej], self.y[2 * ej + 2]);
                let (hx, hy) = (x1 - x0, y1 - y0);
                let mut dof = [0usize; 18];
                for b in 0..3 {
                    for a in 0..3 {
                        let node = (2 * ej + b) * m + 2 * ei + a;
                        dof[2 * (3 * b + a)] = 2 * node;
                        dof[2 * (3 * b + a) + 1] = 2 * node + 1;
                    }
                }
                let ue: Vec<f64> = dof.iter().map(|&d| u[d]).collect();
                let mut re = [0.0; 18];
                let mut ke = [[0.0; 18]; 18];
                for &(xi, wx) in &GAUSS4 {
                    let (nx, dx) = lagrange2(xi);
                    for &(eta, wy) in &GAUSS4 {
                        let (ny, dy) = lagrange2(eta);
                        let mut g = [[0.0; 2]; 9]; // ∂N/∂X, ∂N/∂Y
                        for b in 0..3 {
                            for a in 0..3 {
                                g[3 * b + a] = [dx[a] * ny[b] * 2.0 / hx, nx[a] * dy[b] * 2.0 / hy];
                            }
                        }
                        let mut f = [1.0, 0.0, 0.0, 1.0];
                        for (k, gk) in g.iter().enumerate() {
                            for c in 0..2 {
                                f[2 * c] += ue[2 * k + c] * gk[0];
                                f[2 * c + 1] += ue[2 * k + c] * gk[1];
                            }
                        }
                        let (w, p, aa) = mooney(c1, c2, &f)?;
                        let dw = h * wx * wy * 0.25 * hx * hy;
                        energy += dw * w;
                        for (k, gk) in g.iter().enumerate() {
                            for c in 0..2 {
                                re[2 * k + c] += dw * (p[2 * c] * gk[0] + p[2 * c + 1] * gk[1]);
                            }
                        }
                        if band.is_some() {
                            for (k, gk) in g.iter().enumerate() {
                                for c in 0..2 {
                                    for (l, gl) in g.iter().enumerate() {
                                        for d in 0..2 {
                                            let mut s = 0.0;
                                            for ax in 0..2 {
                                                for bx in 0..2 {
                                                    s += aa[2 * c + ax][2 * d + bx]
                                                        * gk[ax]
                                                        * gl[bx];
                                                }
                                            }
                                            ke[2 * k + c][2 * l + d] += dw * s;
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
                for p in 0..18 {
                    r[dof[p]] += re[p];
                }
                if let Some(bm) = band.as_deref_mut() {
                    for p in 0..18 {
                        for q in 0..18 {
                            if dof[q] <= dof[p] {
                                let id = bm.idx(dof[p], dof[q]);
                                bm.v[id] += ke[p][q];
                            }
                        }
                    }
                }
            }
        }
        Some((energy, r))
    }
}

/// Solve the sheet on an n × n Q9 quarter mesh graded with p = [`GRADING`] and return the
/// total grip force.
pub fn solve(prob: &SheetProblem, n: usize, steps: usize) -> Result<Level, ExactError> {
    solve_graded(prob, n, steps, GRADING)
}

/// [`solve`] with the grading exponent p ≥ 1 given (p = 1: uniform mesh).
pub fn solve_graded(
    prob: &SheetProblem,
    n: usize,
    steps: usize,
    grading: f64,
) -> Result<Level, ExactError> {
    if !(grading >= 1.0) {
        return Err(ExactError::InvalidInput {
            name: "grading",
            value: grading,
        });
    }
    for (name, v) in [
        ("half", prob.half),
        ("thickness", prob.thickness),
        ("c1", prob.c1),
        ("stretch - 1", prob.stretch - 1.0),
    ] {
        check_positive(name, v)?;
    }
    if !(prob.c2 >= 0.0) {
        return Err(ExactError::InvalidInput {
            name: "c2",
            value: prob.c2,
        });
    }
    if n == 0 || steps == 0 {
        return Err(ExactError::InvalidInput {
            name: "n or steps",
            value: 0.0,
        });
    }
    let d = Discretisation::new(*prob, n, grading);
    let nd = d.dofs();
    let m = 2 * n + 1;
    let pull = (prob.stretch - 1.0) * prob.half;
    let rtol = 1e-10 * prob.thickness * prob.c1 * prob.half;
    let utol = 1e-12 * prob.half;
    let mut u = vec![0.0; nd];
    for j in 0..m {
        for i in 0..m {
            u[2 * (j * m + i)] = pull * d.x[i] / prob.half / steps as f64;
        }
    }
    let mut iterations = 0;
    let mut r = Vec::new();
    for k in 1..=steps {
        let s = k as f64 / steps as f64;
        if k > 1 {
            let ratio = k as f64 / (k - 1) as f64;
            u.iter_mut().for_each(|v| *v *= ratio);
        }
        let mut converged = false;
        for _ in 0..50 {
            let mut band = Band::new(nd, d.bandwidth());
            let (_, res) = d
                .evaluate(&u, Some(&mut band))
                .ok_or(ExactError::NewtonFailed {
                    load: s,
                    residual: f64::NAN,
                })?;
            let mut rhs: Vec<f64> = res.iter().map(|v| -v).collect();
            for (i, fx) in d.fixed.iter().enumerate() {
                if fx.is_some() {
                    rhs[i] = 0.0;
                    let (i0, i1) = (i.saturating_sub(band.bw), (i + band.bw).min(nd - 1));
                    for jx in i0..=i1 {
                        let id = if jx <= i {
                            band.idx(i, jx)
                        } else {
                            band.idx(jx, i)
                        };
                        band.v[id] = if jx == i { 1.0 } else { 0.0 };
                    }
                }
            }
            let rmax = rhs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            r = res;
            if !band.cholesky() {
                return Err(ExactError::NewtonFailed {
                    load: s,
                    residual: rmax,
                });
            }
            band.solve(&mut rhs);
            let dmax = rhs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if rmax < rtol && dmax < utol {
                converged = true;
                break;
            }
            iterations += 1;
            let mut alpha = 1.0;
            loop {
                let trial: Vec<f64> = u.iter().zip(&rhs).map(|(a, b)| a + alpha * b).collect();
                if d.evaluate(&trial, None).is_some() {
                    u = trial;
                    break;
                }
                alpha *= 0.5;
                if alpha < 1e-6 {
                    return Err(ExactError::NewtonFailed {
                        load: s,
                        residual: rmax,
                    });
                }
            }
        }
        if !converged {
            return Err(ExactError::NewtonFailed {
                load: s,
                residual: f64::NAN,
            });
        }
    }
    let quarter: f64 = d.grip.iter().map(|&i| r[i]).sum();
    Ok(Level {
        n,
        dofs: nd,
        edge_force_kg: 2.0 * quarter,
        iterations,
    })
}

/// Solve the paper's sheet on meshes n₀, 2n₀, 4n₀, … (`levels` of them) and extrapolate the
/// last three.
pub fn convergence_study(
    n0: usize,
    levels: usize,
) -> Result<(Vec<Level>, Option<Extrapolation>), ExactError> {
    let p = SheetProblem::paper();
    let out: Vec<Level> = (0..levels)
        .map(|k| solve(&p, n0 << k, STEPS))
        .collect::<Result<_, _>>()?;
    let ex = if out.len() >= 3 {
        let l = out.len();
        richardson([
            out[l - 3].edge_force_kg,
            out[l - 2].edge_force_kg,
            out[l - 1].edge_force_kg,
        ])
    } else {
        None
    };
    Ok((out, ex))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sheet_reference_mooney_derivatives() {
        let (c1, c2) = (1.75, 0.15);
        let f = [1.7, 0.2, -0.1, 0.8];
        let (_, p, a) = mooney(c1, c2, &f).unwrap();
        let h = 1e-6;
        for r in 0..4 {
            let (mut fp, mut fm) = (f, f);
            fp[r] += h;
            fm[r] -= h;
            let (wp, pp, _) = mooney(c1, c2, &fp).unwrap();
            let (wm, pm, _) = mooney(c1, c2, &fm).unwrap();
            assert!(((wp - wm) / (2.0 * h) - p[r]).abs() < 1e-7, "P{r}");
            for s in 0..4 {
                let fd = (pp[s] - pm[s]) / (2.0 * h);
                assert!((fd - a[s][r]).abs() < 1e-6, "A{s}{r}: {fd} vs {}", a[s][r]);
            }
        }
        // uniaxial check against the principal-stretch form: F = diag(λ, 1/√λ) is stress-free
        // across, and P₁₁ = ∂W̃/∂λ₁ at λ₂ = 1/√λ
        let l = 2.0;
        let (_, p, _) = mooney(c1, c2, &[l, 0.0, 0.0, 1.0 / l.sqrt()]).unwrap();
        assert!(p[3].abs() < 1e-12);
        let w1 = super::super::Mooney { c1, c2 }.w1(l, 1.0 / l.sqrt());
        assert!((p[0] - w1).abs() < 1e-12);
    }

    #[test]
    fn sheet_reference_band_cholesky_solves() {
        // a random SPD band matrix against a dense product
        let (n, bw) = (12, 3);
        let mut b = Band::new(n, bw);
        let mut dense = vec![0.0; n * n]; // row-major
        for i in 0..n {
            for j in i.saturating_sub(bw)..=i {
                let v = if i == j {
                    10.0
                } else {
                    ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.6
                };
                let id = b.idx(i, j);
                b.v[id] = v;
                dense[i * n + j] = v;
                dense[j * n + i] = v;
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| dense[i * n + j] * x[j]).sum())
            .collect();
        assert!(b.cholesky());
        b.solve(&mut rhs);
        for (a, b) in rhs.iter().zip(&x) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn sheet_reference_sliding_grips_give_uniaxial_tension() {
        // homogeneous uniaxial tension lies in the Q9 space: exact on any mesh
        let mut p = SheetProblem::paper();
        p.clamped = false;
        let l = p.stretch;
        let exact = 2.0 * p.thickness * 2.0 * p.half * (l - 1.0 / (l * l)) * (p.c1 + p.c2 / l);
        let r = solve(&p, 2, 4).unwrap();
        assert!(
            (r.edge_force_kg - exact).abs() < 1e-9 * exact,
            "{} vs {exact}",
            r.edge_force_kg
        );
    }

    #[test]
    fn sheet_reference_cheap_levels_bracket_the_recorded_value() {
        // n = 2, 4, 8 only (0.1 s): level 8's own discretisation error, Richardson-estimated
        // from these three (q = 3.87, ∣F∞ − F₈∣ ≈ 3.5e−5 kg), must cover its distance from the
        // recorded value (3.2e−5 kg), which must lie on the side the convergence is heading
        let (l, ex) = convergence_study(2, 3).unwrap();
        let ex = ex.expect("monotone asymptotic convergence");
        let (f4, f8) = (l[1].edge_force_kg, l[2].edge_force_kg);
        assert!(
            (f8 - EDGE_FORCE_KG).abs() <= ex.error + EDGE_FORCE_ERR_KG,
            "F8 = {f8}, estimated error {}, recorded {EDGE_FORCE_KG}",
            ex.error
        );
        assert!((f8 - EDGE_FORCE_KG) * (f4 - f8) > 0.0);
        assert!(ex.order > 3.0 && ex.order < 5.0, "{}", ex.order);
    }

    #[test]
    #[ignore = "full convergence study, about 4 minutes in release"]
    fn sheet_reference_recompute_extrapolated_edge_force() {
        // n = 16, 32, 64: the recorded value and its error bound
        let (levels, ex) = convergence_study(16, 3).unwrap();
        for l in &levels {
            eprintln!(
                "n = {:3}  dofs = {:6}  F = {:.6}",
                l.n, l.dofs, l.edge_force_kg
            );
        }
        let ex = ex.expect("monotone asymptotic convergence");
        eprintln!(
            "order {:.3}  F∞ = {:.6} ± {:.2e}",
            ex.order, ex.value, ex.error
        );
        assert!((ex.value - EDGE_FORCE_KG).abs() <= EDGE_FORCE_ERR_KG);
        assert!(ex.error <= EDGE_FORCE_ERR_KG);
        let last = (levels[2].edge_force_kg - levels[1].edge_force_kg).abs();
        assert!(last <= EDGE_FORCE_ERR_KG, "{last}");
        assert!((ex.order - 4.0).abs() < 0.3, "{}", ex.order);
    }
}
