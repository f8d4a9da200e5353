//! The serde form of a frequency response (`frf --format json`): each
//! curve as magnitude, phase (degrees, in (−180, 180]) and real and
//! imaginary parts; the units of the force quantities; each
//! transmissibility's peak on the grid with its refined estimate.

use std::collections::BTreeMap;

use faer::c64;
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::{FrequencyResponse, polar_deg};

#[derive(Serialize)]
struct Curve<'a> {
    magnitude: Vec<f64>,
    phase_deg: Vec<f64>,
    re: Vec<f64>,
    im: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    unit: Option<&'a str>,
}

impl<'a> Curve<'a> {
    fn of(values: &[c64], unit: Option<&'a str>) -> Curve<'a> {
        let (magnitude, phase_deg) = values.iter().map(|z| polar_deg(*z)).unzip();
        Curve {
            magnitude,
            phase_deg,
            re: values.iter().map(|z| z.re).collect(),
            im: values.iter().map(|z| z.im).collect(),
            unit,
        }
    }
}

#[derive(Serialize)]
struct Refined {
    frequency_hz: f64,
    magnitude: f64,
}

/// A peak as the grid has it, with the parabola's estimate beside it.
#[derive(Serialize)]
struct GridPeak {
    frequency_hz: f64,
    magnitude: f64,
    refined: Refined,
}

#[derive(Serialize)]
struct Units {
    apparent_mass: &'static str,
    impedance: &'static str,
}

impl Serialize for FrequencyResponse {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let units = self.force_units();
        let transmissibility: BTreeMap<&str, Curve> = self
            .outputs
            .iter()
            .map(|o| (o.name.as_str(), Curve::of(&o.values, Some(&o.unit))))
            .collect();
        let peaks: BTreeMap<String, GridPeak> = self
            .peaks()
            .into_iter()
            .map(|(name, p)| {
                let refined = Refined {
                    frequency_hz: p.frequency_hz,
                    magnitude: p.magnitude,
                };
                let at = GridPeak {
                    frequency_hz: p.grid_frequency_hz,
                    magnitude: p.grid_magnitude,
                    refined,
                };
                (name, at)
            })
            .collect();
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("model", &self.model)?;
        m.serialize_entry("input", &self.input)?;
        m.serialize_entry("frequency_hz", &self.frequency_hz)?;
        m.serialize_entry("apparent_mass", &Curve::of(&self.apparent_mass(), None))?;
        m.serialize_entry("impedance", &Curve::of(&self.impedance(), None))?;
        m.serialize_entry("transmissibility", &transmissibility)?;
        m.serialize_entry(
            "units",
            &Units {
                apparent_mass: units.apparent_mass,
                impedance: units.impedance,
            },
        )?;
        m.serialize_entry("method", &self.method)?;
        m.serialize_entry("peaks", &peaks)?;
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use crate::frf::{Excitation, frequency_response};

    #[test]
    fn magnitude_and_phase_are_those_of_re_and_im() {
        let sys = crate::presets::load("seated7").unwrap().assemble().unwrap();
        let r = frequency_response(&sys, &Excitation::All, &[1.0, 4.0, 9.0]).unwrap();
        let v = serde_json::to_value(&r).unwrap();
        for curve in [&v["apparent_mass"], &v["transmissibility"]["head_vertical"]] {
            for i in 0..3 {
                let (re, im) = (
                    curve["re"][i].as_f64().unwrap(),
                    curve["im"][i].as_f64().unwrap(),
                );
                let m = curve["magnitude"][i].as_f64().unwrap();
                let p = curve["phase_deg"][i].as_f64().unwrap();
                assert!((m - re.hypot(im)).abs() <= 1e-12 * m);
                assert!((p.to_radians().cos() * m - re).abs() <= 1e-9 * m);
            }
        }
        assert_eq!(v["units"]["apparent_mass"], "kg");
        assert!(v["transmissibility"]["head_vertical"]["unit"].is_string());
    }
}
