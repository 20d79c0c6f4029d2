//! Membranes that wrinkle: tension-field theory as a relaxed strain energy (Pipkin 1986, "The
//! relaxed energy density for isotropic elastic membranes", IMA J. Appl. Math. 36; Steigmann
//! 1990), wrapping any isotropic membrane energy W(C).
//!
//! A membrane carries no compression: where a principal stress would turn negative the sheet
//! wrinkles on a scale finer than the mesh, and the stress in that direction vanishes. Pipkin's
//! relaxed energy is the energy the sheet stores once the wrinkles have taken up all the
//! compression. With c₁ ≥ c₂ the principal values of C (the squared principal stretches) and
//! W(c₁, c₂) = W(diag(c₁, c₂)) (isotropy):
//!
//! - **taut** (both principal stresses positive, S₂ = 2 ∂W/∂c₂ > 0): W_rel = W(C);
//! - **wrinkled** (c₁ > 1 and S₂ ≤ 0): the lateral stretch relaxes to its natural value
//!   c̃₂(c₁), the root of ∂W/∂c₂(c₁, c̃₂) = 0 (uniaxial tension: for neo-Hookean rubber
//!   c̃₂ = c₁^(−1/2); for the Hookean law of O&K Eq. 56, c̃₂ = 1 − ν(c₁ − 1)), and
//!   W_rel = W(c₁, c̃₂(c₁)), the energy of uniaxial tension along the major direction;
//! - **slack** (c₁ ≤ 1: no direction stretched): W_rel = 0.
//!
//! W_rel is C¹: at the taut–wrinkled boundary c₂ = c̃₂ and ∂W/∂c₂ = 0, at the wrinkled–slack
//! boundary c₁ = 1 = c̃₂(1), where W and its gradient vanish (the unstressed state). Its Hessian
//! jumps there, and the slack state has none.
//!
//! **Why a relaxed energy** (and not a modified-stress method such as Roddeman's, which
//! corrects the deformation gradient by a wrinkling strain found by iteration): the relaxed
//! energy is an energy of C like every other law here, so it goes through the membrane
//! elements, the AD tangents, the harness and the path solvers unchanged, and a user's own
//! isotropic energy gets wrinkling by one call, `Relaxed::new(w)`; the wrinkled state is the
//! minimiser of W over the lateral stretch, which is what Roddeman's iteration computes.
//!
//! **AD through the principal values.** The tangent comes from AD of `energy` over the dual
//! numbers like every energy: in the taut state `energy` is W(C) itself (no eigenvalues are
//! taken, so equal principal stretches, c₁ = c₂, give no 0/0 in the square root of the
//! discriminant); in the slack state a constant. In the wrinkled state c₁ = tr C/2 +
//! √((C₁₁ − C₂₂)²/4 + C₁₂²) is taken over the dual numbers (c₁ > c̃₂ ≥ c₂ there, so the
//! discriminant is positive), the natural width c̃₂ is found in real arithmetic (bracketed
//! Newton to round-off) and then carried to the dual numbers by one Newton step in them,
//! c̃₂ ← c̃₂ − W₂(c₁, c̃₂)/W₂₂: at an exact root this gives c̃₂ and its first derivatives exactly
//! (the implicit-function theorem), which is all the Hessian of W(c₁, c̃₂(c₁)) needs, because
//! its c̃₂″ term is multiplied by W₂ = 0.
//!
//! Only isotropic energies are relaxed this way ([`Isotropic`]: an anisotropic fabric's
//! wrinkled energy minimises over the direction too); laws with history are not wrapped.
use super::{Hbl, Hookean, MembraneEnergy, Mooney, NeoHookean};
use crate::scalar::{Float, Scalar};
use nalgebra::Matrix2;
use num_dual::{first_derivative, second_derivative, Dual, Dual2};

