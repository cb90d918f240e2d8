//! Steady autorotation as an equilibrium of the body-frame equations, and
//! its linear stability (MODEL §8).
//!
//! In still fluid the flight is autonomous in `z = (u_B, ω, g_B)`, with
//! `g_B` the unit gravity direction in the body frame:
//!
//! ```text
//! du/dt = (F + (rho m − V) g)/(rho m) − ω × u
//! dω/dt = (rho I)⁻¹ (M − ω × rho I ω)
//! dg/dt = −ω × g
//! ```
//!
//! Steady autorotation is `ω = −Ω g` with force and moment balance: six
//! equations in six unknowns `x = (u_B, Ω, β, θ)`, where coning and pitch
//! parameterise gravity, `g = (cos β sin θ, −sin β, −cos β cos θ)` (exactly
//! the `β`, `θ` of MODEL §7.1). Jacobians are central finite differences
//! (relative accuracy about 1e-9, limited by round-off in the loads).

use crate::error::{Error, Result};
use crate::flight::dynamics::State;
use crate::flight::integrate::OdeSystem;
use crate::model::aero::Loads;
use crate::model::seed::Seed;
use nalgebra::{Complex, DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3};
use serde::Serialize;

/// The reduced state `(u_B, ω, g_B)`.
pub type Z = SVector<f64, 9>;
/// The equilibrium unknowns `(u_x, u_y, u_z, Ω, β, θ)`.
pub type X = SVector<f64, 6>;

/// The 9-dimensional body-frame system of one seed.
#[derive(Debug, Clone, Copy)]
pub struct Reduced<'a> {
    /// The seed.
    pub seed: &'a Seed,
}

impl OdeSystem<9> for Reduced<'_> {
    type Aux = Loads;
    #[inline]
    fn eval(&self, _t: f64, z: &Z) -> (Z, Loads) {
        let s = self.seed;
        let u = Vector3::new(z[0], z[1], z[2]);
        let w = Vector3::new(z[3], z[4], z[5]);
        let g = Vector3::new(z[6], z[7], z[8]);
        let loads = s.aero.loads(&u, &w, &g);
        let moment = match s.buoyancy_moment(&g) {
            Some(b) => loads.moment + b,
            None => loads.moment,
        };
        // MODEL §15.5: with the fluid's added mass, one solve.
        let (du, dw) = s
            .added_mass_rates(&loads.force, &moment, &u, &w, &g)
            .unwrap_or_else(|| {
                (
                    (loads.force + s.net_weight * g) / s.dyn_mass - w.cross(&u),
                    s.inertia_dyn_inv * (moment - w.cross(&(s.inertia_dyn * w))),
                )
            });
        let dg = -w.cross(&g);
        let mut d = Z::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&du);
        d.fixed_rows_mut::<3>(3).copy_from(&dw);
        d.fixed_rows_mut::<3>(6).copy_from(&dg);
        (d, loads)
    }
    /// Keeps `|g| = 1`.
    fn project(&self, z: &mut Z) {
        let n = (z[6] * z[6] + z[7] * z[7] + z[8] * z[8]).sqrt();
        if n > 0.0 && n.is_finite() {
            for k in 6..9 {
                z[k] /= n;
            }
        }
    }
}

/// The strips' chord Reynolds numbers at an equilibrium (MODEL §15.4).
pub fn reynolds(
    seed: &Seed,
    eq: &Equilibrium,
    units: &crate::config::UnitsConfig,
) -> Option<crate::model::reynolds::Reynolds> {
    let z = z_of(&eq.x);
    let v = |k: usize| Vector3::new(z[k], z[k + 1], z[k + 2]);
    crate::model::reynolds::of(seed, &v(0), &v(3), &v(6), units)
}

/// Gravity in the body frame for coning `beta` and pitch `theta` [rad].
pub fn gravity(beta: f64, theta: f64) -> Vector3<f64> {
    let (sb, cb) = beta.sin_cos();
    let (st, ct) = theta.sin_cos();
    Vector3::new(cb * st, -sb, -cb * ct)
}

