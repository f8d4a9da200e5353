//! A displacement profile (an ISO 8608 road, or any displacement PSD) as
//! the whole motion of an input: Gaussian random displacement synthesised
//! as in [`super::signal`], then differentiated by [`super::convert`] into
//! velocity and acceleration. The simulator takes the displacement as it
//! is, so the absolute motion of every coordinate follows the profile
//! without drift.

use super::convert::{InputKind, MotionBlock, ToMotion};
use super::signal::{Generator, Kind, Psd, SignalError};

/// A streaming generator of a random displacement profile's motion.
pub struct Profile {
    generator: Generator,
    convert: ToMotion,
    raw: Vec<f64>,
}

impl Profile {
    /// A profile with displacement PSD `psd` (m²/Hz) at `fs_hz`, from `seed`.
    ///
    /// # Errors
    /// [`SignalError`] for a bad rate or a PSD reaching the Nyquist frequency.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::sim::convert::MotionBlock;
    /// use bodyvib_core::sim::profile::Profile;
    /// use bodyvib_core::sim::signal::Psd;
    /// let psd = Psd::road_displacement('C', 20.0)?;
    /// let mut road = Profile::new(psd, 1, 1000.0)?;
    /// let mut m = MotionBlock::default();
    /// road.fill(10_000, &mut m);
    /// assert_eq!(m.len(), 10_000 - 3); // three samples of look-ahead
    /// # Ok::<(), bodyvib_core::sim::signal::SignalError>(())
    /// ```
    pub fn new(psd: Psd, seed: u64, fs_hz: f64) -> Result<Profile, SignalError> {
        Ok(Profile {
            generator: Generator::new(Kind::Random { psd, seed }, fs_hz)?,
            convert: ToMotion::new(InputKind::Displacement, fs_hz),
            raw: Vec::new(),
        })
    }

    /// Makes the next `n` samples and appends every complete one to `out`
    /// (all but the last three; [`Self::finish`] emits them).
    pub fn fill(&mut self, n: usize, out: &mut MotionBlock) {
        self.raw.clear();
        self.generator.fill(n, &mut self.raw);
        self.convert.process(&self.raw, out);
    }

    /// Emits the last samples.
    pub fn finish(&mut self, out: &mut MotionBlock) {
        self.convert.finish(out);
    }
}
