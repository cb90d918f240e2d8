//! Periodic orbits (wobbling autorotation) of the body-frame system:
//! shooting with the period as an unknown, Floquet multipliers, and
//! pseudo-arclength continuation of orbit branches from a Hopf point.
//!
//! The engine works in chart coordinates `c` of an [`OrbitSystem`]: for the
//! seed `c = (u_B, ω, β, θ)` (8 numbers: gravity lies on the unit sphere),
//! so the conserved `|g_B|` never enters the shooting equations and the
//! monodromy matrix has exactly one trivial multiplier, 1, along the flow.
//!
//! Shooting: `φ_T(c₀) − c₀ = 0` with the phase condition
//! `(c₀ − c_ref) · f(c_ref) = 0` (a Poincaré section through the previous
//! solution). Jacobians are central differences of the flow; `∂φ/∂T` is the
//! vector field at the end point.

use crate::error::{Error, Result};
use crate::integrate::OdeSystem;
use crate::steady::{self, Reduced, Z};
#[cfg(test)]
use crate::{
    config::MethodKind,
    integrate::{self, Control, End, Tolerances},
};
use nalgebra::{Complex, DMatrix, DVector, SVector, Vector3};
use serde::Serialize;

/// An autonomous flow in chart coordinates, depending on a parameter.
pub trait OrbitSystem {
    /// Number of chart coordinates.
    fn dim(&self) -> usize;
    /// The state after time `t` from `c0` at parameter `p`; with `samples`,
    /// also `n` equally spaced states along the way (end included).
    fn flow(
        &self,
        c0: &DVector<f64>,
        p: f64,
        t: f64,
        samples: Option<(usize, &mut Vec<DVector<f64>>)>,
    ) -> Result<DVector<f64>>;
    /// The vector field in chart coordinates.
    fn field(&self, c: &DVector<f64>, p: f64) -> Result<DVector<f64>>;
    /// Relative step of the finite differences of the flow at parameter `p`.
    fn fd_step(&self, _p: f64) -> f64 {
        1e-6
    }
    /// Accuracy of the computed multipliers: within it of the unit circle a
    /// multiplier is marginal and no bifurcation is flagged.
    fn multiplier_tol(&self, _p: f64) -> f64 {
        1e-6
    }
}

/// Integrates `sys` from `y0` for `t` with the adaptive method, returning
/// the end state and optional samples.
#[cfg(test)]
fn integrate_for<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    y0: SVector<f64, N>,
    t: f64,
    n: usize,
    tol: Tolerances,
    mut keep: Option<&mut Vec<SVector<f64, N>>>,
) -> Result<SVector<f64, N>> {
    if !(t.is_finite() && t > 0.0) {
        return Err(Error::Numerical(format!(
            "orbit: period {t} is not positive"
        )));
    }
    let n = n.max(1);
    let (end, last, _) = integrate::run(
        sys,
        MethodKind::Adaptive,
        0.0,
        y0,
        t / n as f64,
        t,
        tol,
        |pt| {
            if let Some(k) = keep.as_deref_mut() {
                k.push(pt.y);
            }
            Control::Continue
        },
    );
    match end {
        End::EndTime => Ok(last.y),
        _ => Err(Error::Numerical(
            "orbit: the flow diverged during a period".into(),
        )),
    }
}

/// The seed's 9-state body-frame system in chart coordinates
/// `(u_B, ω, β, θ)`, with a parameter supplied by a [`crate::continuation::Param`].
///
/// The flow is integrated by RK4 with a step near `dt` that divides the
/// requested time: a fixed step sequence makes the flow map smooth in its
/// inputs, which the finite-difference monodromy needs (the default polar's
/// jumps at α = 0°, ±90° would otherwise make an adaptive step sequence,
/// and so the map, jitter under tiny perturbations).
pub struct SeedOrbit {
    /// Seeds by parameter.
    pub problem: crate::continuation::SeedProblem,
    /// Target RK4 step [sqrt(c/g)].
    pub dt: f64,
}

