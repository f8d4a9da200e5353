//! Doubles operated on together: one AVX-512 register (eight), one AVX2
//! register (four), or a plain array (eight). The batched solver of [`super::batch`] is
//! written once against [`Lanes`]; written with plain arrays instead, the
//! compiler vectorised some of its loops across the matrix index (with
//! gathers and scatters) rather than across the frequencies. (Sixteen
//! lanes, two AVX-512 registers, measured 2.5× slower: the compiler then
//! keeps the pairs in memory.)

/// f64 lanes.
pub(crate) trait Lanes: Copy {
    /// Number of lanes.
    const WIDTH: usize;
    fn splat(x: f64) -> Self;
    /// From `a[..WIDTH]`.
    fn load(a: &[f64]) -> Self;
    /// Into `a[..WIDTH]`.
    fn store(self, a: &mut [f64]);
    fn add(self, b: Self) -> Self;
    fn sub(self, b: Self) -> Self;
    fn mul(self, b: Self) -> Self;
    /// self·b + c, fused where the target has FMA.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// 1 / self.
    fn recip(self) -> Self;
    /// Lane-wise maximum (either operand when a lane holds a NaN: the
    /// solver checks NaN apart).
    fn max(self, b: Self) -> Self;
    fn neg(self) -> Self {
        Self::splat(0.0).sub(self)
    }
}

/// The portable lanes.
#[derive(Clone, Copy)]
pub(crate) struct Plain([f64; 8]);

/// Lane by lane, as a loop (no closure).
macro_rules! each {
    ($a:expr, $b:expr, |$x:ident, $y:ident| $e:expr) => {{
        let mut out = $a.0;
        for l in 0..8 {
            let ($x, $y) = ($a.0[l], $b.0[l]);
            out[l] = $e;
        }
        Plain(out)
    }};
}

impl Lanes for Plain {
    const WIDTH: usize = 8;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Plain([x; 8])
    }
    #[inline(always)]
    fn load(a: &[f64]) -> Self {
        let mut out = [0.0; 8];
        out.copy_from_slice(&a[..8]);
        Plain(out)
    }
    #[inline(always)]
    fn store(self, a: &mut [f64]) {
        a[..8].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        each!(self, b, |x, y| x + y)
    }
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        each!(self, b, |x, y| x - y)
    }
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        each!(self, b, |x, y| x * y)
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // Unfused: without FMA in the target, mul_add is a library call.
        self.mul(b).add(c)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        each!(self, self, |x, _y| 1.0 / x)
    }
    #[inline(always)]
    fn max(self, b: Self) -> Self {
        each!(self, b, |x, y| if y > x { y } else { x })
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use super::Lanes;

    /// A struct holding one register of one width, with that width's
    /// intrinsics. One register, not an array of them: as a one-element
    /// array the compiler kept it in memory more often (40 % slower), and as
    /// two AVX2 registers in an array, three times slower.
    macro_rules! register {
        ($(#[$doc:meta])* $name:ident, $reg:ty, $width:literal, $set1:ident, $loadu:ident,
         $storeu:ident, $add:ident, $sub:ident, $mul:ident, $fmadd:ident, $div:ident,
         $max:ident) => {
            $(#[$doc])*
            #[derive(Clone, Copy)]
            pub(crate) struct $name($reg);

            // SAFETY (every method): values of this type are made and used
            // only in code that runs after the processor was found to have
            // the features (the solver's dispatch checks); loads and stores
            // stay within a[..WIDTH], which the asserts hold.
            impl Lanes for $name {
                const WIDTH: usize = $width;
                #[inline(always)]
                fn splat(x: f64) -> Self {
                    $name(unsafe { $set1(x) })
                }
                #[inline(always)]
                fn load(a: &[f64]) -> Self {
                    assert!(a.len() >= $width);
                    $name(unsafe { $loadu(a.as_ptr()) })
                }
                #[inline(always)]
                fn store(self, a: &mut [f64]) {
                    assert!(a.len() >= $width);
                    unsafe { $storeu(a.as_mut_ptr(), self.0) }
                }
                #[inline(always)]
                fn add(self, b: Self) -> Self {
                    $name(unsafe { $add(self.0, b.0) })
                }
                #[inline(always)]
                fn sub(self, b: Self) -> Self {
                    $name(unsafe { $sub(self.0, b.0) })
                }
                #[inline(always)]
                fn mul(self, b: Self) -> Self {
                    $name(unsafe { $mul(self.0, b.0) })
                }
                #[inline(always)]
                fn mul_add(self, b: Self, c: Self) -> Self {
                    $name(unsafe { $fmadd(self.0, b.0, c.0) })
                }
                #[inline(always)]
                fn recip(self) -> Self {
                    $name(unsafe { $div($set1(1.0), self.0) })
                }
                #[inline(always)]
                fn max(self, b: Self) -> Self {
                    $name(unsafe { $max(self.0, b.0) })
                }
            }
        };
    }

    register!(
        /// One AVX-512 register: eight lanes (AVX-512F and FMA).
        Avx512, __m512d, 8, _mm512_set1_pd, _mm512_loadu_pd, _mm512_storeu_pd,
        _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd, _mm512_fmadd_pd, _mm512_div_pd,
        _mm512_max_pd
    );
    register!(
        /// One AVX2 register: four lanes (AVX2 and FMA).
        Avx2, __m256d, 4, _mm256_set1_pd, _mm256_loadu_pd, _mm256_storeu_pd,
        _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_fmadd_pd, _mm256_div_pd,
        _mm256_max_pd
    );
}
