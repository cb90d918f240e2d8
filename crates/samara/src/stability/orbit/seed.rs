//! The seed as an orbit system: the body-frame flight in chart coordinates
//! `c = (u_B, ω, β, θ)`, orbits found from a simulated flight or from a Hopf
//! point, and the flight quantities of an orbit.

use super::*;
use crate::error::{Error, Result};
use crate::flight::integrate::OdeSystem;
use crate::stability::steady::{self, Reduced, Z};
use nalgebra::{Complex, DVector, SVector, Vector3};
use serde::Serialize;

/// The seed's 9-state body-frame system in chart coordinates
/// `(u_B, ω, β, θ)`, with a parameter supplied by a [`crate::stability::continuation::Param`].
///
/// The flow is integrated by RK4 with a step near `dt` that divides the
/// requested time: a fixed step sequence makes the flow map smooth in its
/// inputs, which the finite-difference monodromy needs (the default polar's
/// jumps at α = 0°, ±90° would otherwise make an adaptive step sequence,
/// and so the map, jitter under tiny perturbations).
pub struct SeedOrbit {
    /// Seeds by parameter.
    pub problem: crate::stability::continuation::SeedProblem,
    /// Target RK4 step [sqrt(c/g)].
    pub dt: f64,
}

/// RK4 over `t` in `n` equal steps, keeping `keep_every`-th states.
pub(crate) fn rk4_for<const N: usize, S: OdeSystem<N>>(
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
    pub fn new(problem: crate::stability::continuation::SeedProblem) -> SeedOrbit {
        SeedOrbit { problem, dt: 0.005 }
    }

    /// The orbit system of one seed (its parameter is ignored).
    pub fn single(seed: &crate::model::seed::Seed) -> SeedOrbit {
        SeedOrbit::new(crate::stability::continuation::SeedProblem::new(
            crate::stability::continuation::Param::Homotopy {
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

/// A lab-frame flight state at the chart point `c` (CG at the origin, span
/// azimuth arbitrary), to start a simulation on an orbit.
pub fn state_of_chart(c: &DVector<f64>) -> crate::flight::dynamics::State {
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
pub(crate) fn recurrence(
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
    end: &crate::flight::dynamics::State,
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
    seed: &crate::model::seed::Seed,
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
    hopf: &crate::stability::continuation::BranchPoint,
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
    use crate::table::fmt_f64;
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
