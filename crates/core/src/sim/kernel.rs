//! The state recursion x_{k+1} = Φ x_k + G_prev a_k + G_next a_{k+1} over one
//! chunk of equalised input samples, each new state stored as a column of
//! the chunk buffer (the output rows are one matrix product per chunk, off
//! the recursion's critical path).
//!
//! The recursion is latency-bound: each sample waits for the last. In the
//! modal basis (split storage, see [`super::split_layout`]) each slot costs
//! two dependent multiply–adds, the input terms being computed off the
//! chain; for the common sizes the state is kept in registers by a kernel
//! compiled for that size.

/// The update's coefficients, as stored by the simulator.
pub(super) struct Update<'a> {
    /// Dense Φ by columns (size×size), empty in the modal basis.
    pub phi: &'a [f64],
    /// [G_prev | G_next] by columns (size × 2m).
    pub g: &'a [f64],
    /// Modal split storage: own and partner coefficient of each slot.
    pub pa: &'a [f64],
    pub pb: &'a [f64],
    /// Storage slots (a multiple of four) and inputs.
    pub size: usize,
    pub m: usize,
    pub modal: bool,
}

/// Advances `state` over the `n` samples of `abuf` (m values each), writing
/// each new state into column i of `zbuf`; `a_prev` is the input before the
/// first sample and is left at the last.
pub(super) fn advance(
    u: &Update,
    a_prev: &mut [f64],
    abuf: &[f64],
    n: usize,
    state: &mut [f64],
    zbuf: &mut [f64],
) {
    if n == 0 {
        return;
    }
    // Compiled for AVX2 and FMA when the processor has them, and with
    // AVX-512VL's 32 vector registers, which hold the coefficients too.
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
        fn wider(
            _: bodyvib_simd::Avx512Vl,
            u: &Update,
            a_prev: &[f64],
            abuf: &[f64],
            n: usize,
            x: &[f64],
            z: &mut [f64],
        ) {
            body::<true>(u, a_prev, abuf, n, x, z)
        }
        if let Some(t) = bodyvib_simd::Avx512Vl::detect() {
            // SAFETY: `t` proves AVX-512F, AVX-512VL, AVX2 and FMA, all
            // `wider` enables.
            unsafe { wider(t, u, a_prev, abuf, n, state, zbuf) };
            finish(u, a_prev, abuf, n, state, zbuf);
            return;
        }
        #[target_feature(enable = "avx2,fma")]
        fn wide(
            _: bodyvib_simd::Avx2Fma,
            u: &Update,
            a_prev: &[f64],
            abuf: &[f64],
            n: usize,
            x: &[f64],
            z: &mut [f64],
        ) {
            body::<true>(u, a_prev, abuf, n, x, z)
        }
        if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
            // SAFETY: `t` proves AVX2 and FMA, all `wide` enables.
            unsafe { wide(t, u, a_prev, abuf, n, state, zbuf) };
            finish(u, a_prev, abuf, n, state, zbuf);
            return;
        }
    }
    body::<false>(u, a_prev, abuf, n, state, zbuf);
    finish(u, a_prev, abuf, n, state, zbuf);
}

fn finish(u: &Update, a_prev: &mut [f64], abuf: &[f64], n: usize, state: &mut [f64], z: &[f64]) {
    let (s, m) = (u.size, u.m);
    state.copy_from_slice(&z[(n - 1) * s..n * s]);
    a_prev.copy_from_slice(&abuf[(n - 1) * m..n * m]);
}

#[inline(always)]
fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

#[inline(always)]
fn body<const FMA: bool>(
    u: &Update,
    a_prev: &[f64],
    abuf: &[f64],
    n: usize,
    x: &[f64],
    z: &mut [f64],
) {
    if !u.modal {
        return dense::<FMA>(u, a_prev, abuf, n, x, z);
    }
    match u.size {
        4 => modal_fixed::<4, FMA>(u, a_prev, abuf, n, x, z),
        8 => modal_fixed::<8, FMA>(u, a_prev, abuf, n, x, z),
        12 => modal_fixed::<12, FMA>(u, a_prev, abuf, n, x, z),
        16 => modal_fixed::<16, FMA>(u, a_prev, abuf, n, x, z),
        20 => modal_fixed::<20, FMA>(u, a_prev, abuf, n, x, z),
        24 => modal_fixed::<24, FMA>(u, a_prev, abuf, n, x, z),
        28 => modal_fixed::<28, FMA>(u, a_prev, abuf, n, x, z),
        32 => modal_fixed::<32, FMA>(u, a_prev, abuf, n, x, z),
        _ => modal_any::<FMA>(u, a_prev, abuf, n, x, z),
    }
}

