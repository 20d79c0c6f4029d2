//! Chambers as items of the model builder: `Model::builder(&mesh) … .chamber(c).build()` gives a
//! [`Sealed`] problem instead of a bare [`crate::model::Problem`]. Chambers come after the
//! parts, supports and loads (the builder extension lives here, so the model knows nothing of
//! gases and the imports stay one way).
use super::chamber::{Chamber, ChamberError, Sealed};
use crate::model::ModelBuilder;
use crate::scalar::Float;

/// A model builder with chambers posed (see [`WithChambers::chamber`]).
pub struct SealedBuilder<'a, F: Float> {
    builder: ModelBuilder<'a, F>,
    chambers: Vec<Chamber>,
}

/// `.chamber(c)` on a [`ModelBuilder`].
pub trait WithChambers<'a, F: Float> {
    /// Pose a chamber of gas over one of the mesh's cell sets (after the parts, supports and
    /// loads); build the whole with [`SealedBuilder::build`].
    fn chamber(self, chamber: Chamber) -> SealedBuilder<'a, F>;
}

impl<'a, F: Float + 'static> WithChambers<'a, F> for ModelBuilder<'a, F> {
    fn chamber(self, chamber: Chamber) -> SealedBuilder<'a, F> {
        SealedBuilder {
            builder: self,
            chambers: vec![chamber],
        }
    }
}

impl<F: Float + 'static> SealedBuilder<'_, F> {
    /// One more chamber (several chambers in one model, each its own gas).
    pub fn chamber(mut self, chamber: Chamber) -> Self {
        self.chambers.push(chamber);
        self
    }

    /// Build the problem and seal its chambers: a [`crate::model::BuildError`] of the model
    /// or a [`ChamberError`] of a chamber.
    pub fn build(self) -> Result<Sealed<F>, ChamberError> {
        let problem = self.builder.build()?;
        Sealed::new(problem, self.chambers)
    }
}
