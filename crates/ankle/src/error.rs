//! What can go wrong building an ankle model or solving it, with the fix.

use thiserror::Error;

/// Errors of the ankle contact solver; every variant says what was wrong and how to fix it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnkleError {
    /// A parameter is out of its physical range.
    #[error("{name} = {value} is not valid: {expected}")]
    InvalidParameter {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What would be valid.
        expected: &'static str,
    },
    /// A mesh failed validation.
    #[error("{which} mesh is not usable: {reason}")]
    BadMesh {
        /// "talus" or "tibia".
        which: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// No talar spring reaches the tibia at all: the surfaces do not face each other.
    #[error(
        "no spring from the talus reaches the tibia at stance point {point}: the talar and tibial \
         surfaces do not overlap; place both in the same ankle frame (metres) with the tibia above \
         the talar dome"
    )]
    NoOverlap {
        /// Stance point index (0-based).
        point: usize,
    },
    /// Springs reach the tibia but all are longer than the threshold.
    #[error(
        "the spring length threshold {threshold_mm} mm leaves no springs at stance point {point} \
         (shortest spring {shortest_mm:.3} mm): raise the spring length threshold above the \
         shortest spring"
    )]
    NoSprings {
        /// Stance point index (0-based).
        point: usize,
        /// Threshold, mm.
        threshold_mm: f64,
        /// Shortest spring length found, mm.
        shortest_mm: f64,
    },
    /// The applied load compresses no spring: it pulls the talus away from the tibia.
    #[error(
        "the load at stance point {point} ({force_n:?} N) pulls the talus away from the tibia: no \
         cartilage spring is compressed; the contact force must push the talus into the tibia \
         (superior positive, as in seed 002 Table 1)"
    )]
    JointDistracted {
        /// Stance point index (0-based).
        point: usize,
        /// Applied force on the talus, N (ankle frame).
        force_n: [f64; 3],
    },
    /// The equilibrium iteration did not converge.
    #[error(
        "equilibrium at stance point {point} did not converge in {iterations} iterations \
         (residual {residual_n:.3e} N): check the load and the geometry"
    )]
    NotConverged {
        /// Stance point index (0-based).
        point: usize,
        /// Iterations made.
        iterations: usize,
        /// Remaining force residual, N.
        residual_n: f64,
    },
    /// Imported bone surfaces do not face each other, so no articular region can be cut.
    #[error("{which}: {reason}")]
    NotFacing {
        /// "talus" or "tibia".
        which: &'static str,
        /// What was found and how to fix it.
        reason: String,
    },
    /// A stance curve file could not be read.
    #[error("{file}, line {line}: {reason}")]
    Curve {
        /// File name as given.
        file: String,
        /// 1-based line number (0 when not tied to a line).
        line: usize,
        /// What was wrong and how to fix it.
        reason: String,
    },
}
