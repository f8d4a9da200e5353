//! The residuals of a fit in u = ln x and their Jacobian, as the
//! [`LeastSquares`] problem the solver works on: the residuals from the
//! response at a trial point, the Jacobian from the same response's
//! derivatives once the step is taken.

use faer::{Mat, c64};

use super::lm::LeastSquares;
use super::problem::{FitError, Problem};
use super::sensitivity::Response;

/// The residuals of a [`Problem`] in u = ln x, and their Jacobian from the
/// response kept at the last point.
pub(super) struct Objective<'p, 'a> {
    problem: &'p Problem<'a>,
    at: Option<(Vec<f64>, Response<'p>)>,
}

impl<'p, 'a> Objective<'p, 'a> {
    pub(super) fn new(problem: &'p Problem<'a>) -> Objective<'p, 'a> {
        Objective { problem, at: None }
    }

    /// Calls `each(c, k, i, output)` for every point k of every curve c,
    /// i its frequency's place among all the frequencies, `output` the
    /// curve's (`None` for the apparent mass).
    fn points(&self, mut each: impl FnMut(usize, usize, usize, Option<usize>)) {
        let p = self.problem;
        for (c, (place, out)) in p.place.iter().zip(&p.output_index).enumerate() {
            for (k, &i) in place.iter().enumerate() {
                each(c, k, i, *out);
            }
        }
    }
}

/// The apparent mass F/(−ω² · input displacement) from the force.
fn per_acceleration(force: c64, f_hz: f64) -> c64 {
    force / -(2.0 * std::f64::consts::PI * f_hz).powi(2)
}

impl LeastSquares for Objective<'_, '_> {
    type Error = FitError;

    fn residuals(&mut self, u: &[f64]) -> Result<Vec<f64>, FitError> {
        let p = self.problem;
        let x: Vec<f64> = u.iter().map(|v| v.exp()).collect();
        let response = p.plan.response(p.model, &x, &p.all)?;
        let mut r = Vec::with_capacity(p.points);
        self.points(|c, k, i, out| {
            let h = match out {
                None => per_acceleration(response.force()[i], p.all[i]),
                Some(o) => response.outputs()[o][i],
            };
            let curve = &p.curves[c];
            let (w, m) = (curve.weight[k], curve.magnitude[k]);
            if curve.phase_deg.is_some() {
                let z = (h - p.measured[c][k]) * (w / m);
                r.extend([z.re, z.im]);
            } else {
                r.push((h.norm() / m).ln() * w);
            }
        });
        self.at = Some((x, response));
        Ok(r)
    }

    fn jacobian(&mut self) -> Result<Mat<f64>, FitError> {
        let p = self.problem;
        let Some((x, response)) = &self.at else {
            return Ok(Mat::zeros(0, p.free.len()));
        };
        let s = response.sensitivity();
        let np = x.len();
        let mut j = Mat::<f64>::zeros(p.points, np);
        let mut row = 0;
        // The derivatives in u, ∂H/∂uᵢ = xᵢ ∂H/∂xᵢ.
        let mut dh: Vec<c64> = Vec::with_capacity(np);
        self.points(|c, k, i, out| {
            dh.clear();
            let h = match out {
                None => {
                    let f = p.all[i];
                    dh.extend((0..np).map(|q| per_acceleration(s.d_force[q][i], f) * x[q]));
                    per_acceleration(s.force[i], f)
                }
                Some(o) => {
                    dh.extend((0..np).map(|q| s.d_outputs[q][o][i] * x[q]));
                    s.outputs[o][i]
                }
            };
            let curve = &p.curves[c];
            let (w, m) = (curve.weight[k], curve.magnitude[k]);
            if curve.phase_deg.is_some() {
                for (q, d) in dh.iter().enumerate() {
                    (j[(row, q)], j[(row + 1, q)]) = (d.re * (w / m), d.im * (w / m));
                }
                row += 2;
            } else {
                let scale = w / h.norm_sqr();
                for (q, d) in dh.iter().enumerate() {
                    j[(row, q)] = (h.conj() * d).re * scale;
                }
                row += 1;
            }
        });
        Ok(j)
    }
}
