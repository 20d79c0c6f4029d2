//! The 2-node axial bar in 3-D at finite strain: the stiffeners of Oden & Kubitza §6.1 ("composite
//! bar and plate elements"), with the energy of Eq. (53) in one dimension.
//!
//! Reference length L₀, area A, current end positions x = (x₀, x₁) ∈ ℝ⁶, d = x₁ − x₀. The axial
//! right Cauchy–Green C = d·d / L₀², the Green–Lagrange strain γ = ½(C − 1) and the element energy
//! Π_e = A L₀ W(C); for the Hookean material W = ½ E γ², so Π_e = ½ E A L₀ γ².
//!
//! Three routes give the same force and tangent:
//! - [`Bar2::force_and_stiffness_ad`]: Π_e written once over `Dual2SVec<F, 6>` — the all-AD
//!   reference;
//! - [`Bar2::force_and_stiffness`]: AD of W(C) in its one variable (`Dual2<F>`), chained
//!   with the exact kinematics ∂C/∂x = (2/L₀²)(−d, d), ∂²C/∂x² = (2/L₀²)[[I, −I], [−I, I]]:
//!   f = A L₀ W′ ∂C/∂x, K = A L₀ (W″ ∂C/∂x ⊗ ∂C/∂x + W′ ∂²C/∂x²) — the production route; the chain
//!   rule is exact and generic in W, only W′, W″ come from AD;
//! - [`hand_force_and_stiffness`]: the closed form for the Hookean bar, written out by hand
//!   (verification and benchmarks only): N = E A γ, f = (N/L₀)(−d, d),
//!   K = (E A/L₀³) [[d dᵀ, −d dᵀ], [−d dᵀ, d dᵀ]] + (N/L₀) [[I, −I], [−I, I]].
use crate::ad;
use crate::discrete::{positive_or, Element};
use crate::material::AxialEnergy;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector, Vector3};

/// Why a bar cannot be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Bar2Error {
    /// The two reference nodes coincide (or a coordinate is not finite).
    #[error("bar of zero reference length (L₀ = {length:.3e})")]
    ZeroLength { length: f64 },
    /// The cross-section area is not positive and finite.
    #[error("bar area A = {area} must be positive and finite")]
    Area { area: f64 },
}

/// Reference geometry of one bar.
#[derive(Debug, Clone, Copy)]
pub struct Bar2<F: Float> {
    /// Reference length L₀.
    pub length: F,
    /// Cross-section area A (reference).
    pub area: F,
}

impl<F: Float> Bar2<F> {
    /// A bar between two reference positions with cross-section `area`.
    pub fn new(x_ref: [Vector3<F>; 2], area: F) -> Result<Self, Bar2Error> {
        let d = x_ref[1] - x_ref[0];
        let length = d.dot(&d).sqrt();
        let scale = x_ref[0].dot(&x_ref[0]).max(x_ref[1].dot(&x_ref[1])).sqrt();
        if !(length.as_f64() > 1e-12 * scale.as_f64()) || !length.is_finite() {
            return Err(Bar2Error::ZeroLength {
                length: length.as_f64(),
            });
        }
        let a = area.as_f64();
        if !(a.is_finite() && a > 0.0) {
            return Err(Bar2Error::Area { area: a });
        }
        Ok(Self { length, area })
    }

    /// Axial C = |x₁ − x₀|² / L₀² at positions x (6).
    #[inline]
    pub fn stretch_squared<T: Scalar<F>>(&self, x: &SVector<T, 6>) -> T {
        let (a, b, c) = (x[3] - x[0], x[4] - x[1], x[5] - x[2]);
        (a * a + b * b + c * c) / (self.length * self.length)
    }

    /// Green–Lagrange axial strain γ = ½(C − 1).
    pub fn green_strain(&self, x: &SVector<F, 6>) -> F {
        (self.stretch_squared(x) - F::one()) * F::HALF
    }

    /// Π_e = A L₀ W(C), generic over the scalar.
    #[inline]
    pub fn energy<T: Scalar<F>, M: AxialEnergy<F>>(&self, m: &M, x: &SVector<T, 6>) -> T {
        m.energy(self.stretch_squared(x)) * (self.area * self.length)
    }

    /// Internal force and tangent by AD of the whole element energy (`Dual2SVec<F, 6>`): the
    /// reference route.
    pub fn force_and_stiffness_ad<M: AxialEnergy<F>>(
        &self,
        m: &M,
        x: &SVector<F, 6>,
    ) -> (F, SVector<F, 6>, SMatrix<F, 6, 6>) {
        ad::energy_hessian(|x| self.energy(m, &x), x)
    }

