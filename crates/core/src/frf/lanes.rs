//! Doubles operated on together: one AVX-512 register (eight), one AVX2
//! register (four), or a plain array (eight). The batched solver of [`super::batch`] is
//! written once against [`Lanes`]; written with plain arrays instead, the
//! compiler vectorised some of its loops across the matrix index (with
//! gathers and scatters) rather than across the frequencies. (Sixteen
//! lanes, two AVX-512 registers, measured 2.5× slower: the compiler then
//! keeps the pairs in memory.)

/// f64 lanes.
///
/// A value can only be made from a [`Lanes::Token`], and keeps it: for the
/// vector lanes the token is `bodyvib_simd`'s proof that the processor has
/// the instructions the methods use, so safe code cannot make (or use) an
/// AVX lane on a processor without them.
pub(crate) trait Lanes: Copy {
    /// What making a value needs: the proof that the processor has the
    /// instructions of this kind of lanes (`()` for the portable ones).
    type Token: Copy;
    /// Number of lanes.
    const WIDTH: usize;
    /// The token this value was made with.
    fn token(self) -> Self::Token;
    fn splat(t: Self::Token, x: f64) -> Self;
    /// From `a[..WIDTH]`.
    fn load(t: Self::Token, a: &[f64]) -> Self;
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
        Self::splat(self.token(), 0.0).sub(self)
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
    type Token = ();
    const WIDTH: usize = 8;
    #[inline(always)]
    fn token(self) {}
    #[inline(always)]
    fn splat((): (), x: f64) -> Self {
        Plain([x; 8])
    }
    #[inline(always)]
    fn load((): (), a: &[f64]) -> Self {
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

/// A computation written once against [`Lanes`], run by [`widest`] with the
/// widest lanes the processor has.
pub(crate) trait Kernel {
    /// Runs with lanes `L` made with `t`. Each implementation is
    /// `#[inline(always)]` (and so is all it calls), so that it is compiled
    /// into [`widest`]'s functions with their vector features.
    fn run<L: Lanes>(&mut self, t: L::Token);
}

/// Runs `k` with AVX-512 lanes where the processor has them, else AVX2,
/// else the portable ones.
pub(crate) fn widest<K: Kernel>(k: &mut K) {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx512f,fma")]
        fn avx512<K: Kernel>(t: bodyvib_simd::Avx512F, k: &mut K) {
            k.run::<Avx512>(t)
        }
        #[target_feature(enable = "avx2,fma")]
        fn avx2<K: Kernel>(t: bodyvib_simd::Avx2Fma, k: &mut K) {
            k.run::<Avx2>(t)
        }
        if let Some(t) = bodyvib_simd::Avx512F::detect() {
            // SAFETY: `t` proves AVX-512F and FMA, all `avx512` enables.
            unsafe { avx512(t, k) };
            return;
        }
        if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
            // SAFETY: `t` proves AVX2 and FMA, all `avx2` enables.
            unsafe { avx2(t, k) };
            return;
        }
    }
    k.run::<Plain>(())
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use bodyvib_simd::{Avx2Fma, Avx512F};

    use super::Lanes;

