//! The steps of [`from_meshes`] (numbered as in the module documentation of [`crate::bones`]):
//! check, place the talus and cut its dome, choose the axis and the ankle frame, cut the
//! plafond, refine the dome, set the gap, scale the ligaments.

use glam::{DMat3, DVec3};
use stancelab_core::geometry::TriMesh;

use super::{body_xyz, AxisSource, BoneImport, BoneReport};
use crate::bvh::Bvh;
use crate::cylinder_fit::{fit_cylinder, CylinderFit};
use crate::error::AnkleError;
use crate::geometry::AnkleGeometry;
use crate::ligaments::{default_ligaments, Ligament};
use crate::remesh::{refine, submesh};

/// Most talar triangles refinement may make (a 7600-triangle bed is the paper's).
const MAX_REFINED: usize = 2_000_000;

fn facing(which: &'static str, reason: String) -> AnkleError {
    AnkleError::NotFacing { which, reason }
}

fn check(import: &BoneImport) -> Result<(), AnkleError> {
    let lengths = [
        ("dome reach (m)", import.dome_reach_m),
        ("plafond band (m)", import.plafond_band_m),
        ("target triangle area (m2)", import.target_triangle_area_m2),
    ];
    for (name, value) in lengths {
        if !(value.is_finite() && value > 0.0) {
            return Err(AnkleError::InvalidParameter {
                name,
                value,
                expected: "a positive number (SI)",
            });
        }
    }
    if let Some(g) = import.min_gap_m {
        if !(g.is_finite() && g > 0.0 && g < 0.05) {
            return Err(AnkleError::InvalidParameter {
                name: "minimum gap (m)",
                value: g,
                expected: "a positive length below 0.05 m",
            });
        }
    }
    Ok(())
}

/// Validates both bones (the tibia may be a non-manifold soup).
fn check_meshes(talus: &TriMesh, tibia: &TriMesh) -> Result<(), AnkleError> {
    talus.validate().map_err(|e| AnkleError::BadMesh {
        which: "talus",
        reason: e.to_string(),
    })?;
    match tibia.validate() {
        Ok(()) | Err(stancelab_core::MeshError::NonManifoldEdge { .. }) => Ok(()),
        Err(e) => Err(AnkleError::BadMesh {
            which: "tibia",
            reason: e.to_string(),
        }),
    }
}

/// Signed spring lengths (m) from each talar triangle along its normal: the distance to the
/// tibia ahead, or minus the distance behind when the centre is already past the surface
/// (overlap); `None` when neither is met within `reach_m`.
fn signed_lengths(talus: &TriMesh, tibia: &Bvh, reach_m: f64) -> Vec<Option<f64>> {
    (0..talus.len())
        .map(|i| {
            let c = talus.centroid(i);
            let n = talus.area_vector(i).normalize_or_zero();
            let ahead = tibia.first_hit(c, n, reach_m).map(|h| h.distance_m);
            ahead.or_else(|| tibia.first_hit(c, -n, reach_m).map(|h| -h.distance_m))
        })
        .collect()
}

/// Steps 1-2: the talus carried into the tibial body frame and the indices of its dome
/// triangles, of which at least 3 meet the tibia along their normals.
fn place_and_cut_dome(
    talus: &TriMesh,
    tibia: &TriMesh,
    import: &BoneImport,
    up: DVec3,
) -> Result<(TriMesh, Vec<usize>), AnkleError> {
    let placed = TriMesh::new(
        talus
            .positions
            .iter()
            .map(|&p| import.joint.talus_to_tibia(p))
            .collect(),
        talus.triangles.clone(),
    );
    let whole_tibia = Bvh::build(tibia);
    let heights: Vec<f64> = placed.positions.iter().map(|p| p.dot(up)).collect();
    let low = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let high = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let cut = low + import.dome_min_height_fraction * (high - low);
    let dome: Vec<usize> = (0..placed.len())
        .filter(|&i| {
            placed.area_vector(i).normalize_or_zero().dot(up) > import.dome_min_up
                && placed.centroid(i).dot(up) > cut
        })
        .collect();
    let reaching = dome
        .iter()
        .filter(|&&i| {
            let n = placed.area_vector(i).normalize_or_zero();
            whole_tibia
                .first_hit(placed.centroid(i), n, import.dome_reach_m)
                .is_some()
        })
        .count();
    if dome.len() < 3 || reaching < 3 {
        return Err(facing(
            "talus",
            format!(
                "{reaching} of {} upward talar dome triangles meet the tibia within {:.1} mm \
                 along their normals (at least 3 needed): the bones do not face each other; \
                 check the joint placement (talus and tibia in their own OpenSim body frames, \
                 metres)",
                dome.len(),
                import.dome_reach_m * 1e3
            ),
        ));
    }
    Ok((placed, dome))
}

