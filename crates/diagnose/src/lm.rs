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

/// Forward-difference Jacobian columns of `f` at `x` (residuals `r` there).
fn jacobian<F>(
    f: &mut F,
    unknowns: &[Unknown],
    x: &[f64],
    r: &[f64],
    jac: &mut [Vec<f64>],
    evaluations: &mut usize,
) -> Result<(), DiagnoseError>
where
    F: FnMut(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError>,
{
    let n = r.len();
    for ((j, u), col) in unknowns.iter().enumerate().zip(jac.iter_mut()) {
        let mut xh = x.to_vec();
        let h = if x[j] + u.step <= u.upper {
            u.step
        } else {
            -u.step
        };
        xh[j] += h;
        let mut rh = Vec::with_capacity(n);
        f(&xh, &mut rh)?;
        *evaluations += 1;
        if rh.len() != n {
            return Err(DiagnoseError::Fit {
                reason: format!("residual count changed from {n} to {}", rh.len()),
            });
        }
        *col = rh.iter().zip(r).map(|(a, b)| (a - b) / h).collect();
    }
    Ok(())
}

/// Minimises the sum of squares of `f`'s residuals from `x0` within `unknowns`' boxes.
///
/// `f(x, out)` fills `out` with the residuals at `x` (always the same count).
///
/// # Errors
/// [`DiagnoseError::Fit`] when `x0` does not match `unknowns` or the residual count changes;
/// the errors of `f`.
pub fn minimise<F>(
    mut f: F,
    x0: &[f64],
    unknowns: &[Unknown],
    options: &LmOptions,
) -> Result<LmFit, DiagnoseError>
where
    F: FnMut(&[f64], &mut Vec<f64>) -> Result<(), DiagnoseError>,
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
    let mut r = Vec::new();
    f(&x, &mut r)?;
    let n = r.len();
    let mut cost = sum_squares(&r);
    let mut evaluations = 1;
    let mut iterations = 0;
    let mut lambda = options.initial_lambda;
    let mut jac: Vec<Vec<f64>> = vec![Vec::new(); p];
    let mut trial_r = Vec::with_capacity(n);
    let mut need_jacobian = true;
    while iterations < options.max_iterations && p > 0 {
        if need_jacobian {
            jacobian(&mut f, unknowns, &x, &r, &mut jac, &mut evaluations)?;
            iterations += 1;
            need_jacobian = false;
        }
        let (jtj, jtr) = normal_equations(&jac, &r);
        let mut a = jtj.clone();
        for i in 0..p {
            a[i * p + i] += lambda * jtj[i * p + i].max(1e-12);
        }
        let minus_g: Vec<f64> = jtr.iter().map(|v| -v).collect();
        let Some(delta) = cholesky_solve(&a, &minus_g) else {
            lambda *= 4.0;
            if lambda > 1e8 {
                break;
            }
            continue;
        };
        let mut xt: Vec<f64> = x.iter().zip(&delta).map(|(a, d)| a + d).collect();
        clamp(&mut xt);
        if xt == x {
            break;
        }
        trial_r.clear();
        f(&xt, &mut trial_r)?;
        evaluations += 1;
        let trial_cost = sum_squares(&trial_r);
        if trial_cost < cost {
            let gain = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
            x = xt;
            std::mem::swap(&mut r, &mut trial_r);
            cost = trial_cost;
            lambda = (lambda / 3.0).max(1e-9);
            need_jacobian = true;
            if gain < options.relative_tolerance {
                break;
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e8 {
                break;
            }
        }
    }
    // Uncertainty from the Jacobian at the optimum (recomputed if the last step moved x).
    if need_jacobian && p > 0 {
        jacobian(&mut f, unknowns, &x, &r, &mut jac, &mut evaluations)?;
    }
    let standard_error = if p > 0 && n > p {
        let (jtj, _) = normal_equations(&jac, &r);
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
    } else {
        vec![f64::NAN; p]
    };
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
