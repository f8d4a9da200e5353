//! Undamped modes: K x = ω² M x (the seed paper's Equation 15).
//!
//! Solved as the symmetric problem (L⁻¹ K L⁻ᵀ) y = ω² y with M = L Lᵀ and
//! x = L⁻ᵀ y, so the shapes come out mass-normalised (Xᵀ M X = I).

use faer::linalg::solvers::Llt;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

use crate::error::AnalysisError;
use crate::system::System;

/// What kind of undamped mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// ω > 0.
    Elastic,
    /// ω = 0 (within rounding): the model moves freely in this shape.
    RigidBody,
    /// ω² < 0: the configuration is statically unstable in this shape;
    /// `omega_rad_s` then holds √|ω²|, the growth rate (1/s).
    Unstable,
}

impl ModeKind {
    /// `elastic`, `rigid` or `unstable`: the word tables and JSON use.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Elastic => "elastic",
            ModeKind::RigidBody => "rigid",
            ModeKind::Unstable => "unstable",
        }
    }
}

/// One undamped mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Rigid body, elastic or unstable.
    pub kind: ModeKind,
    /// Eigenvalue ω² (rad²/s²).
    pub omega_squared: f64,
    /// Natural angular frequency ω (rad/s); see [`ModeKind::Unstable`].
    pub omega_rad_s: f64,
    /// Natural frequency ω/2π (Hz).
    pub frequency_hz: f64,
    /// Mass-normalised shape (one entry a coordinate, in that coordinate's unit per √kg).
    pub shape: Vec<f64>,
    /// Share xᵢ·(M x)ᵢ of the mode's kinetic energy in each coordinate (sums to 1).
    pub energy_shares: Vec<f64>,
    /// Index of the coordinate with the largest share ("dominant").
    pub dominant: usize,
    /// Modal effective mass for each input (kg for a translational input);
    /// `None` for a rigid-body mode that the input drives (its participation
    /// is then undefined), zero for one it leaves alone.
    pub effective_mass: Vec<Option<f64>>,
}

/// All undamped modes of a system, ascending in ω².
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Modes in ascending order of ω².
    pub modes: Vec<Mode>,
    /// Mass carried by each input at low frequency (kg): the sum of the
    /// effective masses plus any mass moving rigidly with the input. `None`
    /// when the springs do not fix it (a rigid-body mode, or an input that
    /// strains the model statically).
    pub static_mass: Vec<Option<f64>>,
    /// Largest relative residual ‖K x − ω² M x‖ / ((‖K‖ + |ω²|‖M‖)‖x‖).
    pub residual: f64,
}

impl Modes {
    /// The elastic modes (neither rigid-body nor unstable), ascending.
    pub fn elastic(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| m.kind == ModeKind::Elastic)
    }
}

impl System {
    /// The undamped modes; see [`undamped_modes`].
    ///
    /// # Errors
    /// As [`undamped_modes`].
    pub fn undamped_modes(&self) -> Result<Modes, AnalysisError> {
        undamped_modes(self)
    }
}

/// Cholesky factor of the (already checked) mass matrix.
pub(crate) fn mass_factor(sys: &System) -> Result<Llt<f64>, AnalysisError> {
    sys.mass
        .qq
        .llt(Side::Lower)
        .map_err(|_| AnalysisError::MassNotPositiveDefinite)
}

