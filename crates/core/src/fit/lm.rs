//! Bounded nonlinear least squares: Levenberg–Marquardt with Marquardt's
//! diagonal scaling, Nielsen's update of the damping (H. B. Nielsen,
//! *Damping parameter in Marquardt's method*, IMM DTU report 1999-05), and
//! box bounds by an active set (a variable on a bound that the gradient
//! pushes outwards is held there for the step) and projecting each step
//! onto the box.
//!
//! Written here because no well-kept pure-Rust crate in this project's
//! reach offers a bounded solver (the `levenberg-marquardt` crate has no
//! bounds and pulls in nalgebra); the problems are small (tens of
//! parameters, hundreds of residuals), so the normal equations are solved
//! densely by LU (`bodyvib-linalg`).

use faer::Mat;

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Iterations (accepted or rejected steps) at most.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this
    /// fraction of it.
    pub cost_tolerance: f64,
    /// Stop when a step moves every variable by less than this (absolute,
    /// in the variables' own scale).
    pub step_tolerance: f64,
    /// Stop when the projected gradient is below this (∞-norm).
    pub gradient_tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_iterations: 500,
            cost_tolerance: 1e-14,
            step_tolerance: 1e-12,
            gradient_tolerance: 1e-12,
        }
    }
}

/// Where the solver stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The variables.
    pub x: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// Their Jacobian there (residuals × variables).
    pub jacobian: Mat<f64>,
    /// ½ Σ rᵢ².
    pub cost: f64,
    /// Steps tried.
    pub iterations: usize,
    /// Evaluations of the residuals.
    pub evaluations: usize,
    /// True when a tolerance was met (not the iteration limit).
    pub converged: bool,
}

/// Residuals and their Jacobian at a point, or why they cannot be had there.
pub type Evaluation<E> = Result<(Vec<f64>, Mat<f64>), E>;

/// A least-squares problem whose Jacobian is asked for only at the points
/// the solver moves to: a trial point that is rejected costs its residuals
/// alone, and the Jacobian may reuse what the residuals computed.
pub trait LeastSquares {
    /// Why a point has no residuals.
    type Error;
    /// r(x); x becomes the point [`LeastSquares::jacobian`] is asked at.
    ///
    /// # Errors
    /// Whatever makes r(x) unavailable; the solver treats it as a step too
    /// long (except at the start).
    fn residuals(&mut self, x: &[f64]) -> Result<Vec<f64>, Self::Error>;
    /// The Jacobian (residuals × variables) at the point of the last
    /// successful [`LeastSquares::residuals`].
    ///
    /// # Errors
    /// As [`LeastSquares::residuals`].
    fn jacobian(&mut self) -> Result<Mat<f64>, Self::Error>;
}

/// A closure giving residuals and Jacobian together, as a [`LeastSquares`].
struct Together<'f, E> {
    eval: &'f mut dyn FnMut(&[f64]) -> Evaluation<E>,
    jacobian: Option<Mat<f64>>,
}

impl<E> LeastSquares for Together<'_, E> {
    type Error = E;
    fn residuals(&mut self, x: &[f64]) -> Result<Vec<f64>, E> {
        let (r, j) = (self.eval)(x)?;
        self.jacobian = Some(j);
        Ok(r)
    }
    fn jacobian(&mut self) -> Result<Mat<f64>, E> {
        // Always there: the solver asks only after a successful `residuals`.
        Ok(self.jacobian.take().unwrap_or_else(|| Mat::zeros(0, 0)))
    }
}