/// RK4 over `t` in `n` equal steps, keeping `keep_every`-th states.
fn rk4_for<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    y0: SVector<f64, N>,
    t: f64,
    n: usize,
    mut keep: Option<(usize, &mut Vec<SVector<f64, N>>)>,
) -> Result<SVector<f64, N>> {
    if !(t.is_finite() && t > 0.0) {
        return Err(Error::Numerical(format!(
            "orbit: period {t} is not positive"
        )));
    }
    let h = t / n as f64;
    let mut y = y0;
    sys.project(&mut y);
    if let Some((_, out)) = keep.as_mut() {
        out.push(y);
    }
    for k in 0..n {
        let (k1, _) = sys.eval(0.0, &y);
        let (k2, _) = sys.eval(0.0, &(y + k1 * (0.5 * h)));
        let (k3, _) = sys.eval(0.0, &(y + k2 * (0.5 * h)));
        let (k4, _) = sys.eval(0.0, &(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        sys.project(&mut y);
        if !y.iter().all(|v| v.is_finite()) {
            return Err(Error::Numerical(
                "orbit: the flow diverged during a period".into(),
            ));
        }
        if let Some((every, out)) = keep.as_mut() {
            if (k + 1) % *every == 0 || k + 1 == n {
                out.push(y);
            }
        }
    }
    Ok(y)
}

/// Chart → reduced state.
pub fn z_of_chart(c: &[f64]) -> Z {
    let g = steady::gravity(c[6], c[7]);
    Z::from_column_slice(&[c[0], c[1], c[2], c[3], c[4], c[5], g.x, g.y, g.z])
}

/// Reduced state → chart (`β = asin(−g_y)`, `θ = atan2(g_x, −g_z)`).
pub fn chart_of_z(z: &Z) -> DVector<f64> {
    let g = Vector3::new(z[6], z[7], z[8]).normalize();
    DVector::from_column_slice(&[
        z[0],
        z[1],
        z[2],
        z[3],
        z[4],
        z[5],
        (-g.y).clamp(-1.0, 1.0).asin(),
        g.x.atan2(-g.z),
    ])
}

impl SeedOrbit {
    /// An orbit system over `problem`'s parameter (RK4 step about 0.005).
    pub fn new(problem: crate::continuation::SeedProblem) -> SeedOrbit {
        SeedOrbit { problem, dt: 0.005 }
    }

    /// The orbit system of one seed (its parameter is ignored).
    pub fn single(seed: &crate::seed::Seed) -> SeedOrbit {
        SeedOrbit::new(crate::continuation::SeedProblem::new(
            crate::continuation::Param::Homotopy {
                seed: Box::new(seed.clone()),
                i0: seed.mass.inertia_b,
                i1: seed.mass.inertia_b,
            },
        ))
    }

    fn steps(&self, t: f64) -> usize {
        ((t / self.dt).ceil() as usize).max(16)
    }
}

impl OrbitSystem for SeedOrbit {
    fn dim(&self) -> usize {
        8
    }
    fn flow(
        &self,
        c0: &DVector<f64>,
        p: f64,
        t: f64,
        samples: Option<(usize, &mut Vec<DVector<f64>>)>,
    ) -> Result<DVector<f64>> {
        let seed = self.problem.seed(p)?;
        let sys = Reduced { seed: &seed };
        let z0 = z_of_chart(c0.as_slice());
        let steps = self.steps(t);
        match samples {
            Some((n, out)) => {
                let mut keep = Vec::new();
                let every = (steps / n.max(1)).max(1);
                let z = rk4_for(&sys, z0, t, steps, Some((every, &mut keep)))?;
                out.extend(keep.iter().map(chart_of_z));
                Ok(chart_of_z(&z))
            }
            None => Ok(chart_of_z(&rk4_for(&sys, z0, t, steps, None)?)),
        }
    }
    /// A polar with jumps (`dickinson1999` at 0° and ±90°, tables) makes the
    /// discrete flow map jump by tiny amounts when a perturbation moves a
    /// stage across a jump; a larger difference step averages that out
    /// (multipliers then good to about 1e-3). The smooth sinusoidal polar
    /// allows 1e-6 (about 1e-8).
    fn fd_step(&self, p: f64) -> f64 {
        match self.problem.seed(p).map(|s| s.aero.polar.name()) {
            Ok("sinusoidal") => 1e-6,
            _ => 1e-4,
        }
    }
    fn multiplier_tol(&self, p: f64) -> f64 {
        match self.problem.seed(p).map(|s| s.aero.polar.name()) {
            Ok("sinusoidal") => 1e-6,
            _ => 5e-3,
        }
    }
    fn field(&self, c: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
        let seed = self.problem.seed(p)?;
        let sys = Reduced { seed: &seed };
        let z = z_of_chart(c.as_slice());
        let (dz, _) = sys.eval(0.0, &z);
        // d(β, θ)/dt from dg/dt by the chain rule on the chart.
        let sol = steady::gravity_chart_map(c[6], c[7]) * Vector3::new(dz[6], dz[7], dz[8]);
        Ok(DVector::from_column_slice(&[
            dz[0], dz[1], dz[2], dz[3], dz[4], dz[5], sol[0], sol[1],
        ]))
    }
}

/// A periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// A point on the orbit (chart coordinates).
    pub c0: DVector<f64>,
    /// Period.
    pub period: f64,
    /// Parameter.
    pub p: f64,
    /// Shooting residual `|φ_T(c₀) − c₀|`.
    pub residual: f64,
    /// Floquet multipliers without the trivial one, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// The trivial multiplier (≈ 1, along the flow).
    pub trivial: Complex<f64>,
    /// Newton iterations.
    pub iterations: usize,
    /// Accuracy of the multipliers (from the orbit system).
    pub multiplier_tol: f64,
}

impl Orbit {
    /// Stable when every non-trivial multiplier lies inside the unit circle.
    pub fn stable(&self) -> bool {
        self.multipliers.iter().all(|m| m.norm() < 1.0)
    }

    /// `"stable"`, `"unstable"`, or `"marginal"` when the largest multiplier
    /// is within the accuracy of the unit circle.
    pub fn verdict(&self) -> &'static str {
        let m = self.max_multiplier();
        if (m - 1.0).abs() <= self.multiplier_tol {
            "marginal"
        } else if m < 1.0 {
            "stable"
        } else {
            "unstable"
        }
    }

    /// The largest non-trivial multiplier modulus.
    pub fn max_multiplier(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|m| m.norm())
            .fold(0.0, f64::max)
    }
}

