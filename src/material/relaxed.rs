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
//! discriminant is positive), the natural width c̃₂ is found in real arithmetic (Newton from
//! the incompressible c₁^(−1/2), kept inside the bracket [c₂, c₁], to round-off) and carried to
//! the dual numbers to first order by the implicit-function theorem, c̃₂ + (c₁ − c₁⁰)(−W₂₁/W₂₂):
//! exact first derivatives of c̃₂, which is all the Hessian of W(c₁, c̃₂(c₁)) needs, because its
//! c̃₂″ term is multiplied by W₂ = 0. This chain rule is written by hand for speed; the energy W
//! itself, its derivatives W₂₁, W₂₂ and c₁(C) are AD.
//!
//! Only isotropic energies are relaxed this way ([`Isotropic`]: an anisotropic fabric's
//! wrinkled energy minimises over the direction too); laws with history are not wrapped.
use super::law::{ConstitutiveLaw, Response, StateVariable};
use super::membrane_law::{cauchy_green, membrane_response};
use super::{Hbl, Hookean, MembraneEnergy, Mooney, NeoHookean};
use crate::scalar::{Float, Scalar};
use nalgebra::{Matrix2, SVector};
use num_dual::{first_derivative, second_derivative, Dual, Dual2, Dual2SVec};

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

/// ∂W/∂c₂ at diag(c₁, c₂) (S₂/2), in real arithmetic: the taut test.
fn lateral_derivative<F: Float, W: MembraneEnergy<F>>(w: &W, c1: F, c2: F) -> F {
    let zero = Dual::from_re(F::zero());
    first_derivative(
        |c2| w.energy(&Matrix2::new(Dual::from_re(c1), zero, zero, c2)),
        c2,
    )
    .1
}

/// ∂²W/∂c₂∂c₁ and ∂²W/∂c₂² at diag(c₁, c₂), in real arithmetic.
fn mixed<F: Float, W: MembraneEnergy<F>>(w: &W, c1: F, c2: F) -> (F, F) {
    let (_, _, h) = num_dual::hessian(
        |v: SVector<Dual2SVec<F, 2>, 2>| {
            let zero = Dual2SVec::from_re(F::zero());
            w.energy(&Matrix2::new(v[0], zero, zero, v[1]))
        },
        &SVector::from([c1, c2]),
    );
    (h[(1, 0)], h[(1, 1)])
}

/// The principal values (c₁ ≥ c₂) of a symmetric 2 × 2 matrix and the major direction.
fn principal<F: Float>(c: &Matrix2<F>) -> (F, F) {
    let half_tr = (c[(0, 0)] + c[(1, 1)]) * F::HALF;
    let half_diff = (c[(0, 0)] - c[(1, 1)]) * F::HALF;
    let off = c[(0, 1)];
    let r = (half_diff * half_diff + off * off).sqrt();
    (half_tr + r, half_tr - r)
}

/// The major principal direction of a symmetric 2 × 2 matrix: angle φ with
/// tan 2φ = 2C₁₂/(C₁₁ − C₂₂).
fn major_direction<F: Float>(c: &Matrix2<F>) -> [f64; 2] {
    let half_diff = (c[(0, 0)] - c[(1, 1)]).as_f64() * 0.5;
    let phi = c[(0, 1)].as_f64().atan2(half_diff) * 0.5;
    [phi.cos(), phi.sin()]
}

impl<W> Relaxed<W> {
    /// The natural lateral value c̃₂(c₁) of uniaxial tension (∂W/∂c₂ = 0), bracketed in
    /// (0, c₁] and found by Newton's method kept inside the bracket, to round-off.
    pub fn natural_width<F: Float>(&self, c1: F) -> F
    where
        W: Isotropic<F>,
    {
        // S₂ > 0 at c₂ = c₁ > 1 (equibiaxial stretch); halve down to a compressive c₂
        let mut lo = c1 * F::HALF;
        let mut tries = 0;
        while lateral(&self.law, c1, lo).0 > F::zero() && tries < 60 {
            lo *= F::HALF;
            tries += 1;
        }
        self.root_between(c1, lo, c1)
    }

