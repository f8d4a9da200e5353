//! How a WAV file's samples are laid out, and their decoding: a block of
//! bytes at a time, not hound's per-sample iterator.

/// How samples are laid out in the file's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Layout {
    F32,
    I16,
    I24,
    I32,
}

impl Layout {
    pub(super) fn bytes(self) -> usize {
        match self {
            Layout::I16 => 2,
            Layout::I24 => 3,
            Layout::F32 | Layout::I32 => 4,
        }
    }

    /// The samples of `bytes` (a whole number of samples), as f64.
    pub(super) fn decode(self, bytes: &[u8], out: &mut Vec<f64>) {
        out.clear();
        self.decode_scaled(bytes, 1.0, out);
    }

    /// The samples of `bytes` times `scale`, appended to `out`: one pass
    /// for a single channel.
    pub(super) fn decode_scaled(self, bytes: &[u8], scale: f64, out: &mut Vec<f64>) {
        match self {
            Layout::F32 => out.extend(
                bytes
                    .chunks_exact(4)
                    .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])) * scale),
            ),
            Layout::I16 => out.extend(
                bytes
                    .chunks_exact(2)
                    .map(|b| f64::from(i16::from_le_bytes([b[0], b[1]])) * scale),
            ),
            // Sign-extended from the top byte.
            Layout::I24 => out.extend(
                bytes
                    .chunks_exact(3)
                    .map(|b| f64::from(i32::from_le_bytes([0, b[0], b[1], b[2]]) >> 8) * scale),
            ),
            Layout::I32 => out.extend(
                bytes
                    .chunks_exact(4)
                    .map(|b| f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])) * scale),
            ),
        }
    }
}

/// True when every value is finite: the values that are not are counted
/// in eight lanes (it vectorises, unlike a search that stops at the first).
pub(super) fn all_finite(x: &[f64]) -> bool {
    let mut lanes = [0u64; 8];
    let mut chunks = x.chunks_exact(8);
    for c in &mut chunks {
        for l in 0..8 {
            lanes[l] += u64::from(!c[l].is_finite());
        }
    }
    lanes.iter().sum::<u64>() == 0 && chunks.remainder().iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_values_are_told_from_nan_and_infinities() {
        let mut x = vec![1.0e300; 21];
        assert!(all_finite(&x) && all_finite(&[]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in [0, 7, 8, 20] {
                let keep = x[at];
                x[at] = bad;
                assert!(!all_finite(&x), "{bad} at {at}");
                x[at] = keep;
            }
        }
    }
}