/// Minimises ½‖r(x)‖² over lower ≤ x ≤ upper from `x0` (clamped into the
/// box), `eval` giving the residuals and their Jacobian together: as
/// [`solve`].
///
/// # Errors
/// The error of `eval` at the start, which has nothing to fall back on.
///
/// # Example
/// Rosenbrock's valley as residuals 10(x₂ − x₁²), 1 − x₁: minimum at (1, 1).
/// ```
/// use bodyvib_core::fit::lm::{Options, minimise};
/// use faer::Mat;
/// let mut f = |x: &[f64]| -> Result<(Vec<f64>, Mat<f64>), ()> {
///     let r = vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]];
///     let j = Mat::from_fn(2, 2, |i, k| match (i, k) {
///         (0, 0) => -20.0 * x[0],
///         (0, 1) => 10.0,
///         (1, 0) => -1.0,
///         _ => 0.0,
///     });
///     Ok((r, j))
/// };
/// let out = minimise(&mut f, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0], &Options::default()).unwrap();
/// assert!(out.converged && (out.x[0] - 1.0).abs() < 1e-8 && (out.x[1] - 1.0).abs() < 1e-8);
/// ```
pub fn minimise<E>(
    eval: &mut dyn FnMut(&[f64]) -> Evaluation<E>,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    options: &Options,
) -> Result<Outcome, E> {
    let mut problem = Together {
        eval,
        jacobian: None,
    };
    solve(&mut problem, x0, lower, upper, options)
}

/// Minimises ½‖r(x)‖² over lower ≤ x ≤ upper from `x0` (clamped into the
/// box). A trial point whose residuals fail is treated as a step too long;
/// the Jacobian is asked for at the start and after each step taken.
///
/// # Errors
/// The error of `problem` at the start, which has nothing to fall back on.
///
/// # Example
/// r = (x − 3, 2(y + 1)) in [0, 2] × [0, 5]: the box's nearest point (2, 0).
/// ```
/// use bodyvib_core::fit::lm::{LeastSquares, Options, solve};
/// use faer::Mat;
/// struct Box2;
/// impl LeastSquares for Box2 {
///     type Error = ();
///     fn residuals(&mut self, x: &[f64]) -> Result<Vec<f64>, ()> {
///         Ok(vec![x[0] - 3.0, 2.0 * (x[1] + 1.0)])
///     }
///     fn jacobian(&mut self) -> Result<Mat<f64>, ()> {
///         Ok(Mat::from_fn(2, 2, |i, k| if i == k { [1.0, 2.0][i] } else { 0.0 }))
///     }
/// }
/// let out = solve(&mut Box2, &[1.0, 4.0], &[0.0, 0.0], &[2.0, 5.0], &Options::default())?;
/// assert_eq!(out.x, vec![2.0, 0.0]);
/// # Ok::<(), ()>(())
/// ```
pub fn solve<P: LeastSquares + ?Sized>(
    problem: &mut P,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    options: &Options,
) -> Result<Outcome, P::Error> {
    let clamp = |x: &[f64]| -> Vec<f64> {
        x.iter()
            .zip(lower.iter().zip(upper))
            .map(|(v, (lo, hi))| v.clamp(*lo, *hi))
            .collect()
    };
    let mut x = clamp(x0);
    let mut r = problem.residuals(&x)?;
    let mut j = problem.jacobian()?;
    let mut evaluations = 1;
    let half_norm = |r: &[f64]| 0.5 * r.iter().map(|v| v * v).sum::<f64>();
    let mut cost = half_norm(&r);
    let n = x.len();
    let (mut lambda, mut nu) = (None::<f64>, 2.0);
    let mut converged = false;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        iterations += 1;
        let (jtj, g) = normal(&j, &r);
        // The projected gradient: how far a unit gradient step moves x in the box.
        let projected = (0..n)
            .map(|i| ((x[i] - g[i]).clamp(lower[i], upper[i]) - x[i]).abs())
            .fold(0.0, f64::max);
        if projected <= options.gradient_tolerance || cost == 0.0 {
            converged = true;
            break;
        }
        let diag_max = (0..n)
            .map(|i| jtj[(i, i)])
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let lam = *lambda.get_or_insert(1e-3 * diag_max);
        // A variable on a bound that the gradient pushes outwards stays
        // there for this step (the active set); the others take the
        // damped Gauss–Newton step among themselves.
        let active: Vec<bool> = (0..n)
            .map(|i| (x[i] <= lower[i] && g[i] > 0.0) || (x[i] >= upper[i] && g[i] < 0.0))
            .collect();
        let a = Mat::from_fn(n, n, |p, q| match (active[p], active[q]) {
            (true, _) | (_, true) => f64::from(u8::from(p == q)),
            _ if p == q => jtj[(p, p)] + lam * jtj[(p, p)].max(1e-12 * diag_max),
            _ => jtj[(p, q)],
        });
        let minus_g = Mat::from_fn(n, 1, |i, _| if active[i] { 0.0 } else { -g[i] });
        let Ok(delta) = bodyvib_linalg::solve(a.as_ref(), minus_g.as_ref()) else {
            lambda = Some(lam * nu);
            nu *= 2.0;
            continue;
        };
        let trial = clamp(&(0..n).map(|i| x[i] + delta[(i, 0)]).collect::<Vec<_>>());
        let step: Vec<f64> = (0..n).map(|i| trial[i] - x[i]).collect();
        if step.iter().all(|s| s.abs() <= options.step_tolerance) {
            converged = true;
            break;
        }
        // Reduction the linear model predicts for the projected step.
        let jd: Vec<f64> = (0..r.len())
            .map(|k| (0..n).map(|i| j[(k, i)] * step[i]).sum())
            .collect();
        let predicted = -(0..n).map(|i| g[i] * step[i]).sum::<f64>()
            - 0.5 * jd.iter().map(|v| v * v).sum::<f64>();
        evaluations += 1;
        let accepted = match problem.residuals(&trial) {
            Ok(r_new) => {
                let cost_new = half_norm(&r_new);
                let rho = if predicted > 0.0 {
                    (cost - cost_new) / predicted
                } else {
                    -1.0
                };
                let taken = (rho > 0.0 && cost_new.is_finite())
                    .then(|| problem.jacobian().ok())
                    .flatten();
                if let Some(j_new) = taken {
                    let small = cost - cost_new <= options.cost_tolerance * cost;
                    x = trial;
                    (r, j, cost) = (r_new, j_new, cost_new);
                    lambda = Some(lam * (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3)));
                    nu = 2.0;
                    if small {
                        converged = true;
                        break;
                    }
                    true
                } else {
                    false
                }
            }
            Err(_) => false,
        };
        if !accepted {
            lambda = Some(lam * nu);
            nu *= 2.0;
        }
    }
    Ok(Outcome {
        x,
        residuals: r,
        jacobian: j,
        cost,
        iterations,
        evaluations,
        converged,
    })
}