/// Shooting settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shooting {
    /// Stop when the residual is below this.
    pub tol: f64,
    /// Iteration limit.
    pub max_iter: usize,
}

impl Default for Shooting {
    fn default() -> Self {
        Shooting {
            tol: 1e-9,
            max_iter: 30,
        }
    }
}

/// `∂φ_T/∂c₀` by central differences (the monodromy matrix when `c0`
/// lies on an orbit of period `t`) and the flow end point.
fn monodromy<S: OrbitSystem>(
    sys: &S,
    c0: &DVector<f64>,
    p: f64,
    t: f64,
) -> Result<(DMatrix<f64>, DVector<f64>)> {
    let m = sys.dim();
    let end = sys.flow(c0, p, t, None)?;
    let mut j = DMatrix::zeros(m, m);
    let rel = sys.fd_step(p);
    for k in 0..m {
        let h = rel * c0[k].abs().max(1.0);
        let (mut a, mut b) = (c0.clone(), c0.clone());
        a[k] += h;
        b[k] -= h;
        let col = (sys.flow(&a, p, t, None)? - sys.flow(&b, p, t, None)?) / (2.0 * h);
        j.set_column(k, &col);
    }
    Ok((j, end))
}

/// Floquet multipliers of a monodromy matrix `mono` of an orbit whose
/// vector field at the start point is `f`. Because `M f = f` exactly (time
/// shift along the orbit), the non-trivial multipliers are the eigenvalues
/// of `M` on the complement of `f`: `Qᵀ M Q` with `Q` an orthonormal basis
/// of `f⊥`. The trivial one is reported as the Rayleigh quotient `fᵀMf/fᵀf`
/// (≈ 1; its distance from 1 measures the accuracy). Without a usable `f`,
/// the eigenvalue nearest 1 is set apart instead.
fn split_multipliers(
    mono: &DMatrix<f64>,
    f: Option<&DVector<f64>>,
) -> (Vec<Complex<f64>>, Complex<f64>) {
    let m = mono.nrows();
    if let Some(f) = f.filter(|f| f.norm() > 0.0 && f.iter().all(|v| v.is_finite())) {
        let fhat = f / f.norm();
        let mut basis = DMatrix::<f64>::identity(m, m);
        basis.set_column(0, &fhat);
        // Column 0 is f; QR orthonormalises the rest against it.
        let kmax = (0..m)
            .max_by(|&a, &b| fhat[a].abs().total_cmp(&fhat[b].abs()))
            .unwrap_or(0);
        let mut col = 1;
        for k in 0..m {
            if k == kmax || col >= m {
                continue;
            }
            let mut e = DVector::zeros(m);
            e[k] = 1.0;
            basis.set_column(col, &e);
            col += 1;
        }
        let q = basis.qr().q();
        let comp = q.columns(1, m - 1).into_owned();
        let reduced = comp.transpose() * mono * &comp;
        let mut ev: Vec<Complex<f64>> = reduced.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        let trivial = fhat.dot(&(mono * &fhat));
        return (ev, Complex::new(trivial, 0.0));
    }
    let mut ev: Vec<Complex<f64>> = mono.complex_eigenvalues().iter().copied().collect();
    let k = (0..ev.len())
        .min_by(|&a, &b| (ev[a] - 1.0).norm().total_cmp(&(ev[b] - 1.0).norm()))
        .unwrap_or(0);
    let trivial = if ev.is_empty() {
        Complex::new(1.0, 0.0)
    } else {
        ev.remove(k)
    };
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    (ev, trivial)
}

/// Finds a periodic orbit at parameter `p` from the guess `(c0, period)`.
pub fn shoot<S: OrbitSystem>(
    sys: &S,
    c0: &DVector<f64>,
    period: f64,
    p: f64,
    opts: &Shooting,
) -> Result<Orbit> {
    let m = sys.dim();
    let mut c = c0.clone();
    let mut t = period;
    let c_ref = c0.clone();
    let f_ref = sys.field(&c_ref, p)?;
    let fnorm = f_ref.norm().max(1e-300);
    for it in 0..opts.max_iter {
        let (j, end) = monodromy(sys, &c, p, t)?;
        let r = &end - &c;
        let phase = (&c - &c_ref).dot(&f_ref) / fnorm;
        let norm = (r.norm_squared() + phase * phase).sqrt();
        if !norm.is_finite() {
            return Err(Error::Numerical(
                "orbit: shooting residual is not finite".into(),
            ));
        }
        if norm < opts.tol {
            let f0 = sys.field(&c, p)?;
            let (multipliers, trivial) = split_multipliers(&j, Some(&f0));
            return Ok(Orbit {
                c0: c,
                period: t,
                p,
                residual: norm,
                multipliers,
                trivial,
                iterations: it,
                multiplier_tol: sys.multiplier_tol(p),
            });
        }
        // [M − I, f(end); f_refᵀ/|f_ref|, 0] [δc; δT] = −[r; phase]
        let f_end = sys.field(&end, p)?;
        let mut a = DMatrix::zeros(m + 1, m + 1);
        a.view_mut((0, 0), (m, m))
            .copy_from(&(j - DMatrix::identity(m, m)));
        a.view_mut((0, m), (m, 1)).copy_from(&f_end);
        a.view_mut((m, 0), (1, m))
            .copy_from(&(f_ref.transpose() / fnorm));
        let mut rhs = DVector::zeros(m + 1);
        rhs.rows_mut(0, m).copy_from(&(-&r));
        rhs[m] = -phase;
        let d = a.lu().solve(&rhs).ok_or_else(|| {
            Error::Numerical("orbit: singular shooting system (no isolated orbit)".into())
        })?;
        // Damp steps that would change the period drastically.
        let mut step = 1.0;
        while (step * d[m]).abs() > 0.3 * t {
            step *= 0.5;
        }
        for k in 0..m {
            c[k] += step * d[k];
        }
        t += step * d[m];
    }
    Err(Error::Numerical(format!(
        "orbit: shooting did not converge in {} iterations",
        opts.max_iter
    )))
}