/// An ankle axis: direction (medial), a point on it (tibial body frame, m) and the talar
/// radius about it, m.
struct Axis {
    direction: DVec3,
    point_m: DVec3,
    radius_m: f64,
}

/// The joint's rotation axis, pointing medially.
fn joint_axis(import: &BoneImport) -> DVec3 {
    let medial = DVec3::from(import.medial);
    let axis = body_xyz(import.joint.parent_orientation_rad) * DVec3::Z;
    if axis.dot(medial) < 0.0 {
        -axis
    } else {
        axis
    }
}

/// Step 2's axis: the fitted cylinder's, or the joint's through the point nearest the dome's
/// vertex centroid with the dome vertices' mean distance as radius ([`AxisSource`]).
fn ankle_axis(import: &BoneImport, dome: &TriMesh, fit: &CylinderFit, joint: DVec3) -> Axis {
    match import.axis {
        AxisSource::Cylinder => Axis {
            direction: fit.axis_direction,
            point_m: fit.axis_point_m,
            radius_m: fit.radius_m,
        },
        AxisSource::Joint => {
            let o = DVec3::from(import.joint.parent_location_m);
            let pts = &dome.positions;
            let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
            let o = o + joint * (centroid - o).dot(joint);
            let r = pts
                .iter()
                .map(|&p| {
                    let w = p - o;
                    (w - joint * w.dot(joint)).length()
                })
                .sum::<f64>()
                / pts.len() as f64;
            Axis {
                direction: joint,
                point_m: o,
                radius_m: r,
            }
        }
    }
}

/// Step 3: the map from the tibial body frame into the ankle frame (y the axis, z the body's up
/// made perpendicular to it, x = y x z, origin on the axis).
fn ankle_frame(axis: &Axis, up: DVec3) -> Result<impl Fn(DVec3) -> DVec3, AnkleError> {
    let y = axis.direction;
    let z = (up - y * up.dot(y))
        .try_normalize()
        .ok_or_else(|| facing("talus", "the fitted ankle axis is vertical".into()))?;
    let x = y.cross(z);
    let to_ankle = DMat3::from_cols(x, y, z).transpose();
    let origin = axis.point_m;
    Ok(move |p: DVec3| to_ankle * (p - origin))
}

/// Step 4: the indices of the tibial triangles (ankle frame) over the dome that face the axis.
fn cut_plafond(
    tibia: &TriMesh,
    dome: &TriMesh,
    radius_m: f64,
    import: &BoneImport,
) -> Result<Vec<usize>, AnkleError> {
    let r = radius_m;
    let (lo, hi) = dome
        .bounds()
        .ok_or_else(|| facing("talus", "empty dome".into()))?;
    let plafond: Vec<usize> = (0..tibia.len())
        .filter(|&i| {
            let c = tibia.centroid(i);
            let radial = DVec3::new(c.x, 0.0, c.z);
            let dist = radial.length();
            let n = tibia.area_vector(i).normalize_or_zero();
            dist > r - 0.003
                && dist < r + import.plafond_band_m
                && c.z > 0.0
                && c.y > lo.y - import.plafond_margin_m
                && c.y < hi.y + import.plafond_margin_m
                && n.dot(-radial / dist) > 0.3
                && -n.z > import.dome_min_up
        })
        .collect();
    if plafond.is_empty() {
        return Err(facing(
            "tibia",
            format!(
                "no tibial triangle within {:.1} mm outside the fitted talar radius {:.1} mm \
                 faces the ankle axis: the tibia does not cover the talar dome",
                import.plafond_band_m * 1e3,
                r * 1e3
            ),
        ));
    }
    Ok(plafond)
}

/// Step 5: the dome split towards the target triangle area, refused beyond [`MAX_REFINED`].
fn refine_dome(dome: &TriMesh, import: &BoneImport) -> Result<TriMesh, AnkleError> {
    let pieces: f64 = (0..dome.len())
        .map(|i| {
            let n = (dome.triangle_area(i) / import.target_triangle_area_m2)
                .sqrt()
                .round()
                .clamp(1.0, 200.0);
            n * n
        })
        .sum();
    if pieces > MAX_REFINED as f64 {
        return Err(AnkleError::InvalidParameter {
            name: "target triangle area (m2)",
            value: import.target_triangle_area_m2,
            expected: "large enough to refine the dome into at most 2 million triangles",
        });
    }
    Ok(refine(dome, import.target_triangle_area_m2))
}