    /// A struct holding one register of one width, with that width's
    /// intrinsics, and the token that proves the processor has them (zero
    /// bytes). One register, not an array of them: as a one-element array
    /// the compiler kept it in memory more often (40 % slower), and as two
    /// AVX2 registers in an array, three times slower.
    ///
    /// The fields are private to this module and every constructor takes the
    /// token, so a value of the type is itself the proof: every intrinsic
    /// below is called with a value in hand (`self`, or the token `t` that
    /// makes one). "This width's features" in the `SAFETY:` comments are the
    /// token's: AVX2 and FMA for [`Avx2`] (token `Avx2Fma`), AVX-512F with
    /// AVX2 and FMA for [`Avx512`] (token `Avx512F`), every feature the
    /// width's intrinsics need.
    macro_rules! register {
        ($(#[$doc:meta])* $name:ident, $token:ty, $reg:ty, $width:literal, $set1:ident,
         $loadu:ident, $storeu:ident, $add:ident, $sub:ident, $mul:ident, $fmadd:ident,
         $div:ident, $max:ident) => {
            $(#[$doc])*
            #[derive(Clone, Copy)]
            pub(crate) struct $name($reg, $token);

            impl Lanes for $name {
                type Token = $token;
                const WIDTH: usize = $width;
                #[inline(always)]
                fn token(self) -> $token {
                    self.1
                }
                #[inline(always)]
                fn splat(t: $token, x: f64) -> Self {
                    // SAFETY: `t` proves the processor has this width's
                    // features (the token's own), all the broadcast needs;
                    // it reads no memory.
                    $name(unsafe { $set1(x) }, t)
                }
                #[inline(always)]
                fn load(t: $token, a: &[f64]) -> Self {
                    assert!(a.len() >= $width);
                    // SAFETY: `t` proves the processor has this width's
                    // features; the assert above holds a.len() >= WIDTH, so
                    // the unaligned load of WIDTH doubles from a's start
                    // stays inside `a`.
                    $name(unsafe { $loadu(a.as_ptr()) }, t)
                }
                #[inline(always)]
                fn store(self, a: &mut [f64]) {
                    assert!(a.len() >= $width);
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; the assert above holds a.len() >=
                    // WIDTH, so the unaligned store of WIDTH doubles from a's
                    // start stays inside `a`, which is borrowed mutably.
                    unsafe { $storeu(a.as_mut_ptr(), self.0) }
                }
                #[inline(always)]
                fn add(self, b: Self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; registers only, no memory.
                    $name(unsafe { $add(self.0, b.0) }, self.1)
                }
                #[inline(always)]
                fn sub(self, b: Self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; registers only, no memory.
                    $name(unsafe { $sub(self.0, b.0) }, self.1)
                }
                #[inline(always)]
                fn mul(self, b: Self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; registers only, no memory.
                    $name(unsafe { $mul(self.0, b.0) }, self.1)
                }
                #[inline(always)]
                fn mul_add(self, b: Self, c: Self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features (FMA included); registers only, no memory.
                    $name(unsafe { $fmadd(self.0, b.0, c.0) }, self.1)
                }
                #[inline(always)]
                fn recip(self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; registers only, no memory.
                    $name(unsafe { $div($set1(1.0), self.0) }, self.1)
                }
                #[inline(always)]
                fn max(self, b: Self) -> Self {
                    // SAFETY: the token `self.1` proves the processor has this
                    // width's features; registers only, no memory.
                    $name(unsafe { $max(self.0, b.0) }, self.1)
                }
            }
        };
    }

    register!(
        /// One AVX-512 register: eight lanes (AVX-512F; FMA too, which the
        /// token also proves).
        Avx512, Avx512F, __m512d, 8, _mm512_set1_pd, _mm512_loadu_pd, _mm512_storeu_pd,
        _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd, _mm512_fmadd_pd, _mm512_div_pd,
        _mm512_max_pd
    );
    register!(
        /// One AVX2 register: four lanes (AVX2 and FMA).
        Avx2, Avx2Fma, __m256d, 4, _mm256_set1_pd, _mm256_loadu_pd, _mm256_storeu_pd,
        _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_fmadd_pd, _mm256_div_pd,
        _mm256_max_pd
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eight values of every kind the solver meets (signs, magnitudes, a
    /// negative zero), rotated by `k`.
    fn values(k: usize) -> [f64; 8] {
        let v = [
            1.5,
            -2.25,
            3.0e10,
            -7.0e-9,
            0.1,
            12_345.678,
            -0.0,
            1.0 / 3.0,
        ];
        std::array::from_fn(|i| v[(i + k) % 8])
    }

    /// `WIDTH` lanes at a time across eight values, each operation of `L`
    /// against the portable lanes: the same bits, but for the multiply–add,
    /// which `L` may fuse (then it is `f64::mul_add`'s, within rounding of
    /// the portable unfused one).
    fn agrees_with_portable<L: Lanes>(t: L::Token) {
        let w = L::WIDTH;
        assert!(w <= 8 && 8 % w == 0);
        let (x, y, z) = (values(0), values(3), values(5));
        let (px, py, pz) = (
            Plain::load((), &x),
            Plain::load((), &y),
            Plain::load((), &z),
        );
        let plain = |v: Plain| {
            let mut a = [0.0; 8];
            v.store(&mut a);
            a
        };
        type Op<T> = fn(T, T) -> T;
        let ops: [(&str, Op<Plain>, Op<L>); 6] = [
            ("add", |a, b| a.add(b), |a, b| a.add(b)),
            ("sub", |a, b| a.sub(b), |a, b| a.sub(b)),
            ("mul", |a, b| a.mul(b), |a, b| a.mul(b)),
            ("recip", |a, _| a.recip(), |a, _| a.recip()),
            ("max", |a, b| a.max(b), |a, b| a.max(b)),
            ("neg", |a, _| a.neg(), |a, _| a.neg()),
        ];
        for at in (0..8).step_by(w) {
            let (lx, ly, lz) = (
                L::load(t, &x[at..]),
                L::load(t, &y[at..]),
                L::load(t, &z[at..]),
            );
            let mut got = [0.0; 8];
            let mut lanes = |v: L| {
                v.store(&mut got[..w]);
                got[..w].to_vec()
            };
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&lanes(lx)), bits(&x[at..at + w]), "load/store at {at}");
            assert_eq!(
                bits(&lanes(L::splat(t, -2.5))),
                bits(&[-2.5; 8][..w]),
                "splat"
            );
            for (name, p, l) in ops {
                let want = plain(p(px, py));
                assert_eq!(
                    bits(&lanes(l(lx, ly))),
                    bits(&want[at..at + w]),
                    "{name} at {at}"
                );
            }
            let fused = lanes(lx.mul_add(ly, lz));
            let unfused = plain(px.mul_add(py, pz));
            for (i, &f) in (at..).zip(&fused) {
                let exact = x[i].mul_add(y[i], z[i]);
                let bound = 4.0 * f64::EPSILON * ((x[i] * y[i]).abs() + z[i].abs());
                assert!(
                    f == exact || f == unfused[i],
                    "mul_add at {i}: {f} is neither fused {exact} nor unfused {}",
                    unfused[i]
                );
                assert!((f - unfused[i]).abs() <= bound, "mul_add at {i}");
            }
            // A NaN in either operand of max gives one of the operands.
            let nan = L::splat(t, f64::NAN);
            for (m, x) in lanes(nan.max(lx)).iter().zip(&x[at..]) {
                assert!(
                    m.is_nan() || m.to_bits() == x.to_bits(),
                    "max(NaN, {x}) = {m}"
                );
            }
        }
    }

    /// Every kind of lanes this processor can run against the portable
    /// lanes (the tokens make the vector ones only where they may run).
    #[test]
    fn every_lane_kind_agrees_with_the_portable_lanes() {
        agrees_with_portable::<Plain>(());
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
                agrees_with_portable::<Avx2>(t);
            }
            if let Some(t) = bodyvib_simd::Avx512F::detect() {
                agrees_with_portable::<Avx512>(t);
            }
        }
    }
}
