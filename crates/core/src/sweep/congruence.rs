//! A draw that multiplies every entry of the system's blocks by a power of
//! one ratio: a person's stature λ under similitude (lengths × λ, inertias
//! and rotational springs × λ², …) makes the blocks λ^E ⊙ X, with E an
//! integer per entry (a coordinate–coordinate entry of two rotations λ², of
//! a rotation and a translation λ, an output's gain on a rotation λ …). The
//! lengths enter M and K as squares and products, so such a draw is not
//! affine, but it is this congruence, which the sweep's fast path applies
//! after the affine parts of the other draws.
//!
//! The exponents are measured, not derived from units: the blocks at
//! ratio 1 and at [`PROBE`] give each entry's exponent, which must be an
//! integer in [−4, 4]; the sweep's checks then compare the prediction with
//! full assembly.

/// The ratio the exponents are measured at.
pub(crate) const PROBE: f64 = 1.25;

/// Entries smaller than this share of their block's largest are zero.
const ZERO: f64 = 1e-13;

/// Largest |exponent| accepted.
const MAX_EXPONENT: i32 = 4;

/// A draw whose ratio scales each entry by a power.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Congruence {
    /// The draw.
    pub draw: usize,
    /// A [`super::Vary`] of the draw (its index) and its power: the ratio
    /// is its factor to 1 / power.
    pub vary: usize,
    /// That power.
    pub power: i32,
    /// Per entry of [`super::affine::flatten`]'s layout, the exponent.
    pub exponents: Vec<i8>,
}

impl Congruence {
    /// The exponents of `xp` (the blocks at ratio [`PROBE`]) against `x1`
    /// (at ratio 1), block by block (`ranges`); `None` where an entry is
    /// not a power of the ratio times its value at 1.
    pub fn exponents(x1: &[f64], xp: &[f64], ranges: &[(usize, usize)]) -> Option<Vec<i8>> {
        if x1.len() != xp.len() {
            return None;
        }
        let mut e = vec![0i8; x1.len()];
        let ln = PROBE.ln();
        for &(at, len) in ranges {
            let (a, b) = (&x1[at..at + len], &xp[at..at + len]);
            let scale = a.iter().chain(b).fold(0.0f64, |s, v| s.max(v.abs()));
            for (k, (&u, &v)) in a.iter().zip(b).enumerate() {
                if u.abs() <= ZERO * scale && v.abs() <= ZERO * scale * PROBE.powi(MAX_EXPONENT) {
                    continue;
                }
                let r = v / u;
                if !(r.is_finite() && r > 0.0) {
                    return None;
                }
                let x = r.ln() / ln;
                let n = x.round();
                if (x - n).abs() > 1e-6 || n.abs() > f64::from(MAX_EXPONENT) {
                    return None;
                }
                e[at + k] = n as i8;
            }
        }
        Some(e)
    }

    /// The ratio at `factors` (one per Vary).
    pub fn ratio(&self, factors: &[f64]) -> f64 {
        let f = factors.get(self.vary).copied().unwrap_or(f64::NAN);
        if self.power == 1 {
            f
        } else {
            f.powf(1.0 / f64::from(self.power))
        }
    }

    /// `x` ⊙ ratio^E.
    pub fn apply(&self, ratio: f64, x: &mut [f64]) {
        let table: [f64; 9] = std::array::from_fn(|k| ratio.powi(k as i32 - MAX_EXPONENT));
        for (v, &e) in x.iter_mut().zip(&self.exponents) {
            if e != 0 {
                *v *= table[(i32::from(e) + MAX_EXPONENT) as usize];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents_are_measured_and_refused_when_not_powers() {
        let x1 = [2.0, 3.0, 0.0, 5.0];
        let xp = [2.0, 3.0 * PROBE * PROBE, 0.0, 5.0 / PROBE];
        let e = Congruence::exponents(&x1, &xp, &[(0, 2), (2, 2)]).unwrap();
        assert_eq!(e, vec![0, 2, 0, -1]);
        let c = Congruence {
            draw: 0,
            vary: 0,
            power: 2,
            exponents: e,
        };
        // Factor 4 at power 2: ratio 2.
        assert_eq!(c.ratio(&[4.0]), 2.0);
        let mut x = x1;
        c.apply(2.0, &mut x);
        assert_eq!(x, [2.0, 12.0, 0.0, 2.5]);
        // 3 + 1·λ is no power of λ.
        assert!(Congruence::exponents(&[4.0], &[3.0 + PROBE], &[(0, 1)]).is_none());
        // A zero entry that appears.
        assert!(Congruence::exponents(&[1.0, 0.0], &[1.0, 0.5], &[(0, 2)]).is_none());
    }
}
