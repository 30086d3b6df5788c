//! Force equilibrium of the talus on its springs and ligaments (seed 002, eqs. 1 and 3).
//!
//! With the talus translating by `du` from its previous position, spring `i` (unit normal
//! `n_i` towards the tibia, stiffness `k_i`, push-back force `s_i^prev` from the previous time
//! point; 0 in DEM) carries `s_i = max(0, s_i^prev + k_i n_i . du)` (eq. 1; eq. 3 with
//! `s^prev = 0`): only compressed springs bear load. Equilibrium with the applied load `F` and
//! the ligaments (`K`, offset `p` of the talus from its reference) is
//! `sum_i s_i n_i + K (p + du) = F`.
//!
//! That is the gradient of the convex potential
//! `P(du) = sum_i max(0, s_i)^2 / (2 k_i) + (p + du)' K (p + du) / 2 - F . du`, so the active
//! set the paper iterates ("until only compressed springs were left") is the minimiser of `P`.
//! Newton on the three translations with the analytic Jacobian `sum_active k_i n_i n_i' + K`
//! and an Armijo line search on `P` converges from any start; a springs-only singular Jacobian
//! falls back to a steepest-descent step on the same line search. Unlike removal-only active
//! sets, a spring removed too early can re-enter.

use glam::{DMat3, DVec3};

use crate::error::AnkleError;

/// Inputs of one equilibrium solve (all slices indexed by spring).
pub struct EquilibriumProblem<'a> {
    /// Unit spring directions, towards the tibia.
    pub normals: &'a [DVec3],
    /// Spring stiffness, N/m; 0 for springs outside the nominal region.
    pub stiffness_n_per_m: &'a [f64],
    /// Push-back force from the previous time point, N (eq. 1); zeros for DEM (eq. 3).
    pub previous_force_n: &'a [f64],
    /// Ligament stiffness matrix, N/m.
    pub ligament_stiffness: DMat3,
    /// Talus offset from the ligaments' reference before this step, m.
    pub ligament_offset_m: DVec3,
    /// Applied joint contact force on the talus, N.
    pub load_n: DVec3,
    /// Stance point index, for error messages.
    pub point: usize,
}

/// The solution of one equilibrium solve.
#[derive(Clone, Debug)]
pub struct Equilibrium {
    /// Talus translation from its previous position, m.
    pub translation_m: DVec3,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Final force residual `|sum s_i n_i + K (p + du) - F|`, N.
    pub residual_n: f64,
}

const MAX_ITERATIONS: usize = 100;
/// Translations beyond this mean nothing holds the talus (m): 10 x any physiological value.
const RUNAWAY_M: f64 = 0.01;

/// Solves the equilibrium, writing the spring forces (N, >= 0) into `forces_n`.
///
/// # Errors
/// [`AnkleError::JointDistracted`] when the load compresses no spring (it pulls the talus
/// away); [`AnkleError::NotConverged`] if Newton stalls.
pub fn solve(
    problem: &EquilibriumProblem<'_>,
    forces_n: &mut [f64],
) -> Result<Equilibrium, AnkleError> {
    let scale = problem.load_n.length().max(1.0);
    // Residual tolerance: 1e-9 of the load (N), far below any printed digit.
    let tolerance_n = 1e-9 * scale;
    let mut du = DVec3::ZERO;
    // The nominal springs packed once (same order, so every sum below adds the same terms in
    // the same order as a pass over all springs skipping k = 0).
    let springs: Vec<Spring> = problem
        .normals
        .iter()
        .zip(problem.stiffness_n_per_m)
        .zip(problem.previous_force_n)
        .filter(|((_, &k), _)| k > 0.0)
        .map(|((&n, &k), &s0)| Spring { n, k, s0 })
        .collect();
    let (mut energy, mut gradient, mut hessian) = evaluate(problem, &springs, du);
    for iteration in 0..MAX_ITERATIONS {
        if gradient.length() <= tolerance_n {
            return finish(problem, du, iteration, gradient.length(), forces_n);
        }
        let step = newton_step(hessian, gradient);
        let slope = gradient.dot(step);
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            let trial = du + step * alpha;
            let (e, g, h) = evaluate(problem, &springs, trial);
            if e <= energy + 1e-4 * alpha * slope || (e - energy).abs() <= 1e-15 * energy.abs() {
                du = trial;
                (energy, gradient, hessian) = (e, g, h);
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted || du.length() > RUNAWAY_M || !du.is_finite() {
            return Err(runaway_or_stall(problem, du, iteration, gradient.length()));
        }
    }
    Err(runaway_or_stall(
        problem,
        du,
        MAX_ITERATIONS,
        gradient.length(),
    ))
}

fn runaway_or_stall(
    problem: &EquilibriumProblem<'_>,
    du: DVec3,
    iterations: usize,
    residual_n: f64,
) -> AnkleError {
    if du.length() > RUNAWAY_M || !du.is_finite() || active_count(problem, du) == 0 {
        AnkleError::JointDistracted {
            point: problem.point,
            force_n: problem.load_n.to_array(),
        }
    } else {
        AnkleError::NotConverged {
            point: problem.point,
            iterations,
            residual_n,
        }
    }
}

fn active_count(problem: &EquilibriumProblem<'_>, du: DVec3) -> usize {
    spring_iter(problem, du)
        .filter(|&(_, s, _)| s > 0.0)
        .count()
}

fn finish(
    problem: &EquilibriumProblem<'_>,
    du: DVec3,
    iterations: usize,
    residual_n: f64,
    forces_n: &mut [f64],
) -> Result<Equilibrium, AnkleError> {
    let mut active = 0usize;
    for slot in forces_n.iter_mut() {
        *slot = 0.0;
    }
    for (i, s, _) in spring_iter(problem, du) {
        if let Some(slot) = forces_n.get_mut(i) {
            *slot = s.max(0.0);
        }
        active += usize::from(s > 0.0);
    }
    if active == 0 && problem.load_n.length() > 1e-6 {
        return Err(AnkleError::JointDistracted {
            point: problem.point,
            force_n: problem.load_n.to_array(),
        });
    }
    Ok(Equilibrium {
        translation_m: du,
        iterations,
        residual_n,
    })
}

/// Yields `(index, s_i (may be negative), k_i)` for the nominal springs (k > 0).
fn spring_iter<'a>(
    problem: &'a EquilibriumProblem<'a>,
    du: DVec3,
) -> impl Iterator<Item = (usize, f64, f64)> + 'a {
    problem
        .normals
        .iter()
        .zip(problem.stiffness_n_per_m)
        .zip(problem.previous_force_n)
        .enumerate()
        .filter(|(_, ((_, &k), _))| k > 0.0)
        .map(move |(i, ((n, &k), &s0))| (i, s0 + k * n.dot(du), k))
}