/// A membrane energy that depends on C only through its principal values, W(QᵀCQ) = W(C):
/// what [`Relaxed`] may wrap. The crate's rubbers and the Hookean metal are; a user's own
/// isotropic energy says so by `impl Isotropic<F> for MyEnergy {}`.
pub trait Isotropic<F: Float>: MembraneEnergy<F> {}
impl<F: Float> Isotropic<F> for Mooney<F> {}
impl<F: Float> Isotropic<F> for NeoHookean<F> {}
impl<F: Float> Isotropic<F> for Hbl<F> {}
impl<F: Float> Isotropic<F> for Hookean<F> {}

/// The tension state of a point of a relaxed membrane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tension {
    /// Both principal stresses positive: the law as it is.
    Taut,
    /// Tension in one direction, the other relaxed by wrinkles.
    Wrinkled,
    /// No direction stretched: no stress at all.
    Slack,
}

/// A point's state: its tension, the direction of its tension rays (the major principal
/// direction of C in the element's local frame; the wrinkles run along it) and its wrinkle
/// strain, the lateral contraction beyond the natural one, √c̃₂ − √c₂ (a stretch; zero unless
/// wrinkled).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrinkleState {
    pub tension: Tension,
    pub direction: [f64; 2],
    pub wrinkle_strain: f64,
}

/// Pipkin's relaxed energy of an isotropic membrane energy `W` (module doc), with an optional
/// small fraction ε of W added everywhere ([`Relaxed::with_residual_stiffness`]): the
/// regularisation that gives a slack point some stiffness, at the price of a compressive stress
/// ε S where the sheet is wrinkled or slack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxed<W> {
    law: W,
    residual: f64,
}

impl<W> Relaxed<W> {
    /// The relaxed energy of `law` (no regularisation).
    pub fn new(law: W) -> Self {
        Self { law, residual: 0.0 }
    }

    /// W_rel + ε W: ε ≥ 0 (1e-6 … 1e-3 are the usual sizes), kept finite.
    pub fn with_residual_stiffness(self, epsilon: f64) -> Result<Self, super::MaterialError> {
        if !(epsilon.is_finite() && epsilon >= 0.0) {
            return Err(super::MaterialError::NonPositive {
                name: "residual stiffness",
                value: epsilon,
            });
        }
        Ok(Self {
            residual: epsilon,
            ..self
        })
    }

    /// The wrapped law.
    pub fn law(&self) -> &W {
        &self.law
    }
}

/// ∂W/∂c₂ and ∂²W/∂c₂² at diag(c₁, c₂), in real arithmetic.
fn lateral<F: Float, W: MembraneEnergy<F>>(w: &W, c1: F, c2: F) -> (F, F) {
    let zero = Dual2::from_re(F::zero());
    let (_, d1, d2) = second_derivative(
        |c2| w.energy(&Matrix2::new(Dual2::from_re(c1), zero, zero, c2)),
        c2,
    );
    (d1, d2)
}

/// The principal values (c₁ ≥ c₂) of a symmetric 2 × 2 matrix and the major direction.
fn principal<F: Float>(c: &Matrix2<F>) -> (F, F, [f64; 2]) {
    let half_tr = (c[(0, 0)] + c[(1, 1)]) * F::HALF;
    let half_diff = (c[(0, 0)] - c[(1, 1)]) * F::HALF;
    let off = c[(0, 1)];
    let r = (half_diff * half_diff + off * off).sqrt();
    // the major direction: angle φ with tan 2φ = 2C₁₂/(C₁₁ − C₂₂)
    let phi = off.as_f64().atan2(half_diff.as_f64()) * 0.5;
    (half_tr + r, half_tr - r, [phi.cos(), phi.sin()])
}