    /// The root of ∂W/∂c₂(c₁, ·) in [lo, hi] (compressive at lo, tensile at hi): Newton from
    /// the incompressible sheet's c₁^(−1/2) (exact for neo-Hookean), kept inside the bracket.
    fn root_between<F: Float>(&self, c1: F, mut lo: F, mut hi: F) -> F
    where
        W: Isotropic<F>,
    {
        let guess = F::one() / c1.sqrt();
        let mut x = if guess > lo && guess < hi {
            guess
        } else {
            (lo + hi) * F::HALF
        };
        for _ in 0..100 {
            let (f, df) = lateral(&self.law, c1, x);
            if f == F::zero() {
                break;
            }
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

    /// The state of a point at C (real), with (c₁, c̃₂) where it is wrinkled; the direction
    /// left zero (the energy does not need it).
    fn classify<F: Float>(&self, c: &Matrix2<F>) -> (WrinkleState, Option<(F, F)>)
    where
        W: Isotropic<F>,
    {
        let (c1, c2) = principal(c);
        let state = |tension, wrinkle_strain| WrinkleState {
            tension,
            direction: [0.0, 0.0],
            wrinkle_strain,
        };
        if c1 <= F::one() {
            return (state(Tension::Slack, 0.0), None);
        }
        if lateral_derivative(&self.law, c1, c2) > F::zero() {
            return (state(Tension::Taut, 0.0), None);
        }
        // c₂ itself is compressive, c₁ tensile: the bracket
        let natural = self.root_between(c1, c2, c1);
        let strain = natural.as_f64().max(0.0).sqrt() - c2.as_f64().max(0.0).sqrt();
        (state(Tension::Wrinkled, strain), Some((c1, natural)))
    }

    /// The state of a point at C (real).
    pub fn state<F: Float>(&self, c: &Matrix2<F>) -> WrinkleState
    where
        W: Isotropic<F>,
    {
        WrinkleState {
            direction: major_direction(c),
            ..self.classify(c).0
        }
    }

    /// The relaxed energy alone (without the residual stiffness).
    fn relaxed<F: Float, T: Scalar<F>>(&self, c: &Matrix2<T>) -> T
    where
        W: Isotropic<F>,
    {
        let re = c.map(|v| v.re());
        match self.classify(&re) {
            (s, _) if s.tension == Tension::Taut => self.law.energy(c),
            (_, None) => T::zero(),
            (_, Some((c1_re, natural))) => {
                // c₁ over the dual numbers (the discriminant is positive here)
                let half_tr = (c[(0, 0)] + c[(1, 1)]) * F::HALF;
                let half_diff = (c[(0, 0)] - c[(1, 1)]) * F::HALF;
                let off = (c[(0, 1)] + c[(1, 0)]) * F::HALF;
                let c1 = half_tr + (half_diff * half_diff + off * off).sqrt();
                // c̃₂(c₁) to first order in the dual numbers by the implicit-function theorem,
                // dc̃₂/dc₁ = −W₂₁/W₂₂ at the real root: exact first derivatives, all the
                // Hessian of W(c₁, c̃₂(c₁)) needs (its d²c̃₂ term is multiplied by W₂ = 0)
                let (w21, w22) = mixed(&self.law, c1_re, natural);
                let c2 = T::from(natural) + (c1 - T::from(c1_re)) * (-w21 / w22);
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

/// The relaxed membrane as a law of the elements (`Model::builder(..).membrane(.., Relaxed::new(law),
/// h)`), its output naming each point's state: `tension_state` (0 taut, 1 wrinkled, 2 slack),
/// `wrinkle_direction` (the tension rays' direction in the element's local frame) and
/// `wrinkle_strain` (√c̃₂ − √c₂).
impl<F: Float, W: Isotropic<F> + Send> ConstitutiveLaw<F, 3> for Relaxed<W> {
    type State = ();
    fn initial_state(&self) {}
    #[inline]
    fn response(&self, e: &SVector<F, 3>, _state: &(), _dt: F) -> Response<F, 3> {
        membrane_response(self, e)
    }
    fn advance(&self, _e: &SVector<F, 3>, _state: &(), _dt: F) {}
    fn strain_variables(&self, e: &SVector<F, 3>, _state: &()) -> Vec<StateVariable> {
        let s = self.state(&cauchy_green::<F, F>(e));
        let code = match s.tension {
            Tension::Taut => 0.0,
            Tension::Wrinkled => 1.0,
            Tension::Slack => 2.0,
        };
        vec![
            StateVariable::new("tension_state", vec![code]),
            StateVariable::new("wrinkle_direction", s.direction.to_vec()),
            StateVariable::new("wrinkle_strain", vec![s.wrinkle_strain]),
        ]
    }
}
