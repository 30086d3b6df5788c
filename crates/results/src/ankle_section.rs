//! The ankle view's section: the talus of `stancelab-ankle` (ankle frame: x anterior, y medial,
//! z superior, origin on the ankle axis) placed in the foot frame, with its cartilage pressure.

use glam::DVec3;
use stancelab_core::geometry::{Side, TriMesh};

use crate::document::AnkleSection;
use crate::error::ResultsError;
use crate::read::check_ankle;

/// The section of a talus in the ankle frame whose axis origin lies at `origin_foot_m` in the
/// foot frame, with `pressures_pa` (`times_s.len()` frames of one value per talar triangle).
///
/// The ankle frame's medial +y is the foot frame's +y for a right foot and -y for a left foot:
/// a left talus is the mirror image, its triangles reversed so they still face the tibia.
///
/// # Errors
/// [`ResultsError::Length`] when the pressures do not fill `times_s.len()` frames of the
/// talar triangles.
pub fn ankle_section(
    talus: &TriMesh,
    side: Side,
    origin_foot_m: DVec3,
    times_s: &[f64],
    pressures_pa: &[f64],
) -> Result<AnkleSection, ResultsError> {
    let n = talus.triangles.len();
    if pressures_pa.len() != n * times_s.len() {
        return Err(ResultsError::Length {
            what: "ankle pressures".into(),
            found: pressures_pa.len(),
            expected: n * times_s.len(),
        });
    }
    let medial = match side {
        Side::Right => 1.0,
        Side::Left => -1.0,
    };
    let positions_m = talus
        .positions
        .iter()
        .flat_map(|p| (origin_foot_m + DVec3::new(p.x, medial * p.y, p.z)).to_array())
        .collect();
    let triangles = talus
        .triangles
        .iter()
        .flat_map(|&[a, b, c]| if medial > 0.0 { [a, b, c] } else { [a, c, b] })
        .collect();
    let section = AnkleSection {
        positions_m,
        triangles,
        times_s: times_s.to_vec(),
        pressure_pa: pressures_pa
            .chunks(n.max(1))
            .take(times_s.len())
            .map(|frame| frame.iter().map(|p| p.round()).collect())
            .collect(),
    };
    check_ankle(&section)?;
    Ok(section)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> TriMesh {
        TriMesh {
            positions: vec![
                DVec3::ZERO,
                DVec3::new(0.01, 0.0, 0.0),
                DVec3::new(0.0, 0.01, 0.0),
            ],
            triangles: vec![[0, 1, 2]],
        }
    }

    #[test]
    fn a_left_talus_is_the_mirror_image_still_facing_the_same_way() {
        let origin = DVec3::new(0.06, 0.0, 0.08);
        let right = ankle_section(&triangle(), Side::Right, origin, &[0.0], &[5.0]).expect("right");
        let left = ankle_section(&triangle(), Side::Left, origin, &[0.0], &[5.0]).expect("left");
        assert_eq!(right.positions_m[6..9], [0.06, 0.01, 0.08]);
        assert_eq!(left.positions_m[6..9], [0.06, -0.01, 0.08]);
        let normal = |s: &AnkleSection| {
            let p = |k: u32| DVec3::from_slice(&s.positions_m[3 * k as usize..]);
            let [a, b, c] = [s.triangles[0], s.triangles[1], s.triangles[2]];
            (p(b) - p(a)).cross(p(c) - p(a))
        };
        // The triangle's normal is +z (superior) on both sides.
        assert!(normal(&right).z > 0.0 && normal(&left).z > 0.0);
    }

    #[test]
    fn pressures_must_fill_every_time_point() {
        let err = ankle_section(&triangle(), Side::Right, DVec3::ZERO, &[0.0, 0.01], &[1.0]);
        assert!(matches!(err, Err(ResultsError::Length { expected: 2, .. })));
    }
}
