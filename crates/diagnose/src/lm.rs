//! Bounded Levenberg-Marquardt least squares with a forward-difference Jacobian.
//!
//! Minimises `S(x) = sum_i r_i(x)^2` over a box `lower <= x <= upper`. Each step solves
//! `(J^T J + lambda diag(J^T J)) delta = -J^T r` (Marquardt's scaling), projects `x + delta` onto
//! the box, and keeps it when `S` falls (then `lambda /= 3`), else `lambda *= 4`. Written here
//! rather than taken from a crate: the `levenberg-marquardt` crate has no bounds and needs
//! nalgebra, argmin has no bounded LM; the systems here have at most a dozen unknowns, so a
//! dense Cholesky is all the linear algebra needed, and it builds for wasm32 as it is.
//!
//! At the optimum, the covariance of the parameters is `s^2 (J^T J)^-1` with
//! `s^2 = S / (n - p)` (Gauss-Newton; it assumes independent residuals, so with correlated
//! residuals, as neighbouring pressure cells are, it is a lower bound).

use serde::Serialize;

use crate::error::DiagnoseError;

/// Settings of [`minimise`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmOptions {
    /// Most Jacobian evaluations.
    pub max_iterations: usize,
    /// Stop when a kept step lowers `S` by less than this fraction.
    pub relative_tolerance: f64,
    /// Starting damping `lambda`.
    pub initial_lambda: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            max_iterations: 20,
            relative_tolerance: 1e-3,
            initial_lambda: 1e-2,
        }
    }
}

/// One unknown: its box and the forward-difference step (in its own units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unknown {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Forward-difference step (taken backwards at the upper bound).
    pub step: f64,
}

/// The result of [`minimise`].
#[derive(Clone, Debug, PartialEq)]
pub struct LmFit {
    /// Parameters at the optimum.
    pub x: Vec<f64>,
    /// Sum of squared residuals there.
    pub sum_squares: f64,
    /// Number of residuals.
    pub residuals: usize,
    /// Standard errors `sqrt(diag(s^2 (J^T J)^-1))`; NaN for all when `J^T J` is singular or
    /// its scaled condition number exceeds [`MAX_CONDITION`], or without spare residuals.
    pub standard_error: Vec<f64>,
    /// Why the standard errors are NaN, when they are.
    pub standard_error_note: Option<String>,
    /// Jacobian evaluations made.
    pub iterations: usize,
    /// Residual evaluations made.
    pub evaluations: usize,
    /// Whether the stop is a convergence ([`LmStop`]).
    pub converged: bool,
    /// Why the optimiser stopped.
    pub stop: LmStop,
}

