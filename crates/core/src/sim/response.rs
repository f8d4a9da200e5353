//! A whole time response in memory, with its channels found by what they
//! are: the one-call [`System::simulate`] beside the streaming
//! [`Simulator`] (use that for long records: it runs in constant memory).

use serde::{Deserialize, Serialize};

use super::model::{Channel, ChannelChoice, Quantity};
use super::{SimError, Simulator};
use crate::system::System;

/// Values [`System::simulate`] keeps in memory at most (2 GiB of f64).
pub const MAX_VALUES: u64 = 1 << 28;

/// The channels of a simulation, sample by sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeResponse {
    /// Sampling rate (Hz); sample k is at t = k / fs_hz.
    pub fs_hz: f64,
    /// The channels, in column order.
    pub channels: Vec<Channel>,
    /// One column per channel.
    pub columns: Vec<Vec<f64>>,
    /// True when nothing depends on integrated input motion (see
    /// [`Simulator::drift_free`]).
    pub drift_free: bool,
}

impl TimeResponse {
    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column of `quantity` of the output, coordinate or input `of`.
    ///
    /// # Errors
    /// [`SimError::NoChannel`], listing what there is.
    pub fn get(&self, of: &str, quantity: Quantity) -> Result<&[f64], SimError> {
        self.channels
            .iter()
            .position(|c| c.of == of && c.quantity == quantity)
            .map(|i| self.columns[i].as_slice())
            .ok_or_else(|| SimError::NoChannel {
                name: of.to_string(),
                quantity,
                available: self
                    .channels
                    .iter()
                    .filter(|c| c.quantity == quantity)
                    .map(|c| c.of.clone())
                    .collect(),
            })
    }

    /// Displacement of an output (m or rad).
    ///
    /// # Errors
    /// As [`TimeResponse::get`].
    pub fn displacement(&self, of: &str) -> Result<&[f64], SimError> {
        self.get(of, Quantity::Displacement)
    }

    /// Velocity of an output (m/s or rad/s).
    ///
    /// # Errors
    /// As [`TimeResponse::get`].
    pub fn velocity(&self, of: &str) -> Result<&[f64], SimError> {
        self.get(of, Quantity::Velocity)
    }

    /// Acceleration of an output (m/s² or rad/s²).
    ///
    /// # Errors
    /// As [`TimeResponse::get`].
    pub fn acceleration(&self, of: &str) -> Result<&[f64], SimError> {
        self.get(of, Quantity::Acceleration)
    }

    /// Force of an input on the body (N or N·m).
    ///
    /// # Errors
    /// As [`TimeResponse::get`].
    pub fn force(&self, input: &str) -> Result<&[f64], SimError> {
        self.get(input, Quantity::Force)
    }
}

impl System {
    /// The response to input accelerations given by input name (m/s², or
    /// rad/s²), sampled at `fs_hz`; inputs not named stay still. Every output
    /// and input force is reported, from the consistent start (see
    /// [`super::Start`]).
    ///
    /// # Errors
    /// [`SimError::UnknownInput`] for a name the model does not have (or
    /// one given twice), [`SimError::UnequalLengths`], [`SimError::TooLong`]
    /// above [`MAX_VALUES`], and the set-up's errors ([`Simulator::new`]).
    ///
    /// # Example
    /// ```
    /// let sys = bodyvib_core::presets::load("seated7")?.assemble()?;
    /// let a: Vec<f64> = (0..5000).map(|k| (k as f64 * 0.025).sin()).collect();
    /// let t = sys.simulate(1000.0, &[("seat", &a[..])])?;
    /// assert_eq!(t.acceleration("head_vertical")?.len(), 5000);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn simulate(
        &self,
        fs_hz: f64,
        inputs: &[(&str, &[f64])],
    ) -> Result<TimeResponse, SimError> {
        let mut order: Vec<Option<&[f64]>> = vec![None; self.m()];
        for (name, x) in inputs {
            match self.input_index(name) {
                Some(j) if order[j].is_none() => order[j] = Some(x),
                _ => {
                    return Err(SimError::UnknownInput {
                        name: name.to_string(),
                        available: self.inputs.iter().map(|u| u.name.clone()).collect(),
                    });
                }
            }
        }
        let n = inputs.first().map_or(0, |(_, x)| x.len());
        if let Some((_, x)) = inputs.iter().find(|(_, x)| x.len() != n) {
            return Err(SimError::UnequalLengths {
                first: n,
                other: x.len(),
            });
        }
        let mut sim = Simulator::new(self, fs_hz, ChannelChoice::default())?;
        let p = sim.channels().len();
        if (n as u64).saturating_mul(p as u64) > MAX_VALUES {
            return Err(SimError::TooLong {
                values: (n as u64).saturating_mul(p as u64),
                limit: MAX_VALUES,
            });
        }
        let zeros = vec![0.0; n];
        let blocks: Vec<&[f64]> = order.iter().map(|x| x.unwrap_or(&zeros)).collect();
        let mut rows = Vec::with_capacity(n * p);
        sim.process(&blocks, &mut rows)?;
        sim.finish(&mut rows);
        let columns = (0..p)
            .map(|c| rows.iter().skip(c).step_by(p).copied().collect())
            .collect();
        Ok(TimeResponse {
            fs_hz,
            channels: sim.channels().to_vec(),
            columns,
            drift_free: sim.drift_free(),
        })
    }
}