/// Input of sample i's predecessor and of sample i.
#[inline(always)]
fn inputs<'a>(a_prev: &'a [f64], abuf: &'a [f64], i: usize, m: usize) -> (&'a [f64], &'a [f64]) {
    let prev = if i == 0 {
        a_prev
    } else {
        &abuf[(i - 1) * m..i * m]
    };
    (prev, &abuf[i * m..(i + 1) * m])
}

/// y = Σ_c G_prev,c a_prev,c + G_next,c a_c.
#[inline(always)]
fn input_terms<const FMA: bool>(g: &[f64], size: usize, prev: &[f64], next: &[f64], y: &mut [f64]) {
    let (g_prev, g_next) = g.split_at(prev.len() * size);
    for (c, (&up, &un)) in prev.iter().zip(next).enumerate() {
        let cols = g_prev[c * size..(c + 1) * size]
            .iter()
            .zip(&g_next[c * size..(c + 1) * size]);
        if c == 0 {
            for (yi, (&gp, &gn)) in y.iter_mut().zip(cols) {
                *yi = madd::<FMA>(gp, up, gn * un);
            }
        } else {
            for (yi, (&gp, &gn)) in y.iter_mut().zip(cols) {
                *yi = madd::<FMA>(gp, up, madd::<FMA>(gn, un, *yi));
            }
        }
    }
}

/// The modal update for a size known at compile time: the state stays in
/// registers from one sample to the next.
#[inline(always)]
fn modal_fixed<const S: usize, const FMA: bool>(
    u: &Update,
    a_prev: &[f64],
    abuf: &[f64],
    n: usize,
    x0: &[f64],
    z: &mut [f64],
) {
    let (Ok(pa), Ok(pb), Ok(mut x)) = (
        <[f64; S]>::try_from(u.pa),
        <[f64; S]>::try_from(u.pb),
        <[f64; S]>::try_from(x0),
    ) else {
        return modal_any::<FMA>(u, a_prev, abuf, n, x0, z);
    };
    let h = S / 2;
    for (i, zi) in z.chunks_exact_mut(S).take(n).enumerate() {
        let (prev, next) = inputs(a_prev, abuf, i, u.m);
        let mut y = [0.0; S];
        input_terms::<FMA>(u.g, S, prev, next, &mut y);
        for r in 0..h {
            let (xa, xb) = (x[r], x[r + h]);
            y[r] = madd::<FMA>(pa[r], xa, madd::<FMA>(pb[r], xb, y[r]));
            y[r + h] = madd::<FMA>(pa[r + h], xb, madd::<FMA>(pb[r + h], xa, y[r + h]));
        }
        x = y;
        zi.copy_from_slice(&x);
    }
}

/// The modal update for any size, state in the chunk buffer.
#[inline(always)]
fn modal_any<const FMA: bool>(
    u: &Update,
    a_prev: &[f64],
    abuf: &[f64],
    n: usize,
    x0: &[f64],
    z: &mut [f64],
) {
    let (s, h) = (u.size, u.size / 2);
    let (pa0, pa1) = u.pa.split_at(h);
    let (pb0, pb1) = u.pb.split_at(h);
    for i in 0..n {
        let (prev, next) = inputs(a_prev, abuf, i, u.m);
        let (done, rest) = z.split_at_mut(i * s);
        let x = if i == 0 { x0 } else { &done[(i - 1) * s..] };
        let y = &mut rest[..s];
        input_terms::<FMA>(u.g, s, prev, next, y);
        let (x0, x1) = x[..s].split_at(h);
        let (y0, y1) = y.split_at_mut(h);
        half::<FMA>(y0, x0, x1, pa0, pb0);
        half::<FMA>(y1, x1, x0, pa1, pb1);
    }
}

