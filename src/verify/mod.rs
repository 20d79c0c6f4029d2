//! Verification as a product: check a hand-derived residual and tangent against forward-mode AD
//! and central finite differences, on sampled deformed states, in a few lines.
//!
//! # What is compared
//! The user writes the element's energy Π(x) (or its residual R(x)) **once**, over the scalar, as
//! every kernel of this crate is written; [`Check`] differentiates it by forward AD and by central
//! differences, and compares both with any number of *candidates* — the hand-derived residual
//! and tangent as plain `f64` functions:
//!
//! | kind | reference residual | reference tangent |
//! |---|---|---|
//! | [`Check::energy`] (conservative) | r = ∇Π (AD) | K = ∇²Π (AD Hessian, symmetric) |
//! | [`Check::residual`] (follower load, …) | r = R(x) | K = ∂R/∂x (AD Jacobian, any symmetry) |
//! | [`Check::step`] (history-dependent step) | r = R(x; p_s), p_s = (state_n, Δt) sampled with x | the consistent (algorithmic) tangent ∂R/∂x of the step at the committed state |
//! | [`Check::energy_at`] (energy with parameters; consistent mass) | r = ∇ₓΠ(x; p_s) | ∇ₓ²Π at p_s; M = ∂²T/∂v² with the configuration as p |
//!
//! The last two sample pairs (p_s, x_s) — see [`Parametric`] for their equations; a fixed
//! committed state can also simply be captured by a [`Check::residual`] closure.
//!
//! # The numbers
//! For each state x_s (s = 1 … n) and a pair of matrices A (candidate) and B (reference):
//!
//! - relative difference: ρ_s = max_ij |A_ij − B_ij| / max(max_ij |A_ij|, max_ij |B_ij|), and the
//!   reported value is max_s ρ_s with the entry (i, j) and the state s where it occurs;
//! - symmetric and antisymmetric parts (square tangents): the same ρ for sym(A) = ½(A + Aᵀ) against
//!   sym(B) and for skw(A) = ½(A − Aᵀ) against skw(B), over the same scale — so a transposed
//!   follower-load block shows as an antisymmetric disagreement with a symmetric part that agrees;
//! - per entry: e_ij = max_s |A_ij − B_ij| / scale_s, what [`Comparison::flagged`] reads;
//! - finite differences: with h = `fd_step`·max(1, ‖x‖∞), the central difference
//!   K^h_{:j} = (r(x + h e_j) − r(x − h e_j)) / 2h has truncation error O(h²) and round-off
//!   O(ε‖r‖/h); the estimate of its error is ε_FD = max_ij |K^h_ij − K^{2h}_ij| / max_ij |K_ij|
//!   (the difference of two step sizes: where truncation dominates, K^h − K^{2h} = c h² − 4c h²
//!   is 3× the error of K^h, a conservative estimate; where round-off dominates, it is of the
//!   size of the round-off). A candidate that differs from FD by far more than ε_FD disagrees for real; one
//!   whose difference is of the size of ε_FD is "inconclusive" (change the step, or trust the AD
//!   leg, which has no truncation error).
//!
//! Thresholds are [`Options`]: `tol` (candidate vs AD, default 1e-10: both are exact, only
//! round-off separates them) and `fd_tol` (anything vs FD, default 1e-6).
//!
//! # States
//! [`States`] samples deformed configurations from a reference one with one seeded generator
//! ([`rng`], PCG64): [`States::positions`] applies a random stretch U (principal stretches in a
//! bounded range), a bounded rigid rotation R, a translation and a small nodal noise to nodal
//! positions, x_n = c + t + R U (X_n − c) + δ_n — with det(RU) > 0 and small δ no element inverts;
//! [`States::perturb`] adds bounded uniform increments to any dof vector (displacements and
//! rotations); [`States::custom`] takes the user's own sampler; [`Check::accept`] rejects states
//! a kernel cannot evaluate.
//!
//! # Example
//! ```
//! use dualfem::material::NeoHookean;
//! use dualfem::membrane::{hand::neo_hookean_triangle_hand, Tri3};
//! use dualfem::verify::{Check, States};
//! use nalgebra::{SVector, Vector3};
//!
//! let x_ref = [Vector3::zeros(), Vector3::x(), Vector3::y()];
//! let (tri, mat) = (Tri3::new(x_ref, 0.1).unwrap(), NeoHookean::new(1.0).unwrap());
//! let x0 = SVector::from_iterator(x_ref.iter().flatten().copied());
//! // the states are positions x; the element takes (X, u = x − X)
//! let report = Check::energy(|x| tri.energy(&mat, &x0, &dualfem::verify::displacement(&x, &x0)))
//!     .hand_tangent(|x| neo_hookean_triangle_hand(1.0, 0.1, tri.area, &tri.g, &x0, &(x - x0)).2)
//!     .states(States::positions(x0, 3))
//!     .run();
//! assert!(report.passed(), "{report}");
//! ```
mod fd;
mod harness;
mod parametric;
mod states;

pub use fd::{fd_gradient, fd_jacobian, relative_difference};
pub use harness::{
    Candidate, CandidateReport, Check, Comparison, Kind, Options, Report, Verdict, Worst,
};
pub use parametric::Parametric;
pub use states::{displacement, rng, Deform, Rng, States};