/// A lab-frame flight state at the chart point `c` (CG at the origin, span
/// azimuth arbitrary), to start a simulation on an orbit.
pub fn state_of_chart(c: &DVector<f64>) -> crate::dynamics::State {
    let eq = steady::Equilibrium {
        x: steady::X::from_column_slice(&[c[0], c[1], c[2], 1.0, c[6], c[7]]),
        residual: 0.0,
        iterations: 0,
    };
    let mut s = eq.to_state();
    s.omega_body = Vector3::new(c[3], c[4], c[5]);
    s
}

/// Means and peak-to-peak amplitudes of the flight quantities over one
/// period of a seed orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitStats {
    /// Period.
    pub period: f64,
    /// Mean descent speed.
    pub w_d_mean: f64,
    /// Peak-to-peak descent speed.
    pub w_d_amplitude: f64,
    /// Mean spin.
    pub omega_mean: f64,
    /// Peak-to-peak spin.
    pub omega_amplitude: f64,
    /// Mean coning [deg].
    pub beta_mean_deg: f64,
    /// Peak-to-peak coning [deg].
    pub beta_amplitude_deg: f64,
    /// Mean pitch [deg].
    pub theta_mean_deg: f64,
    /// Peak-to-peak pitch [deg].
    pub theta_amplitude_deg: f64,
}

/// Samples one period of a seed orbit and measures it.
pub fn seed_orbit_stats(sys: &SeedOrbit, orbit: &Orbit) -> Result<OrbitStats> {
    let mut pts = Vec::new();
    sys.flow(&orbit.c0, orbit.p, orbit.period, Some((512, &mut pts)))?;
    let q: Vec<[f64; 4]> = pts
        .iter()
        .map(|c| {
            let g = steady::gravity(c[6], c[7]);
            let u = Vector3::new(c[0], c[1], c[2]);
            let w = Vector3::new(c[3], c[4], c[5]);
            [g.dot(&u), -w.dot(&g), c[6].to_degrees(), c[7].to_degrees()]
        })
        .collect();
    // Trapezoid over the closed period (first and last sample coincide).
    let n = q.len();
    let mean = |k: usize| {
        if n < 2 {
            return q.first().map_or(f64::NAN, |v| v[k]);
        }
        let s: f64 = (0..n - 1).map(|i| 0.5 * (q[i][k] + q[i + 1][k])).sum();
        s / (n - 1) as f64
    };
    let p2p = |k: usize| {
        let (lo, hi) = q
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v[k]), h.max(v[k]))
            });
        hi - lo
    };
    Ok(OrbitStats {
        period: orbit.period,
        w_d_mean: mean(0),
        w_d_amplitude: p2p(0),
        omega_mean: mean(1),
        omega_amplitude: p2p(1),
        beta_mean_deg: mean(2),
        beta_amplitude_deg: p2p(2),
        theta_mean_deg: mean(3),
        theta_amplitude_deg: p2p(3),
    })
}

/// A first guess of an orbit from the end of a simulation: the chart state
/// at the end, and the period as the mean spacing of the last maxima of the
/// coning angle.
pub fn guess_from_samples(ts: &[f64], cs: &[DVector<f64>]) -> Option<(DVector<f64>, f64)> {
    if cs.len() < 8 {
        return None;
    }
    let beta: Vec<f64> = cs.iter().map(|c| c[6]).collect();
    let peaks: Vec<f64> = (1..beta.len() - 1)
        .filter(|&i| beta[i] > beta[i - 1] && beta[i] >= beta[i + 1])
        .map(|i| ts[i])
        .collect();
    if peaks.len() < 3 {
        return None;
    }
    let k = peaks.len().min(6);
    let tail = &peaks[peaks.len() - k..];
    let period = (tail[k - 1] - tail[0]) / (k - 1) as f64;
    let last = cs.last()?.clone();
    Some((last, period))
}

/// The lag `T ∈ [t_min, t_max]` at which the sampled state recurs best,
/// `argmin_T |c(end − T) − c(end)|` (chart coordinates, angles and rates as
/// they are), and that distance relative to the state's size.
fn recurrence(
    ts: &[f64],
    cs: &[DVector<f64>],
    t_min: f64,
    t_max: f64,
) -> Option<(usize, f64, f64)> {
    let end = cs.last()?;
    let t_end = *ts.last()?;
    let scale = end.norm().max(1e-12);
    (0..cs.len())
        .filter(|&i| (t_min..=t_max).contains(&(t_end - ts[i])))
        .map(|i| (i, t_end - ts[i], (&cs[i] - end).norm() / scale))
        .min_by(|a, b| a.2.total_cmp(&b.2))
}