/// The least-squares map from a gravity perturbation `δg` to the chart
/// perturbation `(δβ, δθ)` at `(beta, theta)` (the pseudo-inverse of
/// `∂g/∂(β, θ)`).
pub fn gravity_chart_map(beta: f64, theta: f64) -> nalgebra::Matrix2x3<f64> {
    let h = 1e-7;
    let gb = (gravity(beta + h, theta) - gravity(beta - h, theta)) / (2.0 * h);
    let gt = (gravity(beta, theta + h) - gravity(beta, theta - h)) / (2.0 * h);
    let a = nalgebra::Matrix3x2::from_columns(&[gb, gt]);
    (a.transpose() * a)
        .try_inverse()
        .unwrap_or_else(nalgebra::Matrix2::zeros)
        * a.transpose()
}

/// A complex gravity perturbation mapped to `(δβ, δθ)`.
pub fn gravity_to_chart(beta: f64, theta: f64, dg: &[Complex<f64>]) -> [Complex<f64>; 2] {
    let pinv = gravity_chart_map(beta, theta);
    let re = pinv * Vector3::new(dg[0].re, dg[1].re, dg[2].re);
    let im = pinv * Vector3::new(dg[0].im, dg[1].im, dg[2].im);
    [Complex::new(re[0], im[0]), Complex::new(re[1], im[1])]
}

/// The reduced state at the unknowns `x`.
pub fn z_of(x: &X) -> Z {
    let g = gravity(x[4], x[5]);
    let w = -x[3] * g;
    Z::from_column_slice(&[x[0], x[1], x[2], w.x, w.y, w.z, g.x, g.y, g.z])
}

/// Force and moment balance at `x` (the first six rates of the reduced
/// system).
pub fn residual(seed: &Seed, x: &X) -> X {
    let (d, _) = Reduced { seed }.eval(0.0, &z_of(x));
    X::from_column_slice(&d.as_slice()[..6])
}

fn fd_step(v: f64) -> f64 {
    1e-6 * v.abs().max(1.0)
}

/// `∂residual/∂x` by central differences.
pub fn jacobian(seed: &Seed, x: &X) -> SMatrix<f64, 6, 6> {
    let mut j = SMatrix::<f64, 6, 6>::zeros();
    for k in 0..6 {
        let h = fd_step(x[k]);
        let (mut a, mut b) = (*x, *x);
        a[k] += h;
        b[k] -= h;
        j.set_column(k, &((residual(seed, &a) - residual(seed, &b)) / (2.0 * h)));
    }
    j
}

/// A steady autorotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// The unknowns `(u_B, Ω, β, θ)`.
    pub x: X,
    /// `|residual|` at the solution.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Steady flight quantities of an equilibrium (MODEL §7.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quantities {
    /// Descent speed `g · u_B`.
    pub w_d: f64,
    /// Spin about the vertical.
    pub omega: f64,
    /// Tip speed ratio.
    pub lambda: f64,
    /// Coning [deg].
    pub beta_deg: f64,
    /// Pitch [deg].
    pub theta_deg: f64,
    /// Radius of gyration `|ω × u|/|ω|²` [c].
    pub r_gyration: f64,
    /// CG velocity in B.
    pub u_body: [f64; 3],
}

impl Equilibrium {
    /// The flight quantities.
    pub fn quantities(&self, seed: &Seed) -> Quantities {
        let x = &self.x;
        let g = gravity(x[4], x[5]);
        let u = Vector3::new(x[0], x[1], x[2]);
        let w = -x[3] * g;
        let w_d = g.dot(&u);
        // A rotor's coning and pitch are wing 0's (MODEL §14).
        let (beta, theta) = match seed.geometry.rotor.reading_axes() {
            Some(a) => crate::model::rotor::coning_and_pitch(
                &a.column(0).into(),
                &a.column(1).into(),
                &a.column(2).into(),
                &g,
            ),
            None => (x[4], x[5]),
        };
        Quantities {
            w_d,
            omega: x[3],
            lambda: seed.tip_radius * x[3] / w_d,
            beta_deg: beta.to_degrees(),
            theta_deg: theta.to_degrees(),
            r_gyration: w.cross(&u).norm() / w.norm_squared().max(1e-300),
            u_body: [u.x, u.y, u.z],
        }
    }