/// Computes the undamped modes of `sys`.
///
/// # Errors
/// [`AnalysisError::MassNotPositiveDefinite`] when the mass matrix has no
/// Cholesky factor, [`AnalysisError::NoConvergence`] when the eigen-solver
/// does not converge, [`AnalysisError::NotFinite`] when the modes are not
/// finite numbers (entries beyond double precision),
/// [`AnalysisError::Inaccurate`] when the residual is too large to trust;
/// [`AnalysisError::Nonlinear`] for a system with nonlinear elements.
pub fn undamped_modes(sys: &System) -> Result<Modes, AnalysisError> {
    sys.require_linear()?;
    let n = sys.n();
    let m = &sys.mass.qq;
    let k = &sys.stiffness.qq;
    let llt = mass_factor(sys)?;
    let l = llt.L();
    // A diagonal M (point masses, a chain) makes L⁻¹ K L⁻ᵀ a scaling.
    // 1/√mᵢ of a diagonal M, computed once for A and for the shapes.
    let diagonal: Option<Vec<f64>> =
        super::products::diagonal(m).map(|d| d.iter().map(|v| v.sqrt().recip()).collect());
    let a = match &diagonal {
        Some(s) => {
            // s_i·s_j first: exactly symmetric.
            Mat::from_fn(n, n, |i, j| k[(i, j)] * (s[i] * s[j]))
        }
        None => {
            // A = L⁻¹ K L⁻ᵀ: solve L X = K, then L Aᵀ = Xᵀ.
            let mut x = k.clone();
            solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
            let mut a = x.transpose().to_owned();
            solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
            Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
        }
    };
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| AnalysisError::NoConvergence("the undamped modes"))?;
    drop(a);
    let mut shapes = evd.U().to_owned();
    match &diagonal {
        Some(s) => {
            for j in 0..n {
                shapes
                    .col_mut(j)
                    .iter_mut()
                    .zip(s)
                    .for_each(|(x, s)| *x *= s);
            }
        }
        None => solve_upper_triangular_in_place(l.transpose(), shapes.as_mut(), Par::Seq),
    }
    let lambdas: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    if lambdas.iter().any(|l| !l.is_finite())
        || (0..n).any(|j| shapes.col(j).iter().any(|v| !v.is_finite()))
    {
        return Err(AnalysisError::NotFinite("undamped modes"));
    }

    let scale = lambdas.iter().fold(0.0f64, |s, l| s.max(l.abs()));
    let norm_m = frobenius(m);
    let norm_k = frobenius(k);
    // M X and K X as two matrix products (the residuals' and shares' one
    // O(n³) step), not 2n matrix-vector products.
    let mxs = super::products::times(m, &shapes);
    let kxs = super::products::times(k, &shapes);
    let mut residual = 0.0f64;
    let mut modes = Vec::with_capacity(n);
    for (r, &lambda) in lambdas.iter().enumerate() {
        let shape: Vec<f64> = shapes.col(r).iter().copied().collect();
        let mx: Vec<f64> = mxs.col(r).iter().copied().collect();
        let kx: Vec<f64> = kxs.col(r).iter().copied().collect();
        let (mut mode, res) = measure(lambda, shape, &mx, &kx, (norm_k, norm_m), scale);
        residual = residual.max(res);
        mode.effective_mass = (0..sys.m())
            .map(|j| participation(sys, &mode.shape, lambda, mode.kind, j).map(|g| g * g))
            .collect();
        modes.push(mode);
    }
    if residual > 1e-8 {
        return Err(AnalysisError::Inaccurate {
            what: "undamped modes",
            residual,
        });
    }
    for j in 0..sys.m() {
        mark_undriven_rigid_modes(sys, &mut modes, j);
    }
    let static_mass = (0..sys.m()).map(|j| static_mass(sys, &modes, j)).collect();
    Ok(Modes {
        modes,
        static_mass,
        residual,
    })
}

