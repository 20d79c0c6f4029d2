//! Small vibrations about a sealed state: (K − pH + Σ κ p_abs/V g gᵀ − ω²M) φ = 0.
//!
//! The state is reached slowly, so its gas follows the chamber's law (isothermal when pumped up
//! slowly); a vibration is fast, so the gas is compressed and expanded adiabatically about it
//! (κ = γ), unless it is held at its pressure (a reservoir: no term). The structure's tangent
//! K − pH is the bordered tangent's structural block; g = ∂V/∂u its border column over −s
//! (see [`super::chamber`]); the gas terms go to the eigen-solvers as rank-one terms
//! ([`crate::dynamics::modes_with`]), never formed. The gas's own inertia is neglected.
use super::chamber::{ChamberError, Sealed};
use crate::dynamics::{check_base_state, modes_with, EigenOptions, RankOne, Spectrum};
use crate::scalar::Float;
use crate::solve::Equilibrium;
use faer::sparse::{SparseColMat, Triplet};

/// How the gas of every chamber responds in a small vibration about a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Response {
    /// As its own law (κ = −V/(p_abs ∂V/∂p) of the chamber's law at the state).
    Law,
    /// Polytropically, p_abs V^κ = const about the state: κ = 1 isothermal, κ = γ adiabatic.
    Polytropic(f64),
    /// At its pressure, as if from a reservoir: no gas stiffness (the pressure-controlled
    /// structure, whose ω² → 0 at a pressure maximum).
    Held,
}

impl<F: Float> Sealed<F> {
    /// The structure's tangent K − pH at the sealed state (u, λ) on its free unknowns, and each
    /// chamber's gas stiffness as a rank-one term c g gᵀ: c = κ p_abs/V for
    /// [`Response::Polytropic`], −1/(∂V_gas/∂p) for [`Response::Law`], none for
    /// [`Response::Held`].
    pub fn vibration(
        &self,
        u: &[F],
        lambda: F,
        response: Response,
    ) -> Result<(SparseColMat<usize, F>, Vec<RankOne>), ChamberError> {
        let ev = self.evaluate(u, lambda)?;
        Ok(self.split(&ev.tangent, u, lambda, response))
    }

    /// The structural block of a bordered tangent and its gas terms (see [`Self::vibration`]).
    fn split(
        &self,
        tangent: &crate::solve::Tangent<F>,
        u: &[F],
        lambda: F,
        response: Response,
    ) -> (SparseColMat<usize, F>, Vec<RankOne>) {
        let n = self.problem.n();
        let t = tangent.as_ref();
        let mut triplets = Vec::with_capacity(t.val().len());
        for j in 0..n {
            for (&i, &v) in t.row_idx_of_col_raw(j).iter().zip(t.val_of_col(j)) {
                if i < n {
                    triplets.push(Triplet::new(i, j, v));
                }
            }
        }
        let structure =
            SparseColMat::try_new_from_triplets(n, n, &triplets).expect("indices in range");
        let mut terms = Vec::new();
        for (k, chamber) in self.chambers.iter().enumerate() {
            let row = n + k;
            let s = chamber.scale.as_f64();
            let mut g = vec![0.0; n];
            let mut border = 0.0;
            for (&i, &v) in t.row_idx_of_col_raw(row).iter().zip(t.val_of_col(row)) {
                if i < n {
                    g[i] -= v.as_f64() / s;
                } else if i == row {
                    border += v.as_f64();
                }
            }
            let coefficient = match response {
                Response::Held => continue,
                Response::Law => -s * s / border,
                Response::Polytropic(kappa) => {
                    let p_abs = self.pressure(k, u).as_f64() + chamber.chamber.law.ambient();
                    kappa * p_abs / self.volume(k, u, lambda).as_f64()
                }
            };
            terms.push(RankOne {
                coefficient,
                vector: g,
            });
        }
        (structure, terms)
    }

    /// Small vibrations about the sealed state (u, λ), which must be an equilibrium to
    /// `tolerance` ([`check_base_state`]), with the consistent mass at `density` and the gas
    /// responding as `response`.
    pub fn modes_about(
        &self,
        density: F,
        u: &[F],
        lambda: F,
        response: Response,
        tolerance: f64,
        opts: &EigenOptions,
    ) -> Result<Spectrum, ChamberError> {
        if let Response::Polytropic(kappa) = response {
            if !(kappa.is_finite() && kappa > 0.0) {
                return Err(ChamberError::Gas {
                    chamber: "(vibration)".into(),
                    source: super::GasError::NotPositive {
                        what: "polytropic exponent",
                        value: kappa,
                    },
                });
            }
        }
        let ev = self.evaluate(u, lambda)?;
        check_base_state(&ev, lambda, tolerance).map_err(crate::model::ProblemError::from)?;
        let (k, terms) = self.split(&ev.tangent, u, lambda, response);
        let m = self.problem.mass(density, self.displacements(u), lambda)?;
        Ok(modes_with(&k, &terms, &m, opts).map_err(crate::model::ProblemError::from)?)
    }
}