    /// A lab-frame state on this equilibrium (CG at the origin, span
    /// azimuth arbitrary), to start a simulation from.
    pub fn to_state(&self) -> State {
        let x = &self.x;
        let g = gravity(x[4], x[5]);
        // Rows of the body → lab rotation: two horizontal axes and g (down).
        let mut e1 = Vector3::x() - g * g.x;
        if e1.norm() < 1e-6 {
            e1 = Vector3::y() - g * g.y;
        }
        let e1 = e1.normalize();
        let e2 = g.cross(&e1);
        let r = Matrix3::from_rows(&[e1.transpose(), e2.transpose(), g.transpose()]);
        let q = nalgebra::UnitQuaternion::from_matrix(&r);
        let u = Vector3::new(x[0], x[1], x[2]);
        State {
            x_lab: Vector3::zeros(),
            u_lab: r * u,
            q: [q.w, q.i, q.j, q.k],
            omega_body: -x[3] * g,
        }
    }
}

/// The unknowns read off a flight state (the guess from a simulation).
pub fn x_of_state(state: &State) -> X {
    let r = state.rotation();
    let g = r.transpose() * Vector3::z();
    let u = r.transpose() * state.u_lab;
    let omega = -state.omega_body.dot(&g);
    let beta = (-g.y).clamp(-1.0, 1.0).asin();
    let theta = g.x.atan2(-g.z);
    X::from_column_slice(&[u.x, u.y, u.z, omega, beta, theta])
}

/// A default guess near the thesis seed's autorotation.
pub fn default_guess() -> X {
    let g = gravity(17f64.to_radians(), -17f64.to_radians());
    let u = 2.8 * g;
    X::from_column_slice(&[u.x, u.y, u.z, 3.5, 17f64.to_radians(), -17f64.to_radians()])
}

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newton {
    /// Stop when `|residual| <` this.
    pub tol: f64,
    /// Iteration limit.
    pub max_iter: usize,
}

impl Default for Newton {
    fn default() -> Self {
        Newton {
            tol: 1e-12,
            max_iter: 50,
        }
    }
}

fn is_physical(x: &X) -> bool {
    x.iter().all(|v| v.is_finite()) && x[4].abs() < 1.45 && x[5].abs() < 3.2
}

/// Solves the balance from `guess` by Newton's method with a backtracking
/// line search on `|residual|²`.
pub fn solve(seed: &Seed, guess: &X, opts: &Newton) -> Result<Equilibrium> {
    let mut x = *guess;
    let mut r = residual(seed, &x);
    let mut norm = r.norm();
    if !norm.is_finite() {
        return Err(Error::Numerical(
            "steady: the residual is not finite at the initial guess".into(),
        ));
    }
    for it in 0..opts.max_iter {
        if norm < opts.tol {
            return Ok(Equilibrium {
                x,
                residual: norm,
                iterations: it,
            });
        }
        let j = jacobian(seed, &x);
        let Some(dx) = j.lu().solve(&(-r)) else {
            return Err(Error::Numerical(format!(
                "steady: singular Jacobian after {it} iterations (|residual| = {norm:.3e}); the balance has no isolated solution here"
            )));
        };
        let mut step = 1.0;
        loop {
            let trial = x + dx * step;
            if is_physical(&trial) {
                let rt = residual(seed, &trial);
                let nt = rt.norm();
                if nt.is_finite() && nt <= (1.0 - 1e-4 * step) * norm {
                    x = trial;
                    r = rt;
                    norm = nt;
                    break;
                }
            }
            step *= 0.5;
            if step < 1e-6 {
                // Round-off floor: accept a solution that is as good as it gets.
                if norm < 1e3 * opts.tol {
                    return Ok(Equilibrium {
                        x,
                        residual: norm,
                        iterations: it,
                    });
                }
                return Err(Error::Numerical(format!(
                    "steady: the line search failed after {it} iterations (|residual| = {norm:.3e}); no steady autorotation near this guess"
                )));
            }
        }
    }
    if norm < 1e3 * opts.tol {
        return Ok(Equilibrium {
            x,
            residual: norm,
            iterations: opts.max_iter,
        });
    }
    Err(Error::Numerical(format!(
        "steady: no convergence in {} iterations (|residual| = {norm:.3e})",
        opts.max_iter
    )))
}

