#![deny(missing_docs)]
/*!
Which vector instructions this processor has, detected once, as values
that prove it.

A kernel compiled with `#[target_feature(enable = …)]` may only run on a
processor that has those features. Each such kernel in bodyvib takes one
of the zero-sized tokens below as an argument, and a token can only be
had from its `detect()`, which returns `None` unless the processor has
every feature the token names. So a call that compiles is a call that is
sound, and the `SAFETY:` comment at each `unsafe` call names the token
that proves it.

The environment variable `BODYVIB_SIMD` narrows what `detect()` grants,
for testing the other paths on any machine and for comparing them:
`portable` (no vector kernels), `avx2` (AVX2 and FMA at most); anything
else, or unset, grants what the processor has. It is read once, at the
first detection.

# Example
```
if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
    // A kernel taking `t` may use AVX2 and FMA.
    let _ = t;
}
println!("vector path: {}", bodyvib_simd::level());
```
*/

use std::sync::OnceLock;

/// What the processor has, and what `BODYVIB_SIMD` allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Granted {
    avx2_fma: bool,
    avx512f: bool,
    avx512vl: bool,
}

fn granted() -> Granted {
    static GRANTED: OnceLock<Granted> = OnceLock::new();
    *GRANTED.get_or_init(|| {
        let cap = std::env::var("BODYVIB_SIMD").unwrap_or_default();
        let have = detected();
        match cap.trim().to_ascii_lowercase().as_str() {
            "portable" | "none" | "scalar" => Granted {
                avx2_fma: false,
                avx512f: false,
                avx512vl: false,
            },
            "avx2" => Granted {
                avx512f: false,
                avx512vl: false,
                ..have
            },
            _ => have,
        }
    })
}

#[cfg(target_arch = "x86_64")]
fn detected() -> Granted {
    let f = |name| match name {
        "avx2" => std::arch::is_x86_feature_detected!("avx2"),
        "fma" => std::arch::is_x86_feature_detected!("fma"),
        "avx512f" => std::arch::is_x86_feature_detected!("avx512f"),
        "avx512vl" => std::arch::is_x86_feature_detected!("avx512vl"),
        _ => false,
    };
    let avx2_fma = f("avx2") && f("fma");
    let avx512f = avx2_fma && f("avx512f");
    Granted {
        avx2_fma,
        avx512f,
        avx512vl: avx512f && f("avx512vl"),
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detected() -> Granted {
    Granted {
        avx2_fma: false,
        avx512f: false,
        avx512vl: false,
    }
}

/// Proof that the processor has AVX2 and FMA.
#[derive(Debug, Clone, Copy)]
pub struct Avx2Fma(());

/// Proof that the processor has AVX-512F, AVX2 and FMA.
#[derive(Debug, Clone, Copy)]
pub struct Avx512F(());

/// Proof that the processor has AVX-512F, AVX-512VL, AVX2 and FMA.
#[derive(Debug, Clone, Copy)]
pub struct Avx512Vl(());

impl Avx2Fma {
    /// The proof, when the processor has AVX2 and FMA (and
    /// `BODYVIB_SIMD` allows them).
    pub fn detect() -> Option<Avx2Fma> {
        granted().avx2_fma.then_some(Avx2Fma(()))
    }
}

impl Avx512F {
    /// The proof, when the processor has AVX-512F, AVX2 and FMA (and
    /// `BODYVIB_SIMD` allows them).
    pub fn detect() -> Option<Avx512F> {
        granted().avx512f.then_some(Avx512F(()))
    }

    /// AVX-512F processors here have AVX2 and FMA too (checked by `detect`).
    pub fn avx2(self) -> Avx2Fma {
        Avx2Fma(())
    }
}

impl Avx512Vl {
    /// The proof, when the processor has AVX-512F, AVX-512VL, AVX2 and FMA
    /// (and `BODYVIB_SIMD` allows them).
    pub fn detect() -> Option<Avx512Vl> {
        granted().avx512vl.then_some(Avx512Vl(()))
    }

    /// The weaker proof it implies.
    pub fn avx512f(self) -> Avx512F {
        Avx512F(())
    }
}

/// The widest path granted: `avx512`, `avx2` or `portable`.
pub fn level() -> &'static str {
    let g = granted();
    if g.avx512f {
        "avx512"
    } else if g.avx2_fma {
        "avx2"
    } else {
        "portable"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tokens nest: a wider proof is granted only with the narrower.
    #[test]
    fn proofs_nest() {
        if Avx512Vl::detect().is_some() {
            assert!(Avx512F::detect().is_some());
        }
        if Avx512F::detect().is_some() {
            assert!(Avx2Fma::detect().is_some());
        }
        let l = level();
        assert!(["avx512", "avx2", "portable"].contains(&l));
        if std::env::var("BODYVIB_SIMD").as_deref() == Ok("portable") {
            assert_eq!(l, "portable");
            assert!(Avx2Fma::detect().is_none());
        }
    }
}
