//! The biquad cascade sixteen samples at a time, as one matrix product.
//!
//! Sample by sample, the cascade is a chain: each section waits for the one
//! before, 20 multiply–adds a sample, about 15 cycles. Over a block of B
//! samples the cascade is linear in its state s (the last two inputs and
//! each section's last two outputs, 10 values) and the block's inputs v:
//!
//! ```text
//! y = P s + L v        (B outputs; L lower triangular, the impulse response)
//! s' = F s + G v       (the state after the block)
//! ```
//!
//! so a block is a 22×26 matrix times a vector: products that vectorise
//! across the rows, with only the ten state terms on the chain from one
//! block to the next (in two interleaved sums). Of s' only the middle
//! sections' histories need rows: the first two entries are the last two
//! inputs and the last two are the last two outputs. The matrix is found by
//! running the cascade itself on unit states and unit inputs, so the two
//! forms compute the same linear map and differ by rounding (tests: 10⁻¹²).

use super::biquad::{Cascade, MAX_SECTIONS, madd};

/// Samples a block.
pub const B: usize = 16;
/// State entries: two inputs, two outputs of each section.
const S: usize = 2 + 2 * MAX_SECTIONS;
/// Rows computed: B outputs, then the middle sections' histories (s'[2..8]).
const ROWS: usize = B + S - 4;
/// Rows padded to whole vectors of four.
const R: usize = ROWS.div_ceil(4) * 4;

/// The cascade's block matrix, column by column: the state's S columns,
/// then the B inputs'.
#[derive(Debug, Clone, PartialEq)]
pub struct Blocked {
    cols: Box<[[f64; R]; S + B]>,
}

/// The state as the ten values the cascade reads, each pair (last, one
/// before) as (last, last − one before): near z = 1 a section's two past
/// values are nearly equal, and in these terms the block's products do not
/// cancel (about five times less rounding than with the plain pairs).
fn to_vec(state: &[[f64; 4]; MAX_SECTIONS]) -> [f64; S] {
    let mut s = [0.0; S];
    s[..2].copy_from_slice(&state[0][..2]);
    for (k, st) in state.iter().enumerate() {
        s[2 + 2 * k..4 + 2 * k].copy_from_slice(&st[2..]);
    }
    for pair in s.chunks_exact_mut(2) {
        pair[1] = pair[0] - pair[1];
    }
    s
}

/// The cascade's state from the ten values of [`to_vec`]: section k's
/// inputs are section k − 1's outputs.
fn from_vec(z: &[f64; S]) -> [[f64; 4]; MAX_SECTIONS] {
    let mut s = *z;
    for pair in s.chunks_exact_mut(2) {
        pair[1] = pair[0] - pair[1];
    }
    std::array::from_fn(|k| [s[2 * k], s[2 * k + 1], s[2 * k + 2], s[2 * k + 3]])
}

impl Blocked {
    /// The block matrix of `cascade`, by running it on unit states and
    /// unit inputs.
    pub fn new(cascade: &Cascade) -> Blocked {
        let mut cols = Box::new([[0.0; R]; S + B]);
        for (c, col) in cols.iter_mut().enumerate() {
            let mut s = [0.0; S];
            let mut v = [0.0; B];
            if c < S {
                s[c] = 1.0;
            } else {
                v[c - S] = 1.0;
            }
            let mut state = from_vec(&s);
            cascade.run::<false>(&mut state, &mut v);
            col[..B].copy_from_slice(&v);
            col[B..ROWS].copy_from_slice(&to_vec(&state)[2..S - 2]);
        }
        Blocked { cols }
    }

    /// Runs `cascade` (the one this was made of) over `io` in place: whole
    /// blocks by the matrix, the rest sample by sample.
    #[inline(always)]
    pub fn run<const FMA: bool>(
        &self,
        cascade: &Cascade,
        state: &mut [[f64; 4]; MAX_SECTIONS],
        io: &mut [f64],
    ) {
        let whole = io.len() / B * B;
        if whole > 0 {
            let mut s = to_vec(state);
            for chunk in io[..whole].chunks_exact_mut(B) {
                self.block::<FMA>(cascade.gain, &mut s, chunk);
            }
            *state = from_vec(&s);
        }
        cascade.run::<FMA>(state, &mut io[whole..]);
    }