/// One oscillation mode (a real eigenvalue or a complex pair).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Real part (growth rate).
    pub re: f64,
    /// Imaginary part (angular frequency), ≥ 0.
    pub im: f64,
    /// Damping ratio `−re/|λ|`.
    pub damping_ratio: f64,
    /// Period `2π/im` (none for a real eigenvalue).
    pub period: Option<f64>,
}

/// A named component of a mode shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Component {
    /// State component (`u_x` … `r`, `beta`, `theta`).
    pub name: &'static str,
    /// Magnitude, normalised so the largest is 1.
    pub magnitude: f64,
    /// Phase [deg] relative to the largest.
    pub phase_deg: f64,
}

/// Linear stability of an equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stability {
    /// The eight non-trivial eigenvalues `[re, im]`, least damped first.
    pub eigenvalues: Vec<[f64; 2]>,
    /// All non-trivial eigenvalues have negative real parts.
    pub stable: bool,
    /// Number of eigenvalues with positive real part.
    pub unstable: usize,
    /// Modes (pairs merged), least damped first.
    pub modes: Vec<Mode>,
    /// The least-damped mode's shape.
    pub least_damped_shape: Vec<Component>,
    /// `|g_Bᵀ A|`: how well the removed trivial mode (conservation of
    /// `|g_B|`) is satisfied by the finite-difference Jacobian.
    pub trivial_mode_check: f64,
}

/// The 9 × 9 Jacobian of the reduced system at `z` (central differences).
pub fn reduced_jacobian(seed: &Seed, z: &Z) -> SMatrix<f64, 9, 9> {
    let sys = Reduced { seed };
    let mut a = SMatrix::<f64, 9, 9>::zeros();
    for k in 0..9 {
        let h = fd_step(z[k]);
        let (mut p, mut m) = (*z, *z);
        p[k] += h;
        m[k] -= h;
        a.set_column(
            k,
            &((sys.eval(0.0, &p).0 - sys.eval(0.0, &m).0) / (2.0 * h)),
        );
    }
    a
}

/// An orthonormal basis (9 × 8) of the states with `δg ⊥ g`, the invariant
/// subspace left once the conserved `|g|` is factored out.
fn tangent_basis(g: &Vector3<f64>) -> SMatrix<f64, 9, 8> {
    let g = g.normalize();
    let a = if g.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (a - g * g.dot(&a)).normalize();
    let e2 = g.cross(&e1);
    let mut p = SMatrix::<f64, 9, 8>::zeros();
    for k in 0..6 {
        p[(k, k)] = 1.0;
    }
    for k in 0..3 {
        p[(6 + k, 6)] = e1[k];
        p[(6 + k, 7)] = e2[k];
    }
    p
}

/// The Jacobian restricted to the tangent space (8 × 8) and the basis.
pub fn restricted_jacobian(
    seed: &Seed,
    eq: &Equilibrium,
) -> (SMatrix<f64, 8, 8>, SMatrix<f64, 9, 8>, f64) {
    let z = z_of(&eq.x);
    let a = reduced_jacobian(seed, &z);
    let g = Vector3::new(z[6], z[7], z[8]);
    let p = tangent_basis(&g);
    // ℓ = (0, 0, g) is a left null vector of A: d(g·δg)/dt = 0.
    let mut l = SVector::<f64, 9>::zeros();
    for k in 0..3 {
        l[6 + k] = g[k];
    }
    let check = (l.transpose() * a).norm() / a.norm().max(1e-300);
    (p.transpose() * a * p, p, check)
}

