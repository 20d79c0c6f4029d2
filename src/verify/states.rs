//! Deformed states to verify on, from one seeded generator.
use nalgebra::{Matrix3, SVector, Vector3};
use rand::{Rng as _, SeedableRng};

/// The one random-number source of the crate's verification: PCG64 (rand_pcg), seeded.
pub type Rng = rand_pcg::Pcg64;

/// A generator from a seed: the same seed gives the same states on every machine.
pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// Bounds of the random deformation applied by [`States::positions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deform {
    /// Range of the principal stretches λ of the stretch tensor U (default 0.7 … 1.6).
    pub stretch: (f64, f64),
    /// Largest rigid rotation angle |φ|, rad (default 1.0).
    pub max_rotation: f64,
    /// Nodal noise, as a fraction of the element size (largest node distance from the centroid,
    /// default 0.05); it makes the deformation non-affine.
    pub noise: f64,
    /// Rigid translation, as a fraction of the element size (default 0.5).
    pub translation: f64,
}

impl Default for Deform {
    fn default() -> Self {
        Self {
            stretch: (0.7, 1.6),
            max_rotation: 1.0,
            noise: 0.05,
            translation: 0.5,
        }
    }
}

/// A user's sampler of states.
pub type Sampler<'a, const N: usize> = Box<dyn FnMut(&mut Rng) -> SVector<f64, N> + 'a>;

/// How [`crate::verify::Check`] samples its deformed states.
pub enum States<'a, const N: usize> {
    /// Nodal positions with `dim` components per node (1, 2 or 3; N = dim × nodes):
    /// x_n = c + t + R U (X_n − c) + δ_n, c the centroid of the reference nodes X_n, U = Q Λ Qᵀ a
    /// stretch with a random orientation Q and principal stretches Λ in `deform.stretch`, R a
    /// rotation by |φ| ≤ `deform.max_rotation` (about a random axis in 3-D), t a translation and
    /// δ_n a nodal noise, both scaled by the element size.
    Positions {
        /// Reference positions X (the first state is never X itself).
        reference: SVector<f64, N>,
        /// Components per node.
        dim: usize,
        /// Bounds of the deformation.
        deform: Deform,
    },
    /// x = x₀ + δ with δ_k uniform in [−a_k, a_k]: for displacement and rotation dofs.
    Perturb {
        /// Centre x₀ (e.g. zero displacements).
        centre: SVector<f64, N>,
        /// Amplitudes a_k per dof.
        amplitude: SVector<f64, N>,
    },
    /// The user's sampler, called with the harness' generator.
    Custom(Sampler<'a, N>),
    /// An explicit list of states (the number of states is the list's length).
    List(Vec<SVector<f64, N>>),
}

impl<'a, const N: usize> States<'a, N> {
    /// Nodal positions in `dim`-D around `reference` with the default [`Deform`] bounds.
    pub fn positions(reference: SVector<f64, N>, dim: usize) -> Self {
        Self::Positions {
            reference,
            dim,
            deform: Deform::default(),
        }
    }

    /// Nodal positions with chosen deformation bounds.
    pub fn positions_with(reference: SVector<f64, N>, dim: usize, deform: Deform) -> Self {
        Self::Positions {
            reference,
            dim,
            deform,
        }
    }

    /// Bounded uniform increments about `centre`.
    pub fn perturb(centre: SVector<f64, N>, amplitude: SVector<f64, N>) -> Self {
        Self::Perturb { centre, amplitude }
    }

    /// The user's own sampler.
    pub fn custom(f: impl FnMut(&mut Rng) -> SVector<f64, N> + 'a) -> Self {
        Self::Custom(Box::new(f))
    }

    /// The k-th sample, drawn from `rng` (a `List` returns its k-th entry, cyclically).
    pub fn sample(&mut self, rng: &mut Rng, k: usize) -> SVector<f64, N> {
        match self {
            Self::Positions {
                reference,
                dim,
                deform,
            } => deform_positions(reference, *dim, deform, rng),
            Self::Perturb { centre, amplitude } => {
                SVector::from_fn(|i, _| centre[i] + amplitude[i] * rng.random_range(-1.0..=1.0))
            }
            Self::Custom(f) => f(rng),
            Self::List(v) => v[k % v.len()],
        }
    }
}

/// A rotation matrix by angle φ about a uniformly distributed axis (Rodrigues' formula).
fn rotation3(rng: &mut Rng, phi: f64) -> Matrix3<f64> {
    let axis = loop {
        let v = Vector3::<f64>::from_fn(|_, _| rng.random_range(-1.0..=1.0));
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            break v / n;
        }
    };
    let k = axis.cross_matrix();
    Matrix3::identity() + k * phi.sin() + k * k * (1.0 - phi.cos())
}

fn rotation(rng: &mut Rng, dim: usize, phi: f64) -> Matrix3<f64> {
    match dim {
        3 => rotation3(rng, phi),
        2 => {
            let (s, c) = phi.sin_cos();
            Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
        }
        _ => Matrix3::identity(),
    }
}

fn deform_positions<const N: usize>(
    reference: &SVector<f64, N>,
    dim: usize,
    d: &Deform,
    rng: &mut Rng,
) -> SVector<f64, N> {
    assert!(
        (1..=3).contains(&dim) && N.is_multiple_of(dim),
        "States::positions: {N} dofs are not nodes of dimension {dim}"
    );
    let nodes = N / dim;
    let node =
        |n: usize| Vector3::from_fn(|i, _| if i < dim { reference[dim * n + i] } else { 0.0 });
    let c = (0..nodes).map(node).sum::<Vector3<f64>>() / nodes as f64;
    let size = (0..nodes)
        .map(|n| (node(n) - c).norm())
        .fold(0.0f64, f64::max)
        .max(1e-300);
    // U = Q Λ Qᵀ with a uniformly oriented frame Q
    let angle = rng.random_range(0.0..=std::f64::consts::PI);
    let q = rotation(rng, dim, angle);
    let (lo, hi) = d.stretch;
    let lam = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| {
        if i < dim {
            rng.random_range(lo..=hi)
        } else {
            1.0
        }
    }));
    let u = q * lam * q.transpose();
    let phi = rng.random_range(-d.max_rotation..=d.max_rotation);
    let r = rotation(rng, dim, phi);
    let t = Vector3::from_fn(|i, _| {
        if i < dim {
            d.translation * size * rng.random_range(-1.0..=1.0)
        } else {
            0.0
        }
    });
    let f = r * u;
    let mut x = SVector::<f64, N>::zeros();
    for n in 0..nodes {
        let y = c + t + f * (node(n) - c);
        for i in 0..dim {
            x[dim * n + i] = y[i] + d.noise * size * rng.random_range(-1.0..=1.0);
        }
    }
    x
}

/// u = x − X over any scalar: the displacements of a state sampled as positions x
/// ([`States::positions`]), for the element routes that take the reference positions and the
/// displacements (X, u) — the derivatives in u are the derivatives in x.
pub fn displacement<T: crate::scalar::Scalar<f64>, const N: usize>(
    x: &SVector<T, N>,
    x_ref: &SVector<f64, N>,
) -> SVector<T, N> {
    x.zip_map(x_ref, |a, b| a - b)
}