    /// Internal force and tangent by material-level AD of W(C) chained with the exact kinematics
    /// (the production route; see the module doc). W′ and W″ come from one second-order dual
    /// number of the one variable C (`Dual2<F>`); the chain rule is written on the 3 × 3 block
    /// B = A L₀ (W″ (4/L₀⁴) d dᵀ + W′ (2/L₀²) I) of K = [[B, −B], [−B, B]], as the structure of
    /// ∂C/∂x gives it.
    pub fn force_and_stiffness<M: AxialEnergy<F>>(
        &self,
        m: &M,
        x: &SVector<F, 6>,
    ) -> (F, SVector<F, 6>, SMatrix<F, 6, 6>) {
        let (w, dw, d2w) = ad::scalar_second_derivative(|c| m.energy(c), self.stretch_squared(x));
        let scale = self.area * self.length;
        let l2 = self.length * self.length;
        let d = Vector3::new(x[3] - x[0], x[4] - x[1], x[5] - x[2]);
        // f = A L₀ W′ ∂C/∂x with ∂C/∂x = (2/L₀²)(−d, d): t is the force per unit of d
        let t = dw * scale * F::TWO / l2;
        let km = d2w * scale * F::TWO * F::TWO / (l2 * l2);
        let mut force = SVector::<F, 6>::zeros();
        let mut k = SMatrix::<F, 6, 6>::zeros();
        for i in 0..3 {
            force[i] = -d[i] * t;
            force[3 + i] = d[i] * t;
            for j in 0..3 {
                let v = km * d[i] * d[j] + if i == j { t } else { F::zero() };
                k[(i, j)] = v;
                k[(3 + i, 3 + j)] = v;
                k[(i, 3 + j)] = -v;
                k[(3 + i, j)] = -v;
            }
        }
        (w * scale, force, k)
    }
}

/// Hand-derived Hookean bar (W = ½ E γ², **verification and benchmarks only**): Π_e, f and K in
/// closed form (module doc), no AD.
pub fn hand_force_and_stiffness<F: Float>(
    young: F,
    bar: &Bar2<F>,
    x: &SVector<F, 6>,
) -> (F, SVector<F, 6>, SMatrix<F, 6, 6>) {
    let l0 = bar.length;
    let d = Vector3::new(x[3] - x[0], x[4] - x[1], x[5] - x[2]);
    let gamma = (d.dot(&d) / (l0 * l0) - F::one()) * F::HALF;
    let ea = young * bar.area;
    let n = ea * gamma; // axial 2nd Piola–Kirchhoff force S A
    let energy = ea * l0 * gamma * gamma * F::HALF;
    let mut f = SVector::<F, 6>::zeros();
    let mut k = SMatrix::<F, 6, 6>::zeros();
    let km = ea / (l0 * l0 * l0);
    let kg = n / l0;
    for i in 0..3 {
        f[i] = -d[i] * kg;
        f[3 + i] = d[i] * kg;
        for j in 0..3 {
            let v = km * d[i] * d[j] + if i == j { kg } else { F::zero() };
            k[(i, j)] = v;
            k[(3 + i, 3 + j)] = v;
            k[(i, 3 + j)] = -v;
            k[(3 + i, j)] = -v;
        }
    }
    (energy, f, k)
}

/// W = C/2 per unit volume: a unit axial tension (the membrane's unit-tension metric in 1-D).
struct UnitAxialTension;
impl<F: Float> AxialEnergy<F> for UnitAxialTension {
    fn energy<T: Scalar<F>>(&self, c: T) -> T {
        c * F::HALF
    }
}

/// The bar in assembly: elastic, no history, no pressure load.
impl<F: Float, M: AxialEnergy<F>> Element<F, M, 6> for Bar2<F> {
    type State = ();
    type Error = Bar2Error;
    fn initial_state(&self, _m: &M) {}
    fn validate(&self) -> Result<(), Bar2Error> {
        positive_or(self.area, |area| Bar2Error::Area { area })?;
        positive_or(self.length, |length| Bar2Error::ZeroLength { length })
    }
    fn internal(
        &self,
        m: &M,
        x_ref: &SVector<F, 6>,
        u: &SVector<F, 6>,
        _history: &[()],
        _dt: F,
    ) -> Result<(F, SVector<F, 6>, SMatrix<F, 6, 6>), Bar2Error> {
        // a bar cannot invert: Π_e is finite for every finite x (C = 0 included)
        Ok(self.force_and_stiffness(m, &(x_ref + u)))
    }
    fn pressure_load(&self, _x: &SVector<F, 6>) -> (SVector<F, 6>, SMatrix<F, 6, 6>) {
        (SVector::zeros(), SMatrix::zeros())
    }
    fn metric_hessian(&self, x: &SVector<F, 6>) -> Option<SMatrix<F, 6, 6>> {
        Some(self.force_and_stiffness(&UnitAxialTension, x).2)
    }
}