/// A mode of eigenvalue `lambda` (rad²/s²), mass-normalised `shape` and
/// its products `mx` = M x and `kx` = K x: the energy shares, the dominant
/// coordinate (the shape signed so that it is positive there), the kind and
/// ω; with its relative residual ‖K x − λ M x‖ / ((‖K‖ + |λ|‖M‖)‖x‖) for
/// `norms` = (‖K‖, ‖M‖). The effective masses are left to the caller.
pub(crate) fn measure(
    lambda: f64,
    mut shape: Vec<f64>,
    mx: &[f64],
    kx: &[f64],
    (norm_k, norm_m): (f64, f64),
    scale: f64,
) -> (Mode, f64) {
    let shares: Vec<f64> = shape.iter().zip(mx).map(|(a, b)| a * b).collect();
    let dominant = argmax(&shares);
    if shape[dominant] < 0.0 {
        shape.iter_mut().for_each(|v| *v = -*v);
    }
    let xnorm = shape.iter().map(|v| v * v).sum::<f64>().sqrt();
    let res = kx
        .iter()
        .zip(mx)
        .map(|(a, b)| (a - lambda * b).powi(2))
        .sum::<f64>()
        .sqrt();
    let denom = (norm_k + lambda.abs() * norm_m) * xnorm;
    let residual = if denom > 0.0 { res / denom } else { 0.0 };
    let kind = classify(lambda, scale);
    let omega = if kind == ModeKind::RigidBody {
        0.0
    } else {
        lambda.abs().sqrt()
    };
    let mode = Mode {
        kind,
        omega_squared: lambda,
        omega_rad_s: omega,
        frequency_hz: omega / (2.0 * std::f64::consts::PI),
        shape,
        energy_shares: shares,
        dominant,
        effective_mass: Vec::new(),
    };
    (mode, residual)
}

/// Relative size of ω² (to the largest) below which a mode counts as rigid.
/// The symmetric-definite eigenvalues are good to a few ε of the largest, so
/// this sits well above rounding and below any real mode a model has: at a
/// 2 kHz top mode, 0.15 rad/s is still elastic.
pub(crate) const RIGID_OMEGA2_TOL: f64 = 1e-13;

/// The kind of a mode with eigenvalue `lambda` (rad²/s²) among eigenvalues
/// whose largest magnitude is `scale`.
pub(crate) fn classify(lambda: f64, scale: f64) -> ModeKind {
    if lambda.abs() <= RIGID_OMEGA2_TOL * scale || scale == 0.0 {
        ModeKind::RigidBody
    } else if lambda < 0.0 {
        ModeKind::Unstable
    } else {
        ModeKind::Elastic
    }
}

/// Γ = φᵀ(M r + Mqu) with the quasi-static influence r = −K⁻¹ Kqu, written in
/// modal terms: Γ = φᵀ Mqu − φᵀ Kqu / ω². Elastic modes do not depend on which
/// quasi-static solution is taken when K is singular; rigid-body modes do.
fn participation(
    sys: &System,
    shape: &[f64],
    lambda: f64,
    kind: ModeKind,
    j: usize,
) -> Option<f64> {
    let n = sys.n();
    let phi_mqu: f64 = (0..n).map(|i| shape[i] * sys.mass.qu[(i, j)]).sum();
    let phi_kqu: f64 = (0..n).map(|i| shape[i] * sys.stiffness.qu[(i, j)]).sum();
    match kind {
        // The quasi-static motion is fixed only up to this mode: Γ is undefined.
        ModeKind::RigidBody => None,
        _ => Some(phi_mqu - phi_kqu / lambda),
    }
}