impl<W> Relaxed<W> {
    /// The natural lateral value c̃₂(c₁) of uniaxial tension (∂W/∂c₂ = 0), bracketed in
    /// (0, c₁] and found by Newton's method kept inside the bracket, to round-off.
    pub fn natural_width<F: Float>(&self, c1: F) -> F
    where
        W: Isotropic<F>,
    {
        let g = |c2: F| lateral(&self.law, c1, c2);
        // S₂ > 0 at c₂ = c₁ > 1 (equibiaxial stretch); halve down to a compressive c₂
        let (mut lo, mut hi) = (c1 * F::HALF, c1);
        let mut tries = 0;
        while g(lo).0 > F::zero() && tries < 60 {
            hi = lo;
            lo *= F::HALF;
            tries += 1;
        }
        let mut x = (lo + hi) * F::HALF;
        for _ in 0..100 {
            let (f, df) = g(x);
            if f > F::zero() {
                hi = x;
            } else {
                lo = x;
            }
            let newton = x - f / df;
            let next = if df > F::zero() && newton > lo && newton < hi {
                newton
            } else {
                (lo + hi) * F::HALF
            };
            let done = (next - x).abs() <= F::epsilon() * F::of(4.0) * x.abs();
            x = next;
            if done || hi - lo <= F::epsilon() * hi {
                break;
            }
        }
        x
    }

    /// The state of a point at C (real).
    pub fn state<F: Float>(&self, c: &Matrix2<F>) -> WrinkleState
    where
        W: Isotropic<F>,
    {
        let (c1, c2, direction) = principal(c);
        if c1 <= F::one() {
            return WrinkleState {
                tension: Tension::Slack,
                direction,
                wrinkle_strain: 0.0,
            };
        }
        if lateral(&self.law, c1, c2).0 > F::zero() {
            return WrinkleState {
                tension: Tension::Taut,
                direction,
                wrinkle_strain: 0.0,
            };
        }
        let natural = self.natural_width(c1);
        WrinkleState {
            tension: Tension::Wrinkled,
            direction,
            wrinkle_strain: natural.as_f64().max(0.0).sqrt() - c2.as_f64().max(0.0).sqrt(),
        }
    }

    /// The relaxed energy alone (without the residual stiffness).
    fn relaxed<F: Float, T: Scalar<F>>(&self, c: &Matrix2<T>) -> T
    where
        W: Isotropic<F>,
    {
        let re = c.map(|v| v.re());
        match self.state(&re).tension {
            Tension::Taut => self.law.energy(c),
            Tension::Slack => T::zero(),
            Tension::Wrinkled => {
                let (c1_re, _, _) = principal(&re);
                let natural = self.natural_width(c1_re);
                // c₁ over the dual numbers (the discriminant is positive here)
                let half_tr = (c[(0, 0)] + c[(1, 1)]) * F::HALF;
                let half_diff = (c[(0, 0)] - c[(1, 1)]) * F::HALF;
                let off = (c[(0, 1)] + c[(1, 0)]) * F::HALF;
                let c1 = half_tr + (half_diff * half_diff + off * off).sqrt();
                // one Newton step in the dual numbers from the real root: c̃₂ and its first
                // derivatives exact (implicit-function theorem)
                let w2 = {
                    let zero = Dual::from_re(T::zero());
                    let x = Matrix2::new(
                        Dual::from_re(c1),
                        zero,
                        zero,
                        Dual::new(T::from(natural), T::one()),
                    );
                    self.law.energy(&x).eps
                };
                let (_, w22) = lateral(&self.law, c1_re, natural);
                let c2 = T::from(natural) - w2 / w22;
                let zero = T::zero();
                self.law.energy(&Matrix2::new(c1, zero, zero, c2))
            }
        }
    }
}

impl<F: Float, W: Isotropic<F>> MembraneEnergy<F> for Relaxed<W> {
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T {
        let w = self.relaxed::<F, T>(c);
        if self.residual > 0.0 {
            w + self.law.energy(c) * F::of(self.residual)
        } else {
            w
        }
    }
}

/// The first derivative of W along c₁ at diag(c₁, c₂) (S₁ / 2), in real arithmetic.
pub fn axial_derivative<F: Float, W: MembraneEnergy<F>>(w: &W, c1: F, c2: F) -> F {
    let zero = Dual::from_re(F::zero());
    first_derivative(
        |c1| w.energy(&Matrix2::new(c1, zero, zero, Dual::from_re(c2))),
        c1,
    )
    .1
}