/// Step 6: moves the talus along z until its shortest spring to the plafond is `min_gap_m`
/// (when set); returns the shortest spring as placed and the shift, m.
fn set_gap(
    talus: &mut TriMesh,
    plafond: &TriMesh,
    import: &BoneImport,
) -> Result<(f64, f64), AnkleError> {
    let plafond_bvh = Bvh::build(plafond);
    let shortest = |m: &TriMesh| {
        signed_lengths(m, &plafond_bvh, 0.02)
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min)
    };
    let placed_min = shortest(talus);
    if !placed_min.is_finite() {
        return Err(facing(
            "talus",
            "no refined talar spring meets the tibial plafond within 20 mm".into(),
        ));
    }
    let mut shift = 0.0;
    if let Some(gap) = import.min_gap_m {
        // Springs are not vertical: a few fixed-point passes (each within 1e-9 m after 3).
        let mut current = placed_min;
        for _ in 0..8 {
            let step = current - gap;
            if step.abs() < 1e-9 {
                break;
            }
            shift += step;
            for p in &mut talus.positions {
                p.z += step;
            }
            current = shortest(talus);
            if !current.is_finite() {
                return Err(facing(
                    "talus",
                    "the gap adjustment moved the talus out of reach".into(),
                ));
            }
        }
    }
    Ok((placed_min, shift))
}

/// The default ligaments scaled by the talar radius over the parametric 20 mm, the talar
/// attachments moved with the talus by `shift_m` along z.
fn scaled_ligaments(radius_m: f64, shift_m: f64) -> Vec<Ligament> {
    let scale = radius_m / 0.020;
    let mut ligaments = default_ligaments();
    for l in &mut ligaments {
        l.leg_attachment_m *= scale;
        l.talar_attachment_m = l.talar_attachment_m * scale + DVec3::Z * shift_m;
    }
    ligaments
}

/// The articular surfaces of `talus` and `tibia` (whole bones in their OpenSim body frames,
/// metres) in the ankle frame, with the fitted axis and scaled default ligaments.
///
/// # Errors
/// [`AnkleError::InvalidParameter`] for bad settings, [`AnkleError::BadMesh`] for an invalid
/// talus or tibia (the tibia may be non-manifold), [`AnkleError::NotFacing`] when no talar dome
/// faces the tibia or no plafond faces the dome, and the cylinder fit's errors.
pub fn from_meshes(
    talus: &TriMesh,
    tibia: &TriMesh,
    import: &BoneImport,
) -> Result<(AnkleGeometry, BoneReport), AnkleError> {
    check(import)?;
    check_meshes(talus, tibia)?;
    let up = DVec3::from(import.body_up)
        .try_normalize()
        .ok_or_else(|| facing("talus", "the body up direction is zero".into()))?;
    let (placed, dome) = place_and_cut_dome(talus, tibia, import, up)?;
    let dome_mesh = submesh(&placed, &dome);
    let fit = fit_cylinder(&dome_mesh, DVec3::from(import.medial))?;
    let joint = joint_axis(import);
    let axis = ankle_axis(import, &dome_mesh, &fit, joint);
    let frame = ankle_frame(&axis, up)?;
    let moved = |m: &TriMesh| {
        TriMesh::new(
            m.positions.iter().map(|&p| frame(p)).collect(),
            m.triangles.clone(),
        )
    };
    let dome_ankle = moved(&dome_mesh);
    let tibia_ankle = moved(tibia);
    let plafond = cut_plafond(&tibia_ankle, &dome_ankle, axis.radius_m, import)?;
    let plafond_mesh = submesh(&tibia_ankle, &plafond);
    let mut talus_fine = refine_dome(&dome_ankle, import)?;
    let (placed_min, shift) = set_gap(&mut talus_fine, &plafond_mesh, import)?;
    let report = BoneReport {
        dome_triangles: dome.len(),
        dome_area_m2: dome_mesh.total_area(),
        plafond_triangles: plafond.len(),
        radius_m: axis.radius_m,
        fit_radius_m: fit.radius_m,
        rms_residual_m: fit.rms_residual_m,
        axis_to_joint_axis_rad: libm::acos(fit.axis_direction.dot(joint).abs().min(1.0)),
        placed_min_gap_m: placed_min,
        talus_shift_m: shift,
    };
    Ok((
        AnkleGeometry {
            talus: talus_fine,
            tibia: plafond_mesh,
            axis_point_m: DVec3::ZERO,
            axis_direction: DVec3::Y,
            ligaments: scaled_ligaments(axis.radius_m, shift),
        },
        report,
    ))
}
