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
    /// Standard errors `sqrt(diag(s^2 (J^T J)^-1))` (NaN where `J^T J` is singular).
    pub standard_error: Vec<f64>,
    /// Jacobian evaluations made.
    pub iterations: usize,
    /// Residual evaluations made.
    pub evaluations: usize,
}

/// Solves the symmetric positive definite `a x = b` (`a` row-major `n x n`) by Cholesky; `None`
/// when `a` is not positive definite.
pub(crate) fn cholesky_solve(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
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

/// Whether residuals are evaluated in parallel (then the Jacobian at a trial point is computed
/// together with the trial, and thrown away if the step is rejected).
fn parallel() -> bool {
    #[cfg(not(target_arch = "wasm32"))]
    {
        rayon::current_num_threads() > 1
    }
    #[cfg(target_arch = "wasm32")]
    {
        false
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

/// Jacobian columns (one per unknown, one entry per residual).
type Columns = Vec<Vec<f64>>;

/// Residuals at `x` and, when `with_jacobian`, the forward-difference Jacobian there, evaluated
/// together ([`evaluate_all`]); `evaluations` counts them.
fn evaluate_at<F>(
    f: &F,
    unknowns: &[Unknown],
    x: &[f64],
    with_jacobian: bool,
    evaluations: &mut usize,
) -> Result<(Vec<f64>, Option<Columns>), DiagnoseError>
where
    F: Fn(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError> + Sync,
{
    let (mut points, steps) = difference_points(unknowns, x);
    if !with_jacobian {
        points.clear();
    }
    points.insert(0, x.to_vec());
    let mut all = evaluate_all(f, &points)?;
    *evaluations += all.len();
    let r = all.remove(0);
    let jacobian = if with_jacobian {
        Some(columns(&r, &all, &steps)?)
    } else {
        None
    };
    Ok((r, jacobian))
}

/// Steps smaller than this fraction of every unknown's difference step are below what the
/// forward-difference Jacobian resolves: the fit has converged.
const STEP_RESOLUTION: f64 = 0.1;

/// Minimises the sum of squares of `f`'s residuals from `x0` within `unknowns`' boxes.
///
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

/// Standard errors of the `p` unknowns, `sqrt(s^2 (J^T J)^-1_ii)` with `s^2 = S / (n - p)`
/// at the optimum (`cost` = S over the `r.len()` residuals); NaN without spare residuals or
/// for a singular `J^T J`.
fn standard_errors(jacobian: &[Vec<f64>], r: &[f64], cost: f64, p: usize) -> Vec<f64> {
    let n = r.len();
    if !(p > 0 && n > p) {
        return vec![f64::NAN; p];
    }
    let (jtj, _) = normal_equations(jacobian, r);
    let s2 = cost / (n - p) as f64;
    (0..p)
        .map(|i| {
            let mut e = vec![0.0; p];
            e[i] = 1.0;
            cholesky_solve(&jtj, &e)
                .and_then(|col| col.get(i).copied())
                .map_or(f64::NAN, |v| (s2 * v).sqrt())
        })
        .collect()
}

/// `f(x, out)` fills `out` with the residuals at `x` (always the same count). Stops after
/// `options.max_iterations` Jacobians, when a kept step lowers `S` by less than
/// `options.relative_tolerance`, or when the proposed step is below a tenth of every
/// difference step (the Jacobian cannot see finer).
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
    let speculate = parallel();
    let mut x = x0.to_vec();
    clamp(&mut x);
    let mut evaluations = 0;
    let mut iterations = 0;
    // The residuals at x, and the Jacobian there when known.
    let with_jacobian = speculate && p > 0 && options.max_iterations > 0;
    let (mut r, mut jac) = evaluate_at(&f, unknowns, &x, with_jacobian, &mut evaluations)?;
    if with_jacobian {
        iterations += 1;
    }
    let n = r.len();
    let mut cost = sum_squares(&r);
    let mut lambda = options.initial_lambda;
    // With no unknowns there is nothing to step.
    while p > 0 && lambda <= 1e8 {
        let jacobian = match jac.take() {
            Some(j) => j,
            None => {
                if iterations >= options.max_iterations {
                    break;
                }
                iterations += 1;
                jacobian_at(&f, unknowns, &x, &r, &mut evaluations)?
            }
        };
        let (jtj, jtr) = normal_equations(&jacobian, &r);
        let minus_g: Vec<f64> = jtr.iter().map(|v| -v).collect();
        // Damping loop at this Jacobian: until a step lowers S.
        let mut kept = None;
        let mut stop = false;
        while lambda <= 1e8 {
            let Some(delta) = cholesky_solve(&damped(&jtj, p, lambda), &minus_g) else {
                lambda *= 4.0;
                continue;
            };
            let mut xt: Vec<f64> = x.iter().zip(&delta).map(|(a, d)| a + d).collect();
            clamp(&mut xt);
            if !resolved(&xt, &x, unknowns) {
                stop = true;
                break;
            }
            // The trial point, and (in parallel) the Jacobian there in case it is kept.
            let more = speculate && iterations < options.max_iterations;
            let (trial_r, trial_jac) = evaluate_at(&f, unknowns, &xt, more, &mut evaluations)?;
            if trial_r.len() != n {
                return Err(DiagnoseError::Fit {
                    reason: format!("residual count changed from {n} to {}", trial_r.len()),
                });
            }
            let trial_cost = sum_squares(&trial_r);
            if trial_cost < cost {
                let gain = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
                if trial_jac.is_some() {
                    iterations += 1;
                }
                let next_jac = trial_jac;
                kept = Some((xt, trial_r, trial_cost, next_jac));
                lambda = (lambda / 3.0).max(1e-9);
                stop = gain < options.relative_tolerance;
                break;
            }
            lambda *= 4.0;
        }
        match kept {
            Some((xt, trial_r, trial_cost, next_jac)) => {
                x = xt;
                r = trial_r;
                cost = trial_cost;
                jac = next_jac;
                if stop {
                    break;
                }
            }
            None => {
                // Converged (step below resolution) or no step lowers S: keep this Jacobian
                // for the uncertainty.
                jac = Some(jacobian);
                let _ = stop;
                break;
            }
        }
    }
    // Uncertainty from the Jacobian at the optimum (computed if the last step moved x).
    let jacobian = match jac {
        Some(j) => j,
        None if p > 0 => jacobian_at(&f, unknowns, &x, &r, &mut evaluations)?,
        None => Vec::new(),
    };
    let standard_error = standard_errors(&jacobian, &r, cost, p);
    Ok(LmFit {
        x,
        sum_squares: cost,
        residuals: n,
        standard_error,
        iterations,
        evaluations,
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
        let y: Vec<f64> = t.iter().map(|t| a * (-b * t).exp()).collect();
        let fit = minimise(
            |x, out| {
                out.clear();
                out.extend(t.iter().zip(&y).map(|(t, y)| x[0] * (-x[1] * t).exp() - y));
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