/// Finds the seed's orbit from the end of a time simulation: the body-frame
/// system is integrated on in chunks of 40 time units (orbits can attract
/// slowly); after each, the period is estimated from the coning maxima and
/// refined by the state's recurrence, and shooting is tried from there.
pub fn seed_orbit_from_simulation(
    sys: &SeedOrbit,
    p: f64,
    end: &crate::dynamics::State,
) -> Result<Orbit> {
    let r = end.rotation();
    let mut z = Z::from_column_slice(&{
        let u = r.transpose() * end.u_lab;
        let g = r.transpose() * Vector3::z();
        let w = end.omega_body;
        [u.x, u.y, u.z, w.x, w.y, w.z, g.x, g.y, g.z]
    });
    let seed = sys.problem.seed(p)?;
    let red = Reduced { seed: &seed };
    let (span, n) = (40.0, 8000);
    let mut last_err =
        Error::Numerical("orbit: the simulated flight shows no oscillation to start from".into());
    for _chunk in 0..6 {
        let mut keep = Vec::new();
        z = rk4_for(&red, z, span, n, Some((1, &mut keep)))?;
        let ts: Vec<f64> = (0..keep.len())
            .map(|i| i as f64 * span / n as f64)
            .collect();
        let cs: Vec<DVector<f64>> = keep.iter().map(chart_of_z).collect();
        let Some((_, t_peaks)) = guess_from_samples(&ts, &cs) else {
            continue;
        };
        // The coning maxima may beat with a second, decaying oscillation:
        // refine by recurrence around one and two peak spacings.
        let candidates = [
            (0.6 * t_peaks, 1.4 * t_peaks),
            (1.6 * t_peaks, 2.4 * t_peaks),
        ];
        for (lo, hi) in candidates {
            let Some((i, period, dist)) = recurrence(&ts, &cs, lo, hi) else {
                continue;
            };
            if dist > 0.05 {
                continue;
            }
            match shoot(sys, &cs[i], period, p, &Shooting::default()) {
                Ok(o) => return Ok(o),
                Err(e) => last_err = e,
            }
        }
    }
    Err(last_err)
}

/// An eigenvector of the equilibrium in chart coordinates: `δu_B`, `δω`
/// as they are, the gravity perturbation as `(δβ, δθ)`.
pub fn chart_eigenvector(
    seed: &crate::seed::Seed,
    eq: &steady::Equilibrium,
    lambda: Complex<f64>,
) -> Vec<Complex<f64>> {
    let v = steady::eigenvector(seed, eq, lambda);
    let mut out: Vec<Complex<f64>> = v[..6].to_vec();
    out.extend(steady::gravity_to_chart(eq.x[4], eq.x[5], &v[6..9]));
    out
}

/// The orbits born at a Hopf point of a seed's equilibrium branch.
/// `unstable_side` is +1 when the equilibrium is unstable for parameters
/// above the Hopf point, −1 below.
pub fn seed_orbits_from_hopf(
    sys: &SeedOrbit,
    hopf: &crate::continuation::BranchPoint,
    unstable_side: f64,
    opts: &OrbitOptions,
) -> Result<OrbitBranch> {
    let seed = sys.problem.seed(hopf.p)?;
    let eq = steady::Equilibrium {
        x: steady::X::from_column_slice(hopf.x.as_slice()),
        residual: 0.0,
        iterations: 0,
    };
    // The critical pair: the complex eigenvalue nearest the imaginary axis.
    let st = steady::stability(&seed, &eq);
    let crit = st
        .eigenvalues
        .iter()
        .filter(|e| e[1] > 1e-6)
        .min_by(|a, b| a[0].abs().total_cmp(&b[0].abs()))
        .ok_or_else(|| Error::Numerical("orbit: no complex eigenvalue at the Hopf point".into()))?;
    let lambda = Complex::new(crit[0], crit[1]);
    let v = chart_eigenvector(&seed, &eq, lambda);
    // The equilibrium in the chart: ω = −Ω g.
    let g = steady::gravity(eq.x[4], eq.x[5]);
    let c_eq = DVector::from_column_slice(&[
        eq.x[0],
        eq.x[1],
        eq.x[2],
        -eq.x[3] * g.x,
        -eq.x[3] * g.y,
        -eq.x[3] * g.z,
        eq.x[4],
        eq.x[5],
    ]);
    continue_from_hopf(sys, &c_eq, hopf.p, &v, lambda.im, unstable_side, opts)
}

/// Columns of `orbits.csv`.
pub const ORBIT_COLUMNS: &[&str] = &[
    "hopf",
    "p",
    "period",
    "amplitude",
    "stable",
    "verdict",
    "max_multiplier",
    "kind",
    "w_d_mean",
    "w_d_amplitude",
    "omega_mean",
    "omega_amplitude",
    "beta_mean_deg",
    "beta_amplitude_deg",
    "theta_mean_deg",
    "theta_amplitude_deg",
];