    /// One block in place. A plain function (no closure), so that it
    /// inlines where the cascade runs with target features.
    #[inline(always)]
    fn block<const FMA: bool>(&self, gain: f64, s: &mut [f64; S], io: &mut [f64]) {
        let mut v = [0.0; B];
        v.copy_from_slice(io);
        // The inputs' part, off the chain from block to block.
        let mut a = [0.0; R];
        for (col, &x) in self.cols[S..].iter().zip(&v) {
            for r in 0..R {
                a[r] = madd::<FMA>(col[r], x, a[r]);
            }
        }
        // The state's part in two sums, so that the chain is five deep.
        let mut b = [0.0; R];
        let (first, second) = self.cols[..S].split_at(S / 2);
        for ((p, q), (&x, &y)) in first
            .iter()
            .zip(second)
            .zip(s[..S / 2].iter().zip(&s[S / 2..]))
        {
            for r in 0..R {
                a[r] = madd::<FMA>(p[r], x, a[r]);
                b[r] = madd::<FMA>(q[r], y, b[r]);
            }
        }
        for r in 0..ROWS {
            a[r] += b[r];
        }
        io.copy_from_slice(&a[..B]);
        s[0] = gain * v[B - 1];
        s[1] = gain * v[B - 1] - gain * v[B - 2];
        s[2..S - 2].copy_from_slice(&a[B..ROWS]);
        s[S - 2] = a[B - 1];
        s[S - 1] = a[B - 1] - a[B - 2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Weighting;
    use crate::weighting::biquad;
    use crate::weighting::foh::Foh;

    fn cascade(w: Weighting, fs: f64) -> Cascade {
        biquad::design(w, &Foh::new(w, fs).unwrap(), fs).unwrap()
    }

    /// Blocks against the cascade sample by sample and against the
    /// state-space form (a second realisation), over inputs with a large
    /// offset (a DC-coupled record's gravity), in pieces that start and end
    /// mid-block, at rates from twice to two hundred times f2. Far
    /// oversampled, the realisations themselves differ by 10⁻¹⁰ of the
    /// peak; the blocks stay within a few times that.
    #[test]
    fn blocks_are_the_cascade_to_rounding() {
        let x: Vec<f64> = (0..5_003)
            .map(|i| 9.81 + ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let error = |p: &[f64], q: &[f64], scale: f64| {
            p.iter()
                .zip(q)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f64, f64::max)
                / scale
        };
        for w in Weighting::ALL {
            let f2 = w.parameters().f2;
            // Wf at 1 kHz, 1600·f2, is the farthest oversampled of the usual uses.
            let far = if w == Weighting::Wf {
                1000.0
            } else {
                200.0 * f2
            };
            for fs in [2.0 * f2, 10.0 * f2, 200.0 * f2, far] {
                let c = cascade(w, fs);
                let blocked = Blocked::new(&c);
                let mut one = x.clone();
                c.run::<false>(&mut [[0.0; 4]; MAX_SECTIONS], &mut one);
                let scale = one.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let ss = super::super::digital::state_space_output(w, fs, &x);
                let apart = error(&one, &ss, scale);
                for fma in [false, true] {
                    let (mut many, mut state) = (x.clone(), [[0.0; 4]; MAX_SECTIONS]);
                    for piece in [0..7, 7..1007, 1007..5003] {
                        if fma {
                            blocked.run::<true>(&c, &mut state, &mut many[piece]);
                        } else {
                            blocked.run::<false>(&c, &mut state, &mut many[piece]);
                        }
                    }
                    let (e, f) = (error(&many, &one, scale), error(&many, &ss, scale));
                    assert!(
                        e < 1e-9 && f <= 5.0 * apart + 2e-11,
                        "{w} at {fs} Hz: {e:e}, {f:e} ({apart:e})"
                    );
                }
            }
        }
    }

    #[test]
    fn the_state_vector_is_what_the_cascade_reads() {
        let s: [f64; S] = std::array::from_fn(|i| i as f64 + 1.0);
        assert_eq!(to_vec(&from_vec(&s)), s);
        let st = from_vec(&s);
        // Section 1 takes section 0's outputs as its inputs.
        assert_eq!(st[1][..2], st[0][2..]);
    }
}