/// JᵀJ and Jᵀr (faer's products: a fit's Jacobian has hundreds of rows).
fn normal(j: &Mat<f64>, r: &[f64]) -> (Mat<f64>, Vec<f64>) {
    let jtj = j.transpose() * j;
    let r = Mat::from_fn(r.len(), 1, |i, _| r[i]);
    let g = j.transpose() * &r;
    (jtj, (0..j.ncols()).map(|p| g[(p, 0)]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_minimum_outside_the_box_ends_on_its_bound() {
        // r = (x − 3, 2(y + 1)) in [0, 2] × [0, 5]: the box's nearest point (2, 0).
        let mut f = |x: &[f64]| -> Evaluation<()> {
            let j = Mat::from_fn(2, 2, |i, k| if i == k { [1.0, 2.0][i] } else { 0.0 });
            Ok((vec![x[0] - 3.0, 2.0 * (x[1] + 1.0)], j))
        };
        let out = minimise(
            &mut f,
            &[1.0, 4.0],
            &[0.0, 0.0],
            &[2.0, 5.0],
            &Options::default(),
        )
        .unwrap();
        assert!(out.converged);
        assert_eq!(out.x, vec![2.0, 0.0]);
        assert!((out.cost - 0.5 * (1.0 + 4.0)).abs() < 1e-14);
    }

    #[test]
    fn a_failing_trial_is_a_step_too_long() {
        // Defined only for x < 1.5; the minimum of (x − 1)² is inside.
        let mut f = |x: &[f64]| -> Evaluation<&'static str> {
            if x[0] >= 1.5 {
                return Err("outside the domain");
            }
            Ok((vec![x[0] - 1.0], Mat::from_fn(1, 1, |_, _| 1.0)))
        };
        let out = minimise(&mut f, &[-100.0], &[-1e3], &[1e3], &Options::default()).unwrap();
        assert!(
            out.converged && (out.x[0] - 1.0).abs() < 1e-10,
            "{:?}",
            out.x
        );
        // At the start there is nothing to fall back on.
        assert_eq!(
            minimise(&mut f, &[2.0], &[-1e3], &[1e3], &Options::default()).unwrap_err(),
            "outside the domain"
        );
    }
}