/// y ← pa ∘ own + pb ∘ other + y. (A function, not a closure: a closure
/// is compiled without the caller's target features, and its `mul_add`
/// would become a library call.)
#[inline(always)]
fn half<const FMA: bool>(y: &mut [f64], own: &[f64], other: &[f64], pa: &[f64], pb: &[f64]) {
    for ((((yi, &xo), &xp), &a), &b) in y.iter_mut().zip(own).zip(other).zip(pa).zip(pb) {
        *yi = madd::<FMA>(a, xo, madd::<FMA>(b, xp, *yi));
    }
}

/// The dense update, four rows at a time in registers.
#[inline(always)]
fn dense<const FMA: bool>(
    u: &Update,
    a_prev: &[f64],
    abuf: &[f64],
    n: usize,
    x0: &[f64],
    z: &mut [f64],
) {
    let (rows, m) = (u.size, u.m);
    let mut uvals = vec![0.0; 2 * m];
    for i in 0..n {
        let (prev, next) = inputs(a_prev, abuf, i, m);
        uvals[..m].copy_from_slice(prev);
        uvals[m..].copy_from_slice(next);
        let (done, rest) = z.split_at_mut(i * rows);
        let x = if i == 0 {
            x0
        } else {
            &done[(i - 1) * rows..i * rows]
        };
        let y = &mut rest[..rows];
        for b in 0..rows / 4 {
            // Two interleaved sums over the columns halve the chain of
            // dependent adds.
            let mut acc = [0.0f64; 4];
            let mut acc2 = [0.0f64; 4];
            let mut pairs = u.phi.chunks_exact(2 * rows).zip(x.chunks_exact(2));
            for (two, xj) in &mut pairs {
                let c = &two[4 * b..4 * b + 4];
                let d = &two[rows + 4 * b..rows + 4 * b + 4];
                for l in 0..4 {
                    acc[l] = madd::<FMA>(c[l], xj[0], acc[l]);
                    acc2[l] = madd::<FMA>(d[l], xj[1], acc2[l]);
                }
            }
            if x.len() % 2 == 1 {
                let j = x.len() - 1;
                let c = &u.phi[j * rows + 4 * b..j * rows + 4 * b + 4];
                for l in 0..4 {
                    acc2[l] = madd::<FMA>(c[l], x[j], acc2[l]);
                }
            }
            for l in 0..4 {
                acc[l] += acc2[l];
            }
            for (col, &uj) in u.g.chunks_exact(rows).zip(&uvals) {
                let c = &col[4 * b..4 * b + 4];
                for l in 0..4 {
                    acc[l] = madd::<FMA>(c[l], uj, acc[l]);
                }
            }
            y[4 * b..4 * b + 4].copy_from_slice(&acc);
        }
    }
}

/// The output rows of a chunk: for each of the `k` samples, Y = C z + D a
/// (p values, written sample after sample into `out`). C is stored by rows
/// (pp × size, the rows past p zero) and D by columns (pp × m), pp being p
/// rounded up to four.
///
/// `c8` and `d8` are C and D by columns padded to p8 = p rounded up to eight
/// (size × p8 and m × p8), for the AVX-512 kernel.
pub(super) struct Rows<'a> {
    pub c: &'a [f64],
    pub d: &'a [f64],
    pub c8: &'a [f64],
    pub d8: &'a [f64],
    pub p: usize,
    pub pp: usize,
    pub size: usize,
    pub m: usize,
}

pub(super) fn outputs(r: &Rows, z: &[f64], abuf: &[f64], k: usize, out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = bodyvib_simd::Avx512F::detect() {
        // SAFETY: `t` proves AVX-512F, all `outputs512` needs.
        if unsafe { super::kernel_avx::outputs512(t, r, z, abuf, k, out) } {
            return;
        }
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
        // SAFETY: `t` proves AVX2 and FMA, all `outputs` needs.
        if unsafe { super::kernel_avx::outputs(t, r, z, abuf, k, out) } {
            return;
        }
    }
    outputs_portable(r, z, abuf, k, out)
}