/// Eigenvalues, modes and the least-damped mode shape.
pub fn stability(seed: &Seed, eq: &Equilibrium) -> Stability {
    let (jt, p, check) = restricted_jacobian(seed, eq);
    let mut ev: Vec<Complex<f64>> = jt.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    let unstable = ev.iter().filter(|e| e.re > 0.0).count();
    let mut modes: Vec<Mode> = ev
        .iter()
        .filter(|e| e.im >= 0.0)
        .map(|e| {
            let mag = e.norm();
            Mode {
                re: e.re,
                im: e.im,
                damping_ratio: if mag > 0.0 { -e.re / mag } else { 0.0 },
                period: (e.im > 1e-9).then(|| std::f64::consts::TAU / e.im),
            }
        })
        .collect();
    modes.sort_by(|a, b| b.re.total_cmp(&a.re));
    let shape = modes
        .first()
        .map(|m| mode_shape(&jt, &p, eq, Complex::new(m.re, m.im)))
        .unwrap_or_default();
    Stability {
        eigenvalues: ev.iter().map(|e| [e.re, e.im]).collect(),
        stable: unstable == 0 && ev.iter().all(|e| e.re < 0.0),
        unstable,
        modes,
        least_damped_shape: shape,
        trivial_mode_check: check,
    }
}

/// The eigenvector of the eigenvalue nearest `lambda`, as a perturbation
/// of the 9-component reduced state `(u_B, ω, g_B)` (tangent to `|g| = 1`),
/// by inverse iteration on the restricted Jacobian. Normalised to unit norm.
pub fn eigenvector(seed: &Seed, eq: &Equilibrium, lambda: Complex<f64>) -> Vec<Complex<f64>> {
    let (jt, p, _) = restricted_jacobian(seed, eq);
    full_eigenvector(&jt, &p, lambda)
}

fn full_eigenvector(
    jt: &SMatrix<f64, 8, 8>,
    p: &SMatrix<f64, 9, 8>,
    lambda: Complex<f64>,
) -> Vec<Complex<f64>> {
    let n = 8;
    let shift = lambda + Complex::new(1e-9 * lambda.norm().max(1.0), 1e-9);
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        let v = Complex::new(jt[(i, j)], 0.0);
        if i == j {
            v - shift
        } else {
            v
        }
    });
    let lu = m.lu();
    let mut v = DVector::<Complex<f64>>::from_element(n, Complex::new(1.0, 0.3));
    for _ in 0..8 {
        let Some(next) = lu.solve(&v) else { break };
        let norm = next.norm();
        if norm == 0.0 || !norm.is_finite() {
            break;
        }
        v = next / Complex::new(norm, 0.0);
    }
    (0..9)
        .map(|i| (0..n).map(|k| v[k] * p[(i, k)]).sum())
        .collect()
}

/// The eigenvector of `lambda` in named components: `δu_B`, `δω` and the
/// gravity perturbation as `δβ`, `δθ`.
fn mode_shape(
    jt: &SMatrix<f64, 8, 8>,
    p: &SMatrix<f64, 9, 8>,
    eq: &Equilibrium,
    lambda: Complex<f64>,
) -> Vec<Component> {
    // δg → (δβ, δθ) by least squares.
    let full = full_eigenvector(jt, p, lambda);
    let [db, dt] = gravity_to_chart(eq.x[4], eq.x[5], &full[6..9]);
    let names = ["u_x", "u_y", "u_z", "p", "q", "r", "beta", "theta"];
    let mut comps: Vec<Complex<f64>> = full[..6].to_vec();
    comps.push(db);
    comps.push(dt);
    let (imax, _) = comps
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
        .unwrap_or((0, &Complex::new(1.0, 0.0)));
    let reference = comps[imax];
    let scale = reference.norm().max(1e-300);
    names
        .iter()
        .zip(&comps)
        .map(|(&name, c)| Component {
            name,
            magnitude: c.norm() / scale,
            phase_deg: (c.arg() - reference.arg()).to_degrees(),
        })
        .collect()
}

