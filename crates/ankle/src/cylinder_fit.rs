//! Least-squares cylinder fit of the ankle axis to the talar articular surface (seed 002,
//! Methods, after Modenese et al. 2018).
//!
//! Start: the axis is the direction least represented in the area-weighted normals (a
//! cylinder's normals are all perpendicular to its axis), and centre and radius come from an
//! algebraic circle fit of the vertices projected on the plane across it. Then Gauss-Newton on
//! the five parameters (two axis tilts, two centre offsets, radius), minimising the sum over
//! vertices of `(distance to axis - radius)^2`.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::TriMesh;

use crate::error::AnkleError;

/// A fitted cylinder (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CylinderFit {
    /// A point on the axis (the one nearest the vertex centroid), m.
    pub axis_point_m: DVec3,
    /// Unit axis direction, sign chosen with a non-negative dot product on `reference`.
    pub axis_direction: DVec3,
    /// Radius, m.
    pub radius_m: f64,
    /// Root-mean-square radial residual, m.
    pub rms_residual_m: f64,
}

/// Fits a cylinder to the vertices of `surface`; the axis sign follows `reference`.
///
/// # Errors
/// [`AnkleError::BadMesh`] for fewer than 6 vertices, or a surface too flat or degenerate to
/// define an axis.
pub fn fit_cylinder(surface: &TriMesh, reference: DVec3) -> Result<CylinderFit, AnkleError> {
    let bad = |reason: &str| AnkleError::BadMesh {
        which: "talar articular surface",
        reason: format!("{reason}; cannot fit the ankle-axis cylinder"),
    };
    let pts = &surface.positions;
    if pts.len() < 6 || surface.is_empty() {
        return Err(bad("fewer than 6 vertices"));
    }
    let mut scatter = DMat3::ZERO;
    for i in 0..surface.len() {
        let a = surface.area_vector(i);
        let len = a.length();
        if len > 0.0 {
            let n = a / len;
            scatter += DMat3::from_cols(n * n.x, n * n.y, n * n.z) * len;
        }
    }
    let mut d = smallest_eigenvector(scatter).ok_or_else(|| bad("normals do not span a plane"))?;
    let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
    let (mut c, mut r) = circle_fit(pts, centroid, d).ok_or_else(|| bad("surface is flat"))?;
    for _ in 0..50 {
        let (u, v) = basis(d);
        // J^T J and J^T r over the five parameters [tilt_u, tilt_v, shift_u, shift_v, radius].
        let mut jtj = [[0.0f64; 5]; 5];
        let mut jtr = [0.0f64; 5];
        for &p in pts {
            let w = p - c;
            let radial = w - d * w.dot(d);
            let dist = radial.length();
            if dist < 1e-12 {
                continue;
            }
            let e = radial / dist;
            let along = w.dot(d);
            // Tilting d by a u-rotation moves the radial vector by -along * u (first order).
            let j = [
                -along * e.dot(u),
                -along * e.dot(v),
                -e.dot(u),
                -e.dot(v),
                -1.0,
            ];
            let res = dist - r;
            for a in 0..5 {
                jtr[a] += j[a] * res;
                for b in 0..5 {
                    jtj[a][b] += j[a] * j[b];
                }
            }
        }
        let step = solve5(jtj, jtr).ok_or_else(|| bad("normal equations are singular"))?;
        d = (d + u * -step[0] + v * -step[1]).normalize();
        c += u * -step[2] + v * -step[3];
        r -= step[4];
        if step.iter().map(|s| s * s).sum::<f64>().sqrt() < 1e-13 {
            break;
        }
    }
    if d.dot(reference) < 0.0 {
        d = -d;
    }
    let point = c + d * (centroid - c).dot(d);
    let rms = (pts
        .iter()
        .map(|&p| {
            let w = p - point;
            ((w - d * w.dot(d)).length() - r).powi(2)
        })
        .sum::<f64>()
        / pts.len() as f64)
        .sqrt();
    Ok(CylinderFit {
        axis_point_m: point,
        axis_direction: d,
        radius_m: r,
        rms_residual_m: rms,
    })
}

fn basis(d: DVec3) -> (DVec3, DVec3) {
    d.any_orthonormal_pair()
}

/// Kasa circle fit in the plane across `d` through `origin`: (centre in 3-D, radius).
fn circle_fit(pts: &[DVec3], origin: DVec3, d: DVec3) -> Option<(DVec3, f64)> {
    let (u, v) = basis(d);
    // Minimise sum (x^2 + y^2 + a x + b y + c)^2.
    let mut m = [[0.0f64; 3]; 3];
    let mut rhs = [0.0f64; 3];
    for &p in pts {
        let w = p - origin;
        let (x, y) = (w.dot(u), w.dot(v));
        let row = [x, y, 1.0];
        let z = -(x * x + y * y);
        for a in 0..3 {
            rhs[a] += row[a] * z;
            for b in 0..3 {
                m[a][b] += row[a] * row[b];
            }
        }
    }
    let mat = DMat3::from_cols(m[0].into(), m[1].into(), m[2].into());
    if mat.determinant().abs() < 1e-30 {
        return None;
    }
    let s = mat.inverse() * DVec3::from(rhs);
    let (cx, cy) = (-s.x / 2.0, -s.y / 2.0);
    let r2 = cx * cx + cy * cy - s.z;
    (r2 > 0.0).then(|| (origin + u * cx + v * cy, r2.sqrt()))
}

/// Eigenvector of the smallest eigenvalue of a symmetric 3x3 matrix (inverse iteration).
fn smallest_eigenvector(m: DMat3) -> Option<DVec3> {
    let trace = m.x_axis.x + m.y_axis.y + m.z_axis.z;
    if trace <= 0.0 {
        return None;
    }
    // Shift slightly below zero so the smallest eigenvalue dominates the inverse.
    let shifted = m + DMat3::from_diagonal(DVec3::splat(1e-9 * trace));
    if shifted.determinant().abs() < 1e-300 {
        return None;
    }
    let inv = shifted.inverse();
    let mut x = DVec3::new(0.577, 0.578, 0.576);
    for _ in 0..100 {
        x = (inv * x).try_normalize()?;
    }
    Some(x)
}

/// Solves the 5 x 5 system `a x = b` by Gaussian elimination with partial pivoting.
fn solve5(mut a: [[f64; 5]; 5], mut b: [f64; 5]) -> Option<[f64; 5]> {
    for col in 0..5 {
        let pivot = (col..5).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col];
        for row in col + 1..5 {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 5];
    for row in (0..5).rev() {
        let s: f64 = (row + 1..5).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}