/// The same rows without intrinsics, one dot product per value.
pub(super) fn outputs_portable(r: &Rows, z: &[f64], abuf: &[f64], k: usize, out: &mut [f64]) {
    let (p, m, s, pp) = (r.p, r.m, r.size, r.pp);
    let samples = z
        .chunks_exact(s)
        .zip(abuf.chunks_exact(m))
        .zip(out.chunks_exact_mut(p));
    for ((x, at), yt) in samples.take(k) {
        for (i, (y, c)) in yt.iter_mut().zip(r.c.chunks_exact(s)).enumerate() {
            let cx: f64 = c.iter().zip(x).map(|(c, x)| c * x).sum();
            let da: f64 = at
                .iter()
                .enumerate()
                .map(|(j, a)| r.d[j * pp + i] * a)
                .sum();
            *y = cx + da;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible value in (−1, 1).
    fn noise(i: usize, salt: usize) -> f64 {
        let x = (i as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (salt as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn close(a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        let scale = b.iter().fold(1e-300f64, |s, x| s.max(x.abs()));
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
        }
    }

    /// The vectorised kernels (fixed sizes, any size, AVX2, AVX-512) give the
    /// plain loops' results, for every size and channel count.
    #[test]
    fn wide_kernels_match_the_portable_loops() {
        let n = 37;
        for size in (4..=40).step_by(4) {
            for m in 1..=2 {
                for modal in [true, false] {
                    let phi: Vec<f64> = (0..size * size).map(|i| 0.2 * noise(i, size)).collect();
                    let g: Vec<f64> = (0..2 * m * size).map(|i| noise(i, 7)).collect();
                    // |pa| + |pb| < 1 keeps the recursion bounded.
                    let pa: Vec<f64> = (0..size).map(|i| 0.6 * noise(i, 3)).collect();
                    let pb: Vec<f64> = (0..size).map(|i| 0.3 * noise(i, 5)).collect();
                    let u = Update {
                        phi: &phi,
                        g: &g,
                        pa: &pa,
                        pb: &pb,
                        size,
                        m,
                        modal,
                    };
                    let abuf: Vec<f64> = (0..n * m).map(|i| noise(i, 11)).collect();
                    let x0: Vec<f64> = (0..size).map(|i| noise(i, 13)).collect();
                    let (mut s1, mut s2) = (x0.clone(), x0.clone());
                    let (mut a1, mut a2) = (vec![0.5; m], vec![0.5; m]);
                    let (mut z1, mut z2) = (vec![0.0; n * size], vec![0.0; n * size]);
                    advance(&u, &mut a1, &abuf, n, &mut s1, &mut z1);
                    body::<false>(&u, &a2, &abuf, n, &s2, &mut z2);
                    finish(&u, &mut a2, &abuf, n, &mut s2, &z2);
                    close(&z1, &z2);
                    close(&s1, &s2);
                    assert_eq!(a1, a2);
                    for p in 1..=11usize {
                        let (pp, p8) = (p.div_ceil(4) * 4, p.div_ceil(8) * 8);
                        let val =
                            |r: usize, j: usize| if r < p { noise(r * 100 + j, 17) } else { 0.0 };
                        let c: Vec<f64> = (0..pp * size).map(|i| val(i / size, i % size)).collect();
                        let d: Vec<f64> = (0..m * pp).map(|i| val(i % pp, 50 + i / pp)).collect();
                        let c8: Vec<f64> = (0..size * p8).map(|i| val(i % p8, i / p8)).collect();
                        let d8: Vec<f64> = (0..m * p8).map(|i| val(i % p8, 50 + i / p8)).collect();
                        let r = Rows {
                            c: &c,
                            d: &d,
                            c8: &c8,
                            d8: &d8,
                            p,
                            pp,
                            size,
                            m,
                        };
                        let (mut y1, mut y2) = (vec![0.0; n * p], vec![0.0; n * p]);
                        outputs(&r, &z1, &abuf, n, &mut y1);
                        outputs_portable(&r, &z1, &abuf, n, &mut y2);
                        close(&y1, &y2);
                    }
                }
            }
        }
    }
}