/// A rigid-body mode that input `j` neither strains, drags (through damping)
/// nor carries (through inertia), taking the quasi-static motion r = −K⁺ Kqu
/// that has no part in the rigid modes, has effective mass zero; otherwise
/// its effective mass, and so the static mass, stays undefined.
fn mark_undriven_rigid_modes(sys: &System, modes: &mut [Mode], j: usize) {
    let n = sys.n();
    let col = |b: &Mat<f64>| -> Vec<f64> { (0..n).map(|i| b[(i, j)]).collect() };
    let (kq, cq, mq) = (
        col(&sys.stiffness.qu),
        col(&sys.damping.qu),
        col(&sys.mass.qu),
    );
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let norm = |a: &[f64]| dot(a, a).sqrt();
    let mut r = vec![0.0; n];
    for m in modes.iter().filter(|m| m.kind != ModeKind::RigidBody) {
        let g = dot(&m.shape, &kq) / m.omega_squared;
        r.iter_mut().zip(&m.shape).for_each(|(ri, s)| *ri -= g * s);
    }
    let (cr, mr) = (mat_vec(&sys.damping.qq, &r), mat_vec(&sys.mass.qq, &r));
    let drag: Vec<f64> = cr.iter().zip(&cq).map(|(a, b)| a + b).collect();
    let carry: Vec<f64> = mr.iter().zip(&mq).map(|(a, b)| a + b).collect();
    let scale_c = frobenius(&sys.damping.qq) * norm(&r) + norm(&cq);
    let scale_m = frobenius(&sys.mass.qq) * norm(&r) + norm(&mq);
    for m in modes.iter_mut().filter(|m| m.kind == ModeKind::RigidBody) {
        let phi = norm(&m.shape);
        let tiny = |v: f64, scale: f64| v.abs() <= 1e-9 * scale * phi;
        if tiny(dot(&m.shape, &kq), norm(&kq))
            && tiny(dot(&m.shape, &drag), scale_c)
            && tiny(dot(&m.shape, &carry), scale_m)
        {
            m.effective_mass[j] = Some(0.0);
        }
    }
}

/// rᵀMr + 2rᵀMqu + Muu = Σ Γ² + (Muu − Mquᵀ M⁻¹ Mqu), finite only if the
/// input moves the body without straining it (Kquᵀ r + Kuu = 0).
fn static_mass(sys: &System, modes: &[Mode], j: usize) -> Option<f64> {
    let n = sys.n();
    let mut total = sys.mass.uu[(j, j)];
    let mut restraint = sys.stiffness.uu[(j, j)];
    for mode in modes {
        let g = mode.effective_mass[j]?;
        let phi_mqu: f64 = (0..n).map(|i| mode.shape[i] * sys.mass.qu[(i, j)]).sum();
        let phi_kqu: f64 = (0..n)
            .map(|i| mode.shape[i] * sys.stiffness.qu[(i, j)])
            .sum();
        total += g - phi_mqu * phi_mqu;
        if mode.kind != ModeKind::RigidBody {
            restraint -= phi_kqu * phi_kqu / mode.omega_squared;
        }
    }
    let scale = sys.stiffness.uu[(j, j)].abs().max(f64::MIN_POSITIVE);
    // The slow input motion must stretch no damper either, or the force at
    // low frequency is viscous (∝ ω) and the apparent mass unbounded:
    // c = C_uu + 2 C_quᵀ r + rᵀ C r = 0 with r = −Σ φ(φᵀK_qu)/ω².
    let mut r = vec![0.0; n];
    for m in modes.iter().filter(|m| m.kind != ModeKind::RigidBody) {
        let g: f64 = (0..n)
            .map(|i| m.shape[i] * sys.stiffness.qu[(i, j)])
            .sum::<f64>()
            / m.omega_squared;
        r.iter_mut().zip(&m.shape).for_each(|(ri, s)| *ri -= g * s);
    }
    let cr = mat_vec(&sys.damping.qq, &r);
    let viscous = sys.damping.uu[(j, j)]
        + 2.0 * (0..n).map(|i| sys.damping.qu[(i, j)] * r[i]).sum::<f64>()
        + r.iter().zip(&cr).map(|(a, b)| a * b).sum::<f64>();
    let rn = r.iter().map(|x| x * x).sum::<f64>();
    let cscale = sys.damping.uu[(j, j)].abs() + frobenius(&sys.damping.qq) * rn + f64::MIN_POSITIVE;
    (restraint.abs() <= 1e-8 * scale && viscous.abs() <= 1e-8 * cscale).then_some(total)
}

pub(crate) fn frobenius(a: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * a[(i, j)];
        }
    }
    s.sqrt()
}

/// A x, column by column (faer's matrices are column-major).
pub(crate) fn mat_vec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        y.iter_mut()
            .zip(a.col(j).iter())
            .for_each(|(yi, aij)| *yi += aij * xj);
    }
    y
}

fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x > v[best] {
            best = i;
        }
    }
    best
}
