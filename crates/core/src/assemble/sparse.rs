//! Assembly into triplets, for a model too large for dense matrices: the
//! same entries as [`Model::assemble`], with its own limits.

use crate::model::{Model, ModelError, ModelErrorKind, ParameterValues};
use crate::system::SparseSystem;
use crate::terms::{SparseBlocks, Terms};

impl Model {
    /// Assembles M, C, K and the input terms as triplets, for a model too
    /// large for dense matrices: its lowest modes are found by
    /// [`crate::modal::lowest::lowest_modes`]. The terms are exactly those
    /// of [`Model::assemble`].
    ///
    /// # Errors
    /// As [`Model::assemble`], except that a mass matrix that is singular
    /// without a coordinate lacking inertia is found by the analysis
    /// (its factorisation), not here; and
    /// [`ModelErrorKind::TooManyCoordinates`] beyond
    /// [`MAX_SPARSE_COORDINATES`](crate::model::attach::MAX_SPARSE_COORDINATES),
    /// [`ModelErrorKind::TooManyTerms`] beyond
    /// [`MAX_SPARSE_ENTRIES`](crate::terms::MAX_SPARSE_ENTRIES).
    ///
    /// # Examples
    /// ```
    /// let model = bodyvib_core::presets::load("seated7")?;
    /// let sparse = model.assemble_sparse()?;
    /// assert_eq!(sparse.n(), model.assemble()?.n());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn assemble_sparse(&self) -> Result<SparseSystem, ModelError> {
        self.assemble_sparse_with(&self.parameter_values()?)
    }

    /// [`Model::assemble_sparse`] with given parameter values.
    ///
    /// # Errors
    /// As [`Model::assemble_sparse`].
    pub fn assemble_sparse_with(
        &self,
        values: &ParameterValues,
    ) -> Result<SparseSystem, ModelError> {
        let count = self.composite_size().0;
        let limit = crate::model::attach::MAX_SPARSE_COORDINATES;
        if count > limit {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::TooManyCoordinates { count, limit },
            ));
        }
        // Bodies and joints are linearised densely, and each output, input
        // and nonlinear element keeps a row over every variable.
        let (m, rows) = (self.composite_size().1, self.composite_rows());
        let width = count + m;
        if count > crate::model::attach::MAX_COORDINATES && self.composite_has_bodies() {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::BodiesTooLarge {
                    count,
                    limit: crate::model::attach::MAX_COORDINATES,
                },
            ));
        }
        if rows.saturating_mul(width) > crate::terms::MAX_SPARSE_ENTRIES {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::TooManyTerms {
                    limit: crate::terms::MAX_SPARSE_ENTRIES,
                },
            ));
        }
        let sys = self.assemble_raw::<SparseBlocks>(values)?;
        if [&sys.mass, &sys.damping, &sys.stiffness]
            .iter()
            .any(|b| b.overflowed())
        {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::TooManyTerms {
                    limit: crate::terms::MAX_SPARSE_ENTRIES,
                },
            ));
        }
        let mut inertia = vec![false; sys.n()];
        for (i, _, _) in sys.mass.coordinate_entries() {
            inertia[i] = true;
        }
        if let Some(i) = inertia.iter().position(|&has| !has) {
            return Err(self.coordinate_error(
                i,
                ModelErrorKind::NoInertia(sys.coordinates[i].name.clone()),
            ));
        }
        Ok(sys)
    }

    /// Outputs, inputs and nonlinear elements of the composite: the rows
    /// over every variable it keeps.
    fn composite_rows(&self) -> usize {
        let own = self.outputs.len() + self.inputs.len() + self.nonlinear.len();
        self.attachments
            .iter()
            .fold(own, |sum, a| sum.saturating_add(a.model.composite_rows()))
    }

    /// Whether the model or one it attaches has bodies and joints.
    fn composite_has_bodies(&self) -> bool {
        self.body_part.is_some()
            || self
                .attachments
                .iter()
                .any(|a| a.model.composite_has_bodies())
    }
}