/// The guess from a short simulation of the configured case: its state at
/// `t_guess` (or where it stopped).
pub fn guess_from_simulation(seed: &Seed, cfg: &crate::config::Config, t_guess: f64) -> Result<X> {
    let mut c = cfg.clone();
    c.integrator.t_end = t_guess.min(cfg.integrator.t_end.max(t_guess));
    c.analysis.stop_when_steady = true;
    let r = crate::flight::sim::simulate(seed, &c, &mut crate::flight::sim::NoObserver)?;
    Ok(x_of_state(&r.final_state))
}

/// Whether an equilibrium is the upright autorotation a seed falls in:
/// spinning the right way (`Ω > 0`) with the nut below the wing
/// (`|θ| < 90°`), not the mirrored, upside-down branch the flat-plate
/// symmetry of the polar also allows.
pub fn is_upright(q: &Quantities) -> bool {
    q.omega > 0.0 && q.theta_deg.abs() < 90.0
}

/// Solves from the simulation guess, falling back to the default guess;
/// an upright equilibrium is preferred to a mirrored one when both guesses
/// converge.
pub fn solve_case(seed: &Seed, cfg: &crate::config::Config, t_guess: f64) -> Result<Equilibrium> {
    let opts = Newton::default();
    let first = guess_from_simulation(seed, cfg, t_guess).and_then(|g| solve(seed, &g, &opts));
    match first {
        Ok(eq) if is_upright(&eq.quantities(seed)) => Ok(eq),
        Ok(eq) => Ok(solve(seed, &default_guess(), &opts)
            .ok()
            .filter(|e| is_upright(&e.quantities(seed)))
            .unwrap_or(eq)),
        Err(e1) => solve(seed, &default_guess(), &opts).map_err(|e2| {
            Error::Numerical(format!(
                "no steady autorotation found: from the simulated state, {e1}; from the default guess, {e2}"
            ))
        }),
    }
}

/// Everything `samara steady` reports.
#[derive(Debug, Clone, Serialize)]
pub struct SteadyReport {
    /// The steady flight quantities (`w_d`, `omega`, `lambda`, `beta_deg`,
    /// `theta_deg`, `r_gyration`, `u_body` at the top level of the JSON).
    #[serde(flatten)]
    pub steady: Quantities,
    /// `|residual|`.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Linear stability.
    pub stable: bool,
    /// Non-trivial eigenvalues `[re, im]`, least damped first.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Modes, least damped first.
    pub modes: Vec<Mode>,
    /// Least-damped mode shape.
    pub least_damped_shape: Vec<Component>,
    /// Check of the removed trivial mode.
    pub trivial_mode_check: f64,
    /// The equilibrium on the groups free of the reference length (MODEL
    /// §11.8).
    pub groups: crate::flight::output::LengthFree,
    /// Whether it is the upright autorotation ([`is_upright`]).
    pub upright: bool,
}

impl SteadyReport {
    /// Assembles the report of an equilibrium.
    pub fn new(seed: &Seed, eq: &Equilibrium) -> SteadyReport {
        let st = stability(seed, eq);
        let q = eq.quantities(seed);
        let groups = crate::flight::output::LengthFree::of(
            seed,
            q.w_d,
            q.omega,
            q.lambda,
            q.beta_deg,
            q.theta_deg,
        );
        SteadyReport {
            groups,
            upright: is_upright(&q),
            steady: q,
            residual: eq.residual,
            iterations: eq.iterations,
            stable: st.stable,
            eigenvalues: st.eigenvalues,
            modes: st.modes,
            least_damped_shape: st.least_damped_shape,
            trivial_mode_check: st.trivial_mode_check,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trip() {
        let x = default_guess();
        let eq = Equilibrium {
            x,
            residual: 0.0,
            iterations: 0,
        };
        let back = x_of_state(&eq.to_state());
        assert!((back - x).norm() < 1e-12, "{back} vs {x}");
    }
}