/// Solves the symmetric positive definite `a x = b` (`a` row-major `n x n`) by Cholesky; `None`
/// when `a` is not positive definite.
fn cholesky_solve(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    let mut y = vec![0.0; n];
    for i in 0..n {
        let s = (0..i).fold(b[i], |s, k| s - l[i * n + k] * y[k]);
        y[i] = s / l[i * n + i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s = (i + 1..n).fold(y[i], |s, k| s - l[k * n + i] * x[k]);
        x[i] = s / l[i * n + i];
    }
    Some(x)
}

fn sum_squares(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// `J^T J` (row-major `p x p`) and `J^T r` of a column-major Jacobian (`p` columns of `n`).
fn normal_equations(jac: &[Vec<f64>], r: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let p = jac.len();
    let mut jtj = vec![0.0; p * p];
    for a in 0..p {
        for b in 0..=a {
            let v: f64 = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
            jtj[a * p + b] = v;
            jtj[b * p + a] = v;
        }
    }
    let jtr = jac
        .iter()
        .map(|col| col.iter().zip(r).map(|(x, y)| x * y).sum())
        .collect();
    (jtj, jtr)
}

/// Residuals of `f` at each of `points`, in order: in parallel on native targets (rayon), one
/// after the other in wasm. `f` is deterministic, so the result does not depend on which.
fn evaluate_all<F>(f: &F, points: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, DiagnoseError>
where
    F: Fn(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError> + Sync,
{
    let one = |x: &Vec<f64>| {
        let mut r = Vec::new();
        f(x, &mut r).map(|()| r)
    };
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        points.par_iter().map(one).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        points.iter().map(one).collect()
    }
}

/// The forward-difference points about `x` (taken backwards at an upper bound) and their steps.
fn difference_points(unknowns: &[Unknown], x: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| {
            let h = if x[j] + u.step <= u.upper {
                u.step
            } else {
                -u.step
            };
            let mut xh = x.to_vec();
            xh[j] += h;
            (xh, h)
        })
        .unzip()
}

/// Jacobian columns from the residuals `rh` at the difference points of [`difference_points`].
fn columns(r: &[f64], rh: &[Vec<f64>], steps: &[f64]) -> Result<Vec<Vec<f64>>, DiagnoseError> {
    rh.iter()
        .zip(steps)
        .map(|(rh, h)| {
            if rh.len() != r.len() {
                return Err(DiagnoseError::Fit {
                    reason: format!("residual count changed from {} to {}", r.len(), rh.len()),
                });
            }
            Ok(rh.iter().zip(r).map(|(a, b)| (a - b) / h).collect())
        })
        .collect()
}

/// The residuals of `f` at `x`, counting the evaluation.
fn residuals_at<F>(f: &F, x: &[f64], evaluations: &mut usize) -> Result<Vec<f64>, DiagnoseError>
where
    F: Fn(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError> + Sync,
{
    let mut r = Vec::new();
    f(x, &mut r)?;
    *evaluations += 1;
    Ok(r)
}

/// Steps smaller than this fraction of every unknown's difference step are below what the
/// forward-difference Jacobian resolves: the fit has converged.
const STEP_RESOLUTION: f64 = 0.1;

/// The forward-difference Jacobian columns at `x` (residuals `r` there), counting the
/// evaluations.
fn jacobian_at<F>(
    f: &F,
    unknowns: &[Unknown],
    x: &[f64],
    r: &[f64],
    evaluations: &mut usize,
) -> Result<Vec<Vec<f64>>, DiagnoseError>
where
    F: Fn(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError> + Sync,
{
    let (points, steps) = difference_points(unknowns, x);
    let rh = evaluate_all(f, &points)?;
    *evaluations += rh.len();
    columns(r, &rh, &steps)
}

/// `J^T J` with `lambda` times its diagonal (at least 1e-12) added: Marquardt's scaled
/// damping of the `p x p` normal matrix.
fn damped(jtj: &[f64], p: usize, lambda: f64) -> Vec<f64> {
    let mut a = jtj.to_vec();
    for i in 0..p {
        a[i * p + i] += lambda * jtj[i * p + i].max(1e-12);
    }
    a
}

/// Whether the step from `x` to `xt` moves some unknown by more than its resolution
/// (`STEP_RESOLUTION` of its difference step).
fn resolved(xt: &[f64], x: &[f64], unknowns: &[Unknown]) -> bool {
    xt.iter()
        .zip(x)
        .zip(unknowns)
        .any(|((a, b), u)| (a - b).abs() > STEP_RESOLUTION * u.step)
}

/// Eigenvalues of the symmetric `p x p` row-major `a` by cyclic Jacobi rotations (a dozen
/// sweeps reach machine precision for the few dozen unknowns fitted here).
fn symmetric_eigenvalues(a: &[f64], p: usize) -> Vec<f64> {
    let mut m = a.to_vec();
    for _ in 0..50 {
        let off: f64 = (0..p)
            .flat_map(|i| (0..p).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * p + j] * m[i * p + j])
            .sum();
        let diag: f64 = (0..p).map(|i| m[i * p + i] * m[i * p + i]).sum();
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for i in 0..p {
            for j in i + 1..p {
                let aij = m[i * p + j];
                if aij == 0.0 {
                    continue;
                }
                let theta = (m[j * p + j] - m[i * p + i]) / (2.0 * aij);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..p {
                    let (mki, mkj) = (m[k * p + i], m[k * p + j]);
                    m[k * p + i] = c * mki - s * mkj;
                    m[k * p + j] = s * mki + c * mkj;
                }
                for k in 0..p {
                    let (mik, mjk) = (m[i * p + k], m[j * p + k]);
                    m[i * p + k] = c * mik - s * mjk;
                    m[j * p + k] = s * mik + c * mjk;
                }
            }
        }
    }
    (0..p).map(|i| m[i * p + i]).collect()
}

/// The condition number of `jtj` scaled to unit diagonal (infinite with a zero column).
fn scaled_condition(jtj: &[f64], p: usize) -> f64 {
    let d: Vec<f64> = (0..p).map(|i| jtj[i * p + i]).collect();
    if d.iter().any(|v| v.is_nan() || *v <= 0.0 || v.is_infinite()) {
        return f64::INFINITY;
    }
    let scaled: Vec<f64> = (0..p * p)
        .map(|k| jtj[k] / (d[k / p] * d[k % p]).sqrt())
        .collect();
    let eig = symmetric_eigenvalues(&scaled, p);
    let max = eig.iter().copied().fold(0.0, f64::max);
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

/// Standard errors of the `p` unknowns, `sqrt(s^2 (J^T J)^-1_ii)` with `s^2 = S / (n - p)`
/// at the optimum (`cost` = S over the `r.len()` residuals); all NaN, with the reason,
/// without spare residuals or when the scaled `J^T J` is singular or worse conditioned than
/// [`MAX_CONDITION`] (some parameters are then not separately determined by the data).
fn standard_errors(
    jacobian: &[Vec<f64>],
    r: &[f64],
    cost: f64,
    p: usize,
) -> (Vec<f64>, Option<String>) {
    let n = r.len();
    if p == 0 {
        return (Vec::new(), None);
    }
    if n <= p {
        let why = format!("{n} residuals for {p} unknowns leave no degrees of freedom");
        return (vec![f64::NAN; p], Some(why));
    }
    let (jtj, _) = normal_equations(jacobian, r);
    let condition = scaled_condition(&jtj, p);
    if condition.is_nan() || condition > MAX_CONDITION {
        let why = format!(
            "J^T J is too ill-conditioned for standard errors (scaled condition number {condition:.3e} > {MAX_CONDITION:.0e}): some parameters are not separately determined by the data"
        );
        return (vec![f64::NAN; p], Some(why));
    }
    let s2 = cost / (n - p) as f64;
    let se = (0..p)
        .map(|i| {
            let mut e = vec![0.0; p];
            e[i] = 1.0;
            cholesky_solve(&jtj, &e)
                .and_then(|col| col.get(i).copied())
                .map_or(f64::NAN, |v| (s2 * v).sqrt())
        })
        .collect();
    (se, None)
}

/// Why [`minimise`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LmStop {
    /// The last kept step lowered `S` by less than the relative tolerance and the
    /// Gauss-Newton model at the new point predicts less than that again (converged).
    SmallGain,
    /// The proposed step moves no unknown by more than a tenth of its difference step: the
    /// Jacobian cannot see finer (converged).
    StepBelowResolution,
    /// No damping up to `lambda = 1e8` gives a step that lowers `S` (converged when the
    /// Gauss-Newton model predicts no gain either).
    NoDescent,
    /// `max_iterations` Jacobians were used with `S` still falling (not converged).
    IterationLimit,
    /// Nothing to fit (converged).
    NoUnknowns,
}

impl LmStop {
    /// One line for a report.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Self::SmallGain => "the sum of squares stopped falling (relative tolerance reached)",
            Self::StepBelowResolution => "the step fell below the difference steps",
            Self::NoDescent => "no damped step lowers the sum of squares",
            Self::IterationLimit => "the iteration limit was reached while the fit still improved",
            Self::NoUnknowns => "no unknowns to fit",
        }
    }
}

/// The largest condition number of the scaled normal matrix
/// `D^-1/2 J^T J D^-1/2` (`D` its diagonal) at which standard errors are reported.
pub const MAX_CONDITION: f64 = 1e10;

/// Relative fall of `S` that the Gauss-Newton model predicts for its undamped step from `x`,
/// projected onto the box: `-(2 g.d + d^T J^T J d) / S` with `g = J^T r`.
fn predicted_gain(jtj: &[f64], jtr: &[f64], x: &[f64], unknowns: &[Unknown], cost: f64) -> f64 {
    let p = jtr.len();
    let minus_g: Vec<f64> = jtr.iter().map(|v| -v).collect();
    let Some(delta) = cholesky_solve(&damped(jtj, p, 1e-9), &minus_g) else {
        return f64::INFINITY;
    };
    let d: Vec<f64> = x
        .iter()
        .zip(&delta)
        .zip(unknowns)
        .map(|((a, dl), u)| (a + dl).clamp(u.lower, u.upper) - a)
        .collect();
    let linear: f64 = jtr.iter().zip(&d).map(|(g, v)| g * v).sum();
    let quadratic: f64 = (0..p)
        .map(|a| d[a] * (0..p).map(|b| jtj[a * p + b] * d[b]).sum::<f64>())
        .sum();
    (-(2.0 * linear + quadratic) / cost.max(f64::MIN_POSITIVE)).max(0.0)
}

/// Minimises the sum of squares of `f`'s residuals from `x0` within `unknowns`' boxes.
///
/// `f(x, out)` fills `out` with the residuals at `x` (always the same count). Stops (see
/// [`LmStop`]) when a kept step lowers `S` by less than `options.relative_tolerance` and the
/// Gauss-Newton model at the new point predicts less than that too (a small gain alone can be
/// a slow crawl far from the optimum), when the proposed step is below a tenth of every
/// difference step, when no damping lowers `S`, or after `options.max_iterations` Jacobians;
/// [`LmFit::converged`] says which of these is convergence. Every evaluation order is fixed,
/// so the path is the same on every target and thread count.
///
/// # Errors
/// [`DiagnoseError::Fit`] when `x0` does not match `unknowns` or the residual count changes;
/// the errors of `f`.
pub fn minimise<F>(
    f: F,
    x0: &[f64],
    unknowns: &[Unknown],
    options: &LmOptions,
) -> Result<LmFit, DiagnoseError>
where
    F: Fn(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError> + Sync,
{
    let p = unknowns.len();
    if x0.len() != p {
        return Err(DiagnoseError::Fit {
            reason: format!("{} start values for {p} unknowns", x0.len()),
        });
    }
    let clamp = |x: &mut [f64]| {
        for (v, u) in x.iter_mut().zip(unknowns) {
            *v = v.clamp(u.lower, u.upper);
        }
    };
    let mut x = x0.to_vec();
    clamp(&mut x);
    let mut evaluations = 0;
    let mut iterations = 0;
    let mut r = residuals_at(&f, &x, &mut evaluations)?;
    let n = r.len();
    let mut cost = sum_squares(&r);
    let mut lambda = options.initial_lambda;
    // The relative fall of S at the last kept step.
    let mut last_gain = f64::INFINITY;
    // The Jacobian at x when known, and the predicted gain there.
    let mut jac = None;
    let mut predicted = f64::INFINITY;
    let stop = loop {
        if p == 0 {
            break LmStop::NoUnknowns;
        }
        if iterations >= options.max_iterations {
            break LmStop::IterationLimit;
        }
        iterations += 1;
        let jacobian = jacobian_at(&f, unknowns, &x, &r, &mut evaluations)?;
        let (jtj, jtr) = normal_equations(&jacobian, &r);
        predicted = predicted_gain(&jtj, &jtr, &x, unknowns, cost);
        if last_gain < options.relative_tolerance && predicted < options.relative_tolerance {
            jac = Some(jacobian);
            break LmStop::SmallGain;
        }
        let minus_g: Vec<f64> = jtr.iter().map(|v| -v).collect();
        // Damping loop at this Jacobian: until a step lowers S.
        let mut outcome = None;
        while lambda <= 1e8 {
            let Some(delta) = cholesky_solve(&damped(&jtj, p, lambda), &minus_g) else {
                lambda *= 4.0;
                continue;
            };
            let mut xt: Vec<f64> = x.iter().zip(&delta).map(|(a, d)| a + d).collect();
            clamp(&mut xt);
            if !resolved(&xt, &x, unknowns) {
                outcome = Some(Err(LmStop::StepBelowResolution));
                break;
            }
            let trial_r = residuals_at(&f, &xt, &mut evaluations)?;
            if trial_r.len() != n {
                return Err(DiagnoseError::Fit {
                    reason: format!("residual count changed from {n} to {}", trial_r.len()),
                });
            }
            let trial_cost = sum_squares(&trial_r);
            if trial_cost < cost {
                last_gain = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
                lambda = (lambda / 3.0).max(1e-9);
                outcome = Some(Ok((xt, trial_r, trial_cost)));
                break;
            }
            lambda *= 4.0;
        }
        match outcome {
            Some(Ok((xt, trial_r, trial_cost))) => {
                x = xt;
                r = trial_r;
                cost = trial_cost;
            }
            Some(Err(why)) => {
                // x has not moved: this Jacobian is the one at the optimum.
                jac = Some(jacobian);
                break why;
            }
            None => {
                jac = Some(jacobian);
                break LmStop::NoDescent;
            }
        }
    };
    let converged = match stop {
        LmStop::SmallGain | LmStop::StepBelowResolution | LmStop::NoUnknowns => true,
        LmStop::NoDescent => predicted < options.relative_tolerance,
        LmStop::IterationLimit => false,
    };
    // Uncertainty from the Jacobian at the optimum (computed if the last step moved x).
    let jacobian = match jac {
        Some(j) => j,
        None if p > 0 => jacobian_at(&f, unknowns, &x, &r, &mut evaluations)?,
        None => Vec::new(),
    };
    let (standard_error, standard_error_note) = standard_errors(&jacobian, &r, cost, p);
    Ok(LmFit {
        x,
        sum_squares: cost,
        residuals: n,
        standard_error,
        standard_error_note,
        iterations,
        evaluations,
        converged,
        stop,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exponential decay `y = a exp(-b t)` from exact data: the fit recovers (a, b) to 1e-6
    /// (the forward-difference step 1e-7 limits the Jacobian, not the optimum: the residuals
    /// vanish there).
    #[test]
    fn recovers_exponential_decay() {
        let t: Vec<f64> = (0..40).map(|i| i as f64 * 0.1).collect();
        let (a, b) = (2.5, 0.7);
        let y: Vec<f64> = t.iter().map(|t| a * libm::exp(-b * t)).collect();
        let fit = minimise(
            |x, out| {
                out.clear();
                out.extend(
                    t.iter()
                        .zip(&y)
                        .map(|(t, y)| x[0] * libm::exp(-x[1] * t) - y),
                );
                Ok(())
            },
            &[1.0, 0.1],
            &[
                Unknown {
                    lower: 0.0,
                    upper: 10.0,
                    step: 1e-7,
                },
                Unknown {
                    lower: 0.0,
                    upper: 5.0,
                    step: 1e-7,
                },
            ],
            &LmOptions {
                max_iterations: 100,
                relative_tolerance: 1e-14,
                ..LmOptions::default()
            },
        )
        .unwrap();
        assert!(
            (fit.x[0] - a).abs() < 1e-6 && (fit.x[1] - b).abs() < 1e-6,
            "{:?}",
            fit.x
        );
        assert!(fit.converged, "{:?}", fit.stop);
    }

    fn rosenbrock(x: &[f64], out: &mut Vec<f64>) -> Result<(), DiagnoseError> {
        out.clear();
        out.extend([10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
        Ok(())
    }

    fn free(step: f64) -> Unknown {
        Unknown {
            lower: -10.0,
            upper: 10.0,
            step,
        }
    }

    /// Rosenbrock's valley from (-1.2, 1): cut short after two Jacobians the fit is still far
    /// from (1, 1) and says so; given room it reaches (1, 1) and says it converged.
    #[test]
    fn a_fit_cut_short_is_not_called_converged() {
        let unknowns = [free(1e-7), free(1e-7)];
        let short = LmOptions {
            max_iterations: 2,
            ..LmOptions::default()
        };
        let fit = minimise(rosenbrock, &[-1.2, 1.0], &unknowns, &short).unwrap();
        assert!(!fit.converged);
        assert_eq!(fit.stop, LmStop::IterationLimit);
        assert!((fit.x[0] - 1.0).abs() > 0.1, "{:?}", fit.x);
        let long = LmOptions {
            max_iterations: 200,
            relative_tolerance: 1e-10,
            ..LmOptions::default()
        };
        let fit = minimise(rosenbrock, &[-1.2, 1.0], &unknowns, &long).unwrap();
        assert!(fit.converged, "{:?} at {:?}", fit.stop, fit.x);
        assert!(
            (fit.x[0] - 1.0).abs() < 1e-4 && (fit.x[1] - 1.0).abs() < 1e-4,
            "{:?}",
            fit.x
        );
    }

    /// A tiny relative gain alone does not stop the fit while the Gauss-Newton model still
    /// predicts a large one: a tolerance of 0.5 (any step gaining less than half stops the
    /// old rule at once) still walks Rosenbrock's valley to (1, 1).
    #[test]
    fn a_slow_step_with_more_predicted_keeps_going() {
        let unknowns = [free(1e-7), free(1e-7)];
        let options = LmOptions {
            max_iterations: 200,
            relative_tolerance: 0.5,
            ..LmOptions::default()
        };
        let fit = minimise(rosenbrock, &[-1.2, 1.0], &unknowns, &options).unwrap();
        assert!(
            fit.sum_squares < 1e-6,
            "S = {} at {:?}",
            fit.sum_squares,
            fit.x
        );
    }

    /// Two parameters that enter only as their sum cannot be told apart: no standard errors,
    /// and a note that says why.
    #[test]
    fn standard_errors_are_withheld_for_parameters_the_data_cannot_separate() {
        let t: Vec<f64> = (0..20).map(f64::from).collect();
        let fit = minimise(
            |x, out| {
                out.clear();
                out.extend(
                    t.iter()
                        .map(|t| (x[0] + x[1]) * t - 3.0 * t + 0.01 * (t % 3.0 - 1.0)),
                );
                Ok(())
            },
            &[0.5, 0.5],
            &[free(1e-6), free(1e-6)],
            &LmOptions::default(),
        )
        .unwrap();
        assert!((fit.x[0] + fit.x[1] - 3.0).abs() < 1e-3, "{:?}", fit.x);
        assert!(fit.standard_error.iter().all(|v| v.is_nan()));
        let note = fit.standard_error_note.unwrap_or_default();
        assert!(note.contains("ill-conditioned"), "{note}");
    }

    /// The scaled condition number: 1 for orthogonal columns, the eigenvalue ratio otherwise.
    #[test]
    fn scaled_condition_of_known_matrices() {
        assert!((scaled_condition(&[4.0, 0.0, 0.0, 9.0], 2) - 1.0).abs() < 1e-12);
        // Unit diagonal, off-diagonal 0.5: eigenvalues 1.5 and 0.5.
        assert!((scaled_condition(&[1.0, 0.5, 0.5, 1.0], 2) - 3.0).abs() < 1e-12);
        assert!(scaled_condition(&[1.0, 1.0, 1.0, 1.0], 2) > MAX_CONDITION);
        let eig = symmetric_eigenvalues(&[2.0, 1.0, 0.0, 1.0, 2.0, 1.0, 0.0, 1.0, 2.0], 3);
        let mut eig = eig;
        eig.sort_by(f64::total_cmp);
        let s2 = std::f64::consts::SQRT_2;
        for (got, want) in eig.iter().zip([2.0 - s2, 2.0, 2.0 + s2]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    /// A bound that excludes the unconstrained optimum holds the parameter at the bound.
    #[test]
    fn respects_bounds() {
        let fit = minimise(
            |x, out| {
                out.clear();
                out.extend([x[0] - 3.0, 0.5 * (x[0] - 3.0)]);
                Ok(())
            },
            &[0.0],
            &[Unknown {
                lower: -1.0,
                upper: 1.0,
                step: 1e-6,
            }],
            &LmOptions::default(),
        )
        .unwrap();
        assert_eq!(fit.x, vec![1.0]);
    }

    /// Linear regression y = m t + q with Gaussian-like deterministic noise: the standard error
    /// of the slope matches the textbook `s / sqrt(sum (t - mean)^2)` to 1e-6 relative (the
    /// model is linear, so the forward-difference Jacobian is exact up to rounding).
    #[test]
    fn standard_error_of_a_straight_line() {
        let t: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let noise: Vec<f64> = (0..50)
            .map(|i| ((i * 7919) % 13) as f64 / 13.0 - 0.5)
            .collect();
        let y: Vec<f64> = t
            .iter()
            .zip(&noise)
            .map(|(t, e)| 0.3 * t + 2.0 + e)
            .collect();
        let fit = minimise(
            |x, out| {
                out.clear();
                out.extend(t.iter().zip(&y).map(|(t, y)| x[0] * t + x[1] - y));
                Ok(())
            },
            &[0.0, 0.0],
            &[
                Unknown {
                    lower: -10.0,
                    upper: 10.0,
                    step: 1e-3,
                },
                Unknown {
                    lower: -10.0,
                    upper: 10.0,
                    step: 1e-3,
                },
            ],
            &LmOptions {
                max_iterations: 50,
                relative_tolerance: 1e-15,
                ..LmOptions::default()
            },
        )
        .unwrap();
        let mean = t.iter().sum::<f64>() / 50.0;
        let sxx: f64 = t.iter().map(|t| (t - mean).powi(2)).sum();
        let s = (fit.sum_squares / 48.0).sqrt();
        let expected = s / sxx.sqrt();
        assert!(
            ((fit.standard_error[0] - expected) / expected).abs() < 1e-6,
            "{} vs {expected}",
            fit.standard_error[0]
        );
    }
}
