//! Transient response — Oden & Kubitza Eq. (31) integrated in time: M ü + R(u, λ) = 0 with the
//! trapezoidal (Newmark average-acceleration, β = ¼, γ = ½) rule, Newton on each step with the
//! effective tangent K + (4/Δt²) M. Unconditionally stable and without numerical damping in the
//! linear range; its period elongates by ≈ (ωΔt)²/12 ([`period_elongation`] gives it exactly).
use super::ModalError;
use crate::scalar::Float;
use crate::solve::Equilibrium;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::SparseColMat;

/// The period elongation T_h/T − 1 of the trapezoidal rule on an undamped linear oscillator of
/// frequency ω stepped with Δt, from `omega_dt` = ωΔt. The rule's amplification matrix has the
/// eigenvalues e^{±iΩΔt} with tan(ΩΔt/2) = ωΔt/2 (modulus 1: no numerical damping), so the
/// discrete period is T_h = 2π/Ω and T_h/T = ω/Ω = (ωΔt/2)/atan(ωΔt/2) exactly; its expansion
/// is 1 + (ωΔt)²/12 − (ωΔt)⁴/180 + ….
pub fn period_elongation(omega_dt: f64) -> f64 {
    let h = 0.5 * omega_dt;
    if h == 0.0 {
        0.0
    } else {
        h / h.atan() - 1.0
    }
}

fn bad() -> ModalError {
    ModalError::SingularShift { shift: f64::NAN }
}

fn symbolic_of(a: &SparseColMat<usize, f64>) -> Result<SymbolicLu<usize>, ModalError> {
    SymbolicLu::try_new(a.symbolic()).map_err(|_| bad())
}

fn lu_with(
    sym: &SymbolicLu<usize>,
    a: &SparseColMat<usize, f64>,
) -> Result<Lu<usize, f64>, ModalError> {
    Lu::try_new_with_symbolic(sym.clone(), a.as_ref()).map_err(|_| bad())
}

fn solve(lu: &Lu<usize, f64>, b: &mut [f64]) {
    let n = b.len();
    let mut rhs = faer::MatMut::from_column_major_slice_mut(b, n, 1);
    lu.solve_in_place(rhs.as_mut());
}

fn matvec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    super::eigen::matvec(a, x, &mut y);
    y
}

/// `steps` Newmark steps of length `dt` from rest at `u0` under the load factor `lambda` (a
/// sudden load if `u0` is the equilibrium of another λ). M must share K's pattern (see
/// [`super::MassAssembler`]). Returns the displacements at t = 0, Δt, …; a step whose Newton
/// iteration does not reach |G| ≤ `tolerance`·max(|R(u0)|, |f_int|) in 20 iterations is an error.
pub fn newmark<F: Float, S: Equilibrium<F>>(
    sys: &S,
    m: &SparseColMat<usize, F>,
    u0: &[F],
    lambda: F,
    dt: f64,
    steps: usize,
    tolerance: f64,
) -> Result<Vec<Vec<f64>>, ModalError> {
    let n = u0.len();
    let mv: Vec<f64> = m.val().iter().map(|v| v.as_f64()).collect();
    let m64 = SparseColMat::new(m.symbolic().to_owned().expect("alloc"), mv);
    let eval = |u: &[f64]| {
        let uf: Vec<F> = u.iter().map(|v| F::of(*v)).collect();
        sys.evaluate(&uf, lambda)
            .map_err(|e| ModalError::Transient(e.to_string()))
    };
    let mut u: Vec<f64> = u0.iter().map(|v| v.as_f64()).collect();
    let ev = eval(&u)?;
    let (ks, ms) = (ev.tangent.symbolic(), m64.symbolic());
    if ks.col_ptr() != ms.col_ptr() || ks.row_idx() != ms.row_idx() {
        return Err(ModalError::Transient(
            "the mass matrix does not share the tangent's pattern".into(),
        ));
    }
    let r0: Vec<f64> = ev.residual.iter().map(|v| v.as_f64()).collect();
    let scale = r0
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        .max(ev.internal_magnitude);
    // a₀ = −M⁻¹ R(u₀), at rest
    // one symbolic factorisation for M and every effective tangent K + (4/Δt²)M: they share
    // K's pattern
    let sym = symbolic_of(&m64)?;
    let mlu = lu_with(&sym, &m64)?;
    let mut a: Vec<f64> = r0.iter().map(|v| -v).collect();
    solve(&mlu, &mut a);
    let mut v = vec![0.0; n];
    let c = 4.0 / (dt * dt);
    let mut out = Vec::with_capacity(steps + 1);
    out.push(u.clone());
    for step in 0..steps {
        let (un, vn, an) = (u.clone(), v.clone(), a.clone());
        let mut converged = false;
        let mut g_norm = f64::INFINITY;
        for _ in 0..20 {
            let acc: Vec<f64> = (0..n)
                .map(|i| c * (u[i] - un[i] - dt * vn[i]) - an[i])
                .collect();
            let ev = eval(&u)?;
            let ma = matvec(&m64, &acc);
            let mut g: Vec<f64> = (0..n).map(|i| ma[i] + ev.residual[i].as_f64()).collect();
            g_norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
            if g_norm <= tolerance * scale {
                converged = true;
                a = acc;
                break;
            }
            let jv: Vec<f64> = ev
                .tangent
                .val()
                .iter()
                .zip(m64.val())
                .map(|(k, mm)| k.as_f64() + c * mm)
                .collect();
            let j = SparseColMat::new(ev.tangent.symbolic().to_owned().expect("alloc"), jv);
            let lu = lu_with(&sym, &j)?;
            g.iter_mut().for_each(|x| *x = -*x);
            solve(&lu, &mut g);
            u.iter_mut().zip(&g).for_each(|(x, d)| *x += d);
        }
        if !converged {
            return Err(ModalError::TransientStep {
                step,
                residual: g_norm,
            });
        }
        for i in 0..n {
            v[i] = vn[i] + 0.5 * dt * (an[i] + a[i]);
        }
        out.push(u.clone());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::period_elongation;

    #[test]
    fn period_elongation_is_the_trapezoidal_rule_s_and_tends_to_its_leading_order() {
        // ωΔt = 2 (h = 1): T_h/T = 1/atan(1) = 4/π
        assert!((period_elongation(2.0) - (4.0 / std::f64::consts::PI - 1.0)).abs() < 1e-15);
        // the next term is 11(ωΔt)⁶/15120 < 10⁻³(ωΔt)⁶
        for x in [1e-2f64, 0.1, 0.5, 1.0] {
            let lead = x * x / 12.0 - x.powi(4) / 180.0;
            assert!(
                (period_elongation(x) - lead).abs() < 1e-3 * x.powi(6) + 1e-15,
                "{x}"
            );
        }
        assert_eq!(period_elongation(0.0), 0.0);
    }
}