/// The rows of one orbit branch.
pub fn orbit_rows(sys: &SeedOrbit, hopf: usize, b: &OrbitBranch) -> Vec<Vec<String>> {
    use crate::study::fmt_f64;
    b.points
        .iter()
        .map(|pt| {
            let st = seed_orbit_stats(sys, &pt.orbit).ok();
            let mut r = vec![
                hopf.to_string(),
                fmt_f64(pt.orbit.p),
                fmt_f64(pt.orbit.period),
                fmt_f64(pt.amplitude),
                pt.orbit.stable().to_string(),
                pt.orbit.verdict().to_string(),
                fmt_f64(pt.orbit.max_multiplier()),
                pt.kind.to_string(),
            ];
            match st {
                Some(s) => r.extend(
                    [
                        s.w_d_mean,
                        s.w_d_amplitude,
                        s.omega_mean,
                        s.omega_amplitude,
                        s.beta_mean_deg,
                        s.beta_amplitude_deg,
                        s.theta_mean_deg,
                        s.theta_amplitude_deg,
                    ]
                    .iter()
                    .map(|&v| fmt_f64(v)),
                ),
                None => r.extend((0..8).map(|_| String::new())),
            }
            r
        })
        .collect()
}

/// One point of an orbit branch.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitPoint {
    /// The orbit.
    pub orbit: Orbit,
    /// Amplitude measure: `|c₀ − c_eq|` is not available in general, so the
    /// peak-to-peak of the first chart coordinate over the orbit.
    pub amplitude: f64,
    /// `dp/ds` along the branch.
    pub dp_ds: f64,
    /// `"regular"`, `"period_doubling"`, `"fold_of_cycles"` or `"neimark_sacker"`.
    pub kind: &'static str,
}

/// An orbit branch and how its Hopf point behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitBranch {
    /// Points from the Hopf point outwards.
    pub points: Vec<OrbitPoint>,
    /// `"supercritical"` (stable small orbits on the side where the
    /// equilibrium is unstable) or `"subcritical"`.
    pub criticality: &'static str,
    /// Why the continuation stopped.
    pub end_reason: String,
}

/// Settings of an orbit continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitOptions {
    /// First step (scaled arclength).
    pub h0: f64,
    /// Largest step.
    pub h_max: f64,
    /// Smallest step before giving up.
    pub h_min: f64,
    /// Most points.
    pub max_points: usize,
    /// Parameter range (the branch stops when it leaves it).
    pub p_range: (f64, f64),
    /// Scale of the parameter in the arclength.
    pub p_scale: f64,
}

fn amplitude_of<S: OrbitSystem>(sys: &S, o: &Orbit) -> Result<f64> {
    let mut pts = Vec::new();
    sys.flow(&o.c0, o.p, o.period, Some((128, &mut pts)))?;
    // Largest peak-to-peak over the coordinates.
    let m = sys.dim();
    Ok((0..m)
        .map(|k| {
            let (lo, hi) = pts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
                    (l.min(c[k]), h.max(c[k]))
                });
            hi - lo
        })
        .fold(0.0, f64::max))
}

