//! The mattress of cartilage springs: one per talar triangle, from its centre along its normal
//! to the tibial surface (seed 002, Methods; ray cast through a [`Bvh`]).

use glam::{DMat3, DQuat, DVec3};
use stancelab_core::MeshError;

use crate::bvh::Bvh;
use crate::error::AnkleError;
use crate::geometry::AnkleGeometry;

/// Talar spring sites and the tibial surface to cast them onto.
#[derive(Clone, Debug)]
pub struct SpringBed {
    /// Talar triangle centres, m (talus at its original position).
    pub centres_m: Vec<DVec3>,
    /// Unit talar normals, towards the tibia.
    pub normals: Vec<DVec3>,
    /// Talar triangle areas, m2.
    pub areas_m2: Vec<f64>,
    tibia: Bvh,
    /// Tibial triangle each spring meets at ankle angle 0 (start of the walks).
    initial_hints: Vec<u32>,
    axis_point_m: DVec3,
    axis_direction: DVec3,
}

impl SpringBed {
    /// Prepares the springs of `geometry` (meshes validated here).
    ///
    /// # Errors
    /// [`AnkleError::BadMesh`] if either mesh fails [`stancelab_core::geometry::TriMesh::validate`]
    /// or the axis direction is not a unit vector.
    pub fn new(geometry: &AnkleGeometry) -> Result<Self, AnkleError> {
        geometry.talus.validate().map_err(|e| AnkleError::BadMesh {
            which: "talus",
            reason: e.to_string(),
        })?;
        // The tibia is only a ray-cast target: a triangle soup (non-manifold edges) will do.
        match geometry.tibia.validate() {
            Ok(()) | Err(MeshError::NonManifoldEdge { .. }) => {}
            Err(e) => {
                return Err(AnkleError::BadMesh {
                    which: "tibia",
                    reason: e.to_string(),
                })
            }
        }
        let axis_direction =
            geometry
                .axis_direction
                .try_normalize()
                .ok_or(AnkleError::BadMesh {
                    which: "ankle axis",
                    reason: "the axis direction is zero or not finite".into(),
                })?;
        let talus = &geometry.talus;
        let n = talus.len();
        let mut centres_m = Vec::with_capacity(n);
        let mut normals = Vec::with_capacity(n);
        let mut areas_m2 = Vec::with_capacity(n);
        for i in 0..n {
            let area_vector = talus.area_vector(i);
            centres_m.push(talus.centroid(i));
            normals.push(area_vector.normalize_or_zero());
            areas_m2.push(area_vector.length());
        }
        let tibia = Bvh::build(&geometry.tibia);
        // Seed the walks with one long cast (5 cm) per spring at angle 0.
        let initial_hints = centres_m
            .iter()
            .zip(&normals)
            .map(|(&c, &n)| tibia.first_hit(c, n, 0.05).map_or(0, |h| h.triangle))
            .collect();
        Ok(Self {
            centres_m,
            normals,
            areas_m2,
            tibia,
            initial_hints,
            axis_point_m: geometry.axis_point_m,
            axis_direction,
        })
    }

    /// Starting hints for [`SpringBed::lengths`].
    #[must_use]
    pub fn initial_hints(&self) -> Vec<u32> {
        self.initial_hints.clone()
    }

    /// Number of springs (talar triangles).
    #[must_use]
    pub fn len(&self) -> usize {
        self.centres_m.len()
    }

    /// True when there are no springs.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.centres_m.is_empty()
    }

    /// Spring lengths (m) with the tibia rotated by `angle_rad` about the ankle axis and the
    /// talus translated by `talus_offset_m`; `f64::INFINITY` where the normal does not meet the
    /// tibia within `max_m`. Rays are cast in the tibial frame, so the hierarchy is built once;
    /// `hints` (one per spring, from [`SpringBed::initial_hints`]) carries the last tibial
    /// triangle hit from call to call ([`Bvh::first_hit_from`]).
    pub fn lengths(
        &self,
        angle_rad: f64,
        talus_offset_m: DVec3,
        max_m: f64,
        out: &mut [f64],
        hints: &mut [u32],
    ) {
        // origin = R (c + offset - a) + a = R c + (R (offset - a) + a); a matrix rotates in
        // half the operations of the quaternion.
        let to_tibia = DMat3::from_quat(DQuat::from_axis_angle(self.axis_direction, -angle_rad));
        let shift = to_tibia * (talus_offset_m - self.axis_point_m) + self.axis_point_m;
        let springs = self
            .centres_m
            .iter()
            .zip(&self.normals)
            .zip(hints.iter_mut());
        for (slot, ((&c, &n), hint)) in out.iter_mut().zip(springs) {
            let origin = to_tibia * c + shift;
            let direction = to_tibia * n;
            *slot = self
                .tibia
                .first_hit_from(origin, direction, max_m, hint)
                .map_or(f64::INFINITY, |h| h.distance_m);
        }
    }
}