/// A nominal spring: unit normal, stiffness (N/m) and push-back force (N).
struct Spring {
    n: DVec3,
    k: f64,
    s0: f64,
}

/// Potential, gradient and generalised Hessian at `du` over the nominal `springs`. Springs
/// exactly at zero force count in the Hessian, so the first step from rest engages the whole
/// nominal bed. (The line search computes the Hessian too: it is kept when the step is taken,
/// which saves the pass a separate evaluation would cost.)
fn evaluate(
    problem: &EquilibriumProblem<'_>,
    springs: &[Spring],
    du: DVec3,
) -> (f64, DVec3, DMat3) {
    let mut energy = 0.0;
    let mut gradient = DVec3::ZERO;
    let mut h = [0.0f64; 6];
    for &Spring { n, k, s0 } in springs {
        let s = s0 + k * n.dot(du);
        if s < 0.0 {
            continue;
        }
        energy += 0.5 * s * s / k;
        gradient += n * s;
        h[0] += k * n.x * n.x;
        h[1] += k * n.x * n.y;
        h[2] += k * n.x * n.z;
        h[3] += k * n.y * n.y;
        h[4] += k * n.y * n.z;
        h[5] += k * n.z * n.z;
    }
    let q = problem.ligament_offset_m + du;
    let kq = problem.ligament_stiffness * q;
    energy += 0.5 * q.dot(kq) - problem.load_n.dot(du);
    gradient += kq - problem.load_n;
    let springs = DMat3::from_cols(
        DVec3::new(h[0], h[1], h[2]),
        DVec3::new(h[1], h[3], h[4]),
        DVec3::new(h[2], h[4], h[5]),
    );
    (energy, gradient, springs + problem.ligament_stiffness)
}

/// Newton step `-H^-1 g`. A direction no spring or ligament resists (a cylinder without
/// ligaments along its axis) makes `H` singular: a Tikhonov shift of 1e-9 of its trace keeps the
/// step finite there while changing it by under 1e-9 elsewhere; with nothing engaged at all, a
/// unit-stiffness probe (1 N/m) that the runaway check catches.
fn newton_step(hessian: DMat3, gradient: DVec3) -> DVec3 {
    let trace = hessian.x_axis.x + hessian.y_axis.y + hessian.z_axis.z;
    if trace.is_nan() || trace <= 0.0 {
        return -gradient;
    }
    let det = hessian.determinant();
    let h = if det > 1e-12 * trace * trace * trace {
        hessian
    } else {
        hessian + DMat3::from_diagonal(DVec3::splat(1e-9 * trace))
    };
    -(h.inverse() * gradient)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_springs_one_stretched_is_dropped() {
        // Vertical spring (k = 1e6) and a spring pointing down (k = 1e6): under an upward load
        // only the first compresses, so du = F / k exactly.
        let normals = [DVec3::Z, -DVec3::Z];
        let k = [1e6, 1e6];
        let s0 = [0.0, 0.0];
        let mut forces = [0.0; 2];
        let problem = EquilibriumProblem {
            normals: &normals,
            stiffness_n_per_m: &k,
            previous_force_n: &s0,
            ligament_stiffness: DMat3::from_diagonal(DVec3::splat(1e3)),
            ligament_offset_m: DVec3::ZERO,
            load_n: DVec3::new(0.0, 0.0, 1000.0),
            point: 0,
        };
        let eq = solve(&problem, &mut forces).expect("solvable");
        // Spring plus ligament in series along z: du = 1000 / (1e6 + 1e3).
        assert!((eq.translation_m.z - 1000.0 / 1.001e6).abs() < 1e-15);
        assert_eq!(forces[1], 0.0);
        assert!((forces[0] + 1e3 * eq.translation_m.z - 1000.0).abs() < 1e-6);
    }
}