/// Continues the orbits born at a Hopf point: the equilibrium `c_eq` at
/// parameter `p_h`, the critical eigenvector `v` (chart coordinates,
/// complex) and its frequency `omega`. The branch starts along the
/// eigenvector (the small-amplitude orbit `c_eq + ε Re(v e^{iωt})`).
#[allow(clippy::too_many_arguments)]
pub fn continue_from_hopf<S: OrbitSystem>(
    sys: &S,
    c_eq: &DVector<f64>,
    p_h: f64,
    v: &[Complex<f64>],
    omega: f64,
    eq_unstable_side: f64,
    opts: &OrbitOptions,
) -> Result<OrbitBranch> {
    let m = sys.dim();
    let vre = DVector::from_iterator(m, v.iter().map(|x| x.re));
    let vre = &vre / vre.norm().max(1e-300);
    let period0 = std::f64::consts::TAU / omega;
    // Unknowns Y = (c₀, T, P) with P = p/p_scale.
    let ps = opts.p_scale;
    let mut y = DVector::zeros(m + 2);
    y.rows_mut(0, m).copy_from(c_eq);
    y[m] = period0;
    y[m + 1] = p_h / ps;
    let mut tan = DVector::zeros(m + 2);
    tan.rows_mut(0, m).copy_from(&vre);
    let mut points: Vec<OrbitPoint> = Vec::new();
    let mut h = opts.h0;
    let mut c_ref = c_eq + &vre * opts.h0;
    let mut end_reason = format!("stopped after {} points", opts.max_points);
    // The residual of the augmented system at Y with phase reference.
    let resid =
        |yy: &DVector<f64>, c_ref: &DVector<f64>, f_ref: &DVector<f64>| -> Result<DVector<f64>> {
            let c = yy.rows(0, m).into_owned();
            let end = sys.flow(&c, yy[m + 1] * ps, yy[m], None)?;
            let mut r = DVector::zeros(m + 1);
            r.rows_mut(0, m).copy_from(&(end - &c));
            r[m] = (&c - c_ref).dot(f_ref) / f_ref.norm().max(1e-300);
            Ok(r)
        };
    let jac =
        |yy: &DVector<f64>, c_ref: &DVector<f64>, f_ref: &DVector<f64>| -> Result<DMatrix<f64>> {
            let mut j = DMatrix::zeros(m + 1, m + 2);
            let rel = sys.fd_step(yy[m + 1] * ps);
            for k in 0..m + 2 {
                let hh = rel * yy[k].abs().max(1.0);
                let (mut a, mut b) = (yy.clone(), yy.clone());
                a[k] += hh;
                b[k] -= hh;
                let col = (resid(&a, c_ref, f_ref)? - resid(&b, c_ref, f_ref)?) / (2.0 * hh);
                j.set_column(k, &col);
            }
            Ok(j)
        };
    while points.len() < opts.max_points {
        let pred = &y + &tan * h;
        let f_ref = sys.field(&c_ref, pred[m + 1] * ps)?;
        // Corrector.
        let mut yc = pred.clone();
        let mut ok = false;
        let mut iters = 0;
        for it in 0..10 {
            iters = it;
            let r = match resid(&yc, &c_ref, &f_ref) {
                Ok(r) => r,
                Err(_) => break,
            };
            let arc = tan.dot(&(&yc - &pred));
            if r.norm() < 1e-9 && arc.abs() < 1e-12 {
                ok = true;
                break;
            }
            let j = match jac(&yc, &c_ref, &f_ref) {
                Ok(j) => j,
                Err(_) => break,
            };
            let mut a = DMatrix::zeros(m + 2, m + 2);
            a.view_mut((0, 0), (m + 1, m + 2)).copy_from(&j);
            a.row_mut(m + 1).copy_from(&tan.transpose());
            let mut rhs = DVector::zeros(m + 2);
            rhs.rows_mut(0, m + 1).copy_from(&(-&r));
            rhs[m + 1] = -arc;
            let Some(d) = a.lu().solve(&rhs) else { break };
            yc += d;
        }
        if !ok {
            h *= 0.5;
            if h < opts.h_min {
                end_reason = format!("orbit continuation failed at p = {:.6}", y[m + 1] * ps);
                break;
            }
            continue;
        }
        // New tangent from the Jacobian at the solution.
        let j = jac(&yc, &c_ref, &f_ref)?;
        let mut a = DMatrix::zeros(m + 2, m + 2);
        a.view_mut((0, 0), (m + 1, m + 2)).copy_from(&j);
        a.row_mut(m + 1).copy_from(&tan.transpose());
        let mut rhs = DVector::zeros(m + 2);
        rhs[m + 1] = 1.0;
        let tn = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::Numerical("orbit: singular tangent system".into()))?;
        let tn = &tn / tn.norm();
        let c = yc.rows(0, m).into_owned();
        let p = yc[m + 1] * ps;
        let (mono, _) = monodromy(sys, &c, p, yc[m])?;
        let f0 = sys.field(&c, p)?;
        let (multipliers, trivial) = split_multipliers(&mono, Some(&f0));
        let orbit = Orbit {
            c0: c.clone(),
            period: yc[m],
            p,
            residual: resid(&yc, &c_ref, &f_ref)?.norm(),
            multipliers,
            trivial,
            iterations: iters,
            multiplier_tol: sys.multiplier_tol(p),
        };
        let amplitude = amplitude_of(sys, &orbit)?;
        let mut kind = "regular";
        if let Some(prev) = points.last() {
            // Count multipliers clearly outside the unit circle (beyond the
            // accuracy band), so noise near |μ| = 1 flags nothing.
            let tol = orbit.multiplier_tol;
            let crossed = |f: &dyn Fn(&Complex<f64>) -> bool| {
                prev.orbit.multipliers.iter().filter(|x| f(x)).count()
                    != orbit.multipliers.iter().filter(|x| f(x)).count()
            };
            let outside = |x: &Complex<f64>| x.norm() > 1.0 + tol;
            if crossed(&|x| outside(x) && x.re < 0.0 && x.im.abs() < 1e-6) {
                kind = "period_doubling";
            } else if crossed(&|x| outside(x) && x.re > 0.0 && x.im.abs() < 1e-6)
                || ((prev.dp_ds > 0.0) != (tn[m + 1] > 0.0) && tol < 1e-4)
            {
                kind = "fold_of_cycles";
            } else if crossed(&|x| outside(x) && x.im.abs() >= 1e-6) {
                kind = "neimark_sacker";
            }
        }
        points.push(OrbitPoint {
            orbit,
            amplitude,
            dp_ds: tn[m + 1],
            kind,
        });
        if p < opts.p_range.0.min(opts.p_range.1) || p > opts.p_range.0.max(opts.p_range.1) {
            end_reason = "the orbit branch left the parameter range".into();
            break;
        }
        c_ref = c;
        y = yc;
        tan = tn;
        h = if iters <= 3 {
            (h * 1.4).min(opts.h_max)
        } else {
            h * 0.7
        };
    }
    // Criticality: the first orbits lie on the side where the equilibrium is
    // unstable (supercritical) or stable (subcritical).
    let criticality = match points.first() {
        Some(first) if (first.orbit.p - p_h) * eq_unstable_side > 0.0 => "supercritical",
        Some(_) => "subcritical",
        None => "undetermined",
    };
    Ok(OrbitBranch {
        points,
        criticality,
        end_reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hopf normal form `r' = μ r + σ r³` in Cartesian form; σ = −1
    /// supercritical (orbit r = sqrt(μ), stable), σ = +1 subcritical
    /// (r = sqrt(−μ), unstable). Period 2π.
    struct Normal {
        sigma: f64,
    }
    struct NormalOde {
        mu: f64,
        sigma: f64,
    }
    impl OdeSystem<2> for NormalOde {
        type Aux = ();
        fn eval(&self, _t: f64, y: &SVector<f64, 2>) -> (SVector<f64, 2>, ()) {
            let r2 = y[0] * y[0] + y[1] * y[1];
            let (x, yy) = (y[0], y[1]);
            (
                SVector::<f64, 2>::new(
                    self.mu * x - yy + self.sigma * x * r2,
                    x + self.mu * yy + self.sigma * yy * r2,
                ),
                (),
            )
        }
    }
    impl OrbitSystem for Normal {
        fn dim(&self) -> usize {
            2
        }
        fn flow(
            &self,
            c0: &DVector<f64>,
            p: f64,
            t: f64,
            samples: Option<(usize, &mut Vec<DVector<f64>>)>,
        ) -> Result<DVector<f64>> {
            let ode = NormalOde {
                mu: p,
                sigma: self.sigma,
            };
            let tol = Tolerances {
                rtol: 1e-12,
                atol: 1e-14,
            };
            let y0 = SVector::<f64, 2>::new(c0[0], c0[1]);
            match samples {
                Some((n, out)) => {
                    let mut keep = Vec::new();
                    let y = integrate_for(&ode, y0, t, n, tol, Some(&mut keep))?;
                    out.extend(
                        keep.iter()
                            .map(|v| DVector::from_column_slice(v.as_slice())),
                    );
                    Ok(DVector::from_column_slice(y.as_slice()))
                }
                None => Ok(DVector::from_column_slice(
                    integrate_for(&ode, y0, t, 4, tol, None)?.as_slice(),
                )),
            }
        }
        fn field(&self, c: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
            let ode = NormalOde {
                mu: p,
                sigma: self.sigma,
            };
            let (d, _) = ode.eval(0.0, &SVector::<f64, 2>::new(c[0], c[1]));
            Ok(DVector::from_column_slice(d.as_slice()))
        }
    }

    fn branch(sigma: f64) -> OrbitBranch {
        let sys = Normal { sigma };
        let v = [Complex::new(1.0, 0.0), Complex::new(0.0, -1.0)];
        let opts = OrbitOptions {
            h0: 0.02,
            h_max: 0.05,
            h_min: 1e-6,
            max_points: 30,
            p_range: (-0.3, 0.3),
            p_scale: 1.0,
        };
        // The equilibrium is unstable for μ > 0.
        continue_from_hopf(&sys, &DVector::zeros(2), 0.0, &v, 1.0, 1.0, &opts).unwrap()
    }

    #[test]
    fn supercritical_amplitude_law() {
        let b = branch(-1.0);
        assert_eq!(b.criticality, "supercritical");
        assert!(b.points.len() > 5);
        for pt in &b.points {
            let mu = pt.orbit.p;
            let r = pt.orbit.c0.norm();
            assert!(mu > 0.0);
            assert!((r / mu.sqrt() - 1.0).abs() < 0.01, "r = {r} at mu = {mu}");
            assert!((pt.orbit.period / std::f64::consts::TAU - 1.0).abs() < 1e-6);
            assert!(pt.orbit.stable(), "supercritical orbits are stable");
            // The peak-to-peak amplitude is the diameter.
            assert!((pt.amplitude / (2.0 * mu.sqrt()) - 1.0).abs() < 0.01);
            // Floquet: the radial multiplier is exp(−2μ·2π).
            let expect = (-2.0 * mu * std::f64::consts::TAU).exp();
            assert!(
                (pt.orbit.multipliers[0].norm() / expect - 1.0).abs() < 1e-3,
                "{:?} vs {expect}",
                pt.orbit.multipliers
            );
            assert!((pt.orbit.trivial - 1.0).norm() < 1e-5);
        }
    }

    #[test]
    fn subcritical_amplitude_law() {
        let b = branch(1.0);
        assert_eq!(b.criticality, "subcritical");
        for pt in &b.points {
            let mu = pt.orbit.p;
            let r = pt.orbit.c0.norm();
            assert!(mu < 0.0);
            assert!(
                (r / (-mu).sqrt() - 1.0).abs() < 0.01,
                "r = {r} at mu = {mu}"
            );
            assert!(!pt.orbit.stable(), "subcritical orbits are unstable");
        }
    }

    #[test]
    fn shooting_finds_the_normal_form_orbit() {
        let sys = Normal { sigma: -1.0 };
        let o = shoot(
            &sys,
            &DVector::from_column_slice(&[0.25, 0.05]),
            6.0,
            0.09,
            &Shooting::default(),
        )
        .unwrap();
        assert!((o.c0.norm() - 0.3).abs() < 1e-7);
        assert!((o.period - std::f64::consts::TAU).abs() < 1e-7);
        assert!(o.stable());
    }
}
