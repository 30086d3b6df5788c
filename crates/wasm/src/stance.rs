//! Stance simulations for JavaScript: a rigid mesh over poses, and the default walking stance
//! of the parametric sole with its pressure maps.

use glam::DVec2;
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::{ContactElements, Side, SoleMesh, SoleParams};
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw,
};
use stancelab_core::raster::{rasterize_frame, SensorGrid};
use stancelab_core::solve::{
    simulate_pose_driven, simulate_sole_stance, PerElement, StanceResult, TiltPivot,
};
use stancelab_core::{CoreError, InputError, MeshError};
use stancelab_meshio::{read_mesh, read_poses, MeshIoError, PoseError, Units};
use thiserror::Error;
use wasm_bindgen::prelude::{wasm_bindgen, JsError};

/// Numbers per frame in [`contact_stance`]'s output.
pub const CONTACT_FRAME_STRIDE: usize = 8;

/// Why a stance could not be simulated.
#[derive(Debug, Error)]
pub enum StanceError {
    /// The mesh file.
    #[error(transparent)]
    MeshFile(#[from] MeshIoError),
    /// The poses file.
    #[error("poses: {0}")]
    Poses(#[from] PoseError),
    /// The mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Parameters or frames.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Anything else of the core.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The pressure map.
    #[error(transparent)]
    Raster(#[from] stancelab_core::raster::RasterError),
    /// A side other than left or right.
    #[error("side `{0}` is neither `left` nor `right`")]
    Side(String),
    /// A frame past the end.
    #[error("frame {frame} does not exist: the stance has {frames} frames (0 to {last})", last = frames.saturating_sub(1))]
    Frame {
        /// Requested frame.
        frame: usize,
        /// Number of frames.
        frames: usize,
    },
}

/// The linear law (seed 000 eq. 1, stiffness Pa/m, dissipation s/m) bound to `elements` with
/// default element properties and no friction.
fn linear_model(
    elements: &ContactElements,
    stiffness_pa_per_m: f64,
    dissipation_s_per_m: f64,
) -> Result<ContactModel, InputError> {
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m,
        dissipation_s_per_m,
    });
    ContactModel::new(law, Friction::None, elements, &ElementProperties::default())
}

/// The linear law on a rigid mesh over a pose sequence, as `stancelab contact --law dem` does:
/// per frame `[t, fx, fy, fz, cop_x, cop_y, contact_area, free_moment]` (s, N, m, m2, N m;
/// the centre of pressure is NaN without load), frames one after another.
///
/// # Errors
/// [`StanceError`] for an unreadable mesh or poses file or invalid parameters.
pub fn contact_stance(
    mesh_bytes: &[u8],
    mesh_name: &str,
    poses_csv: &[u8],
    stiffness_pa_per_m: f64,
    dissipation_s_per_m: f64,
) -> Result<Vec<f64>, StanceError> {
    let contact = RigidContact::build(
        mesh_bytes,
        mesh_name,
        poses_csv,
        stiffness_pa_per_m,
        dissipation_s_per_m,
    )?;
    let result = contact.run()?;
    let mut out = Vec::with_capacity(result.frames.len() * CONTACT_FRAME_STRIDE);
    for (t, s) in result.t_s.iter().zip(&result.frames) {
        let cop = s.cop_m.map_or([f64::NAN; 2], |c| [c.x, c.y]);
        out.extend_from_slice(&[
            *t,
            s.force_n.x,
            s.force_n.y,
            s.force_n.z,
            cop[0],
            cop[1],
            s.contact_area_m2,
            s.free_moment_nm,
        ]);
    }
    Ok(out)
}

/// [`contact_stance`] for JavaScript: a `Float64Array` of 8 numbers per frame.
///
/// # Errors
/// Throws an `Error` naming the file, line or parameter at fault.
#[wasm_bindgen(js_name = contactStance)]
pub fn contact_stance_js(
    mesh_bytes: &[u8],
    mesh_name: &str,
    poses_csv: &[u8],
    stiffness_pa_per_m: f64,
    dissipation_s_per_m: f64,
) -> Result<Vec<f64>, JsError> {
    Ok(contact_stance(
        mesh_bytes,
        mesh_name,
        poses_csv,
        stiffness_pa_per_m,
        dissipation_s_per_m,
    )?)
}

/// The default walking stance of the parametric sole, load-driven with the linear law, and
/// its pressure maps on a 5 mm grid under the foot.
#[wasm_bindgen]
pub struct DefaultStance {
    sole: SoleMesh,
    result: StanceResult,
    grid: SensorGrid,
}

/// Pitch of the pressure-map grid, m (as an EMED plate).
pub const MAP_PITCH_M: f64 = 0.005;

impl DefaultStance {
    /// Simulates the stance.
    ///
    /// # Errors
    /// [`StanceError`] for a bad side or parameters.
    pub fn simulate(
        side: &str,
        stiffness_pa_per_m: f64,
        dissipation_s_per_m: f64,
    ) -> Result<Self, StanceError> {
        let side = match side {
            "left" => Side::Left,
            "right" => Side::Right,
            other => return Err(StanceError::Side(other.to_owned())),
        };
        let sole = SoleMesh::generate(&SoleParams::new(side, 0.27, 0.10))?;
        let elements = ContactElements::from_sole(&sole)?;
        let model = linear_model(&elements, stiffness_pa_per_m, dissipation_s_per_m)?;
        let loads = WalkingStance::default().load_frames(&sole);
        let result = simulate_sole_stance(
            &model,
            &sole,
            &elements,
            &loads,
            TiltPivot::default(),
            PerElement::Keep,
        )?;
        let length = sole.params.foot_length_m;
        let grid = SensorGrid {
            rows: (0.16 / MAP_PITCH_M).round() as usize,
            cols: ((length + 0.06) / MAP_PITCH_M).round() as usize,
            row_pitch_m: MAP_PITCH_M,
            col_pitch_m: MAP_PITCH_M,
            origin_m: DVec2::new(-0.03, -0.08),
            angle_rad: 0.0,
        };
        Ok(Self { sole, result, grid })
    }

    /// Pressure map of frame `k` on the grid, Pa, row-major (rows along lab y, columns along
    /// lab x), into `out`.
    ///
    /// # Errors
    /// [`StanceError::Frame`] past the last frame.
    pub fn map_into(&self, k: usize, out: &mut Vec<f64>) -> Result<(), StanceError> {
        let frames = self.result.frames.len();
        let (Some(kin), Some(series)) =
            (self.result.kinematics.get(k), self.result.elements.as_ref())
        else {
            return Err(StanceError::Frame { frame: k, frames });
        };
        let forces = series
            .normal_frame(k)
            .ok_or(StanceError::Frame { frame: k, frames })?;
        rasterize_frame(&self.sole, kin, forces, &self.grid, out)?;
        Ok(())
    }
}

#[wasm_bindgen]
impl DefaultStance {
    /// Simulates the default stance of a `"left"` or `"right"` foot with stiffness (Pa/m) and
    /// dissipation (s/m).
    ///
    /// # Errors
    /// Throws an `Error` for a bad side or parameters.
    #[wasm_bindgen(constructor)]
    pub fn new(
        side: &str,
        stiffness_pa_per_m: f64,
        dissipation_s_per_m: f64,
    ) -> Result<DefaultStance, JsError> {
        Ok(Self::simulate(
            side,
            stiffness_pa_per_m,
            dissipation_s_per_m,
        )?)
    }

    /// Number of frames.
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> usize {
        self.result.frames.len()
    }

    /// Map rows (lab y).
    #[wasm_bindgen(getter)]
    pub fn rows(&self) -> usize {
        self.grid.rows
    }

    /// Map columns (lab x).
    #[wasm_bindgen(getter)]
    pub fn cols(&self) -> usize {
        self.grid.cols
    }

    /// Map pitch, m.
    #[wasm_bindgen(getter, js_name = pitchM)]
    pub fn pitch_m(&self) -> f64 {
        MAP_PITCH_M
    }

    /// Per frame `[t, fz, cop_x, cop_y, contact_area, peak_pressure]` (s, N, m, m, m2, Pa).
    pub fn summary(&self) -> Vec<f64> {
        self.result
            .t_s
            .iter()
            .zip(&self.result.frames)
            .flat_map(|(t, s)| {
                let cop = s.cop_m.map_or([f64::NAN; 2], |c| [c.x, c.y]);
                [
                    *t,
                    s.force_n.z,
                    cop[0],
                    cop[1],
                    s.contact_area_m2,
                    s.peak_pressure_pa,
                ]
            })
            .collect()
    }

    /// Pressure map of frame `k`, kPa, row-major rows x cols, as a new `Float32Array`.
    ///
    /// # Errors
    /// Throws an `Error` past the last frame.
    #[wasm_bindgen(js_name = pressureMapKpa)]
    pub fn pressure_map_kpa(&self, frame: f64) -> Result<Vec<f32>, JsError> {
        let mut map = Vec::new();
        self.map_into(crate::js::index(frame, "frame")?, &mut map)?;
        Ok(map.iter().map(|p| (p * 1e-3) as f32).collect())
    }
}

/// A rigid mesh with the linear law and a pose sequence, kept in wasm memory so that the
/// simulation can be re-run without re-reading the files (the benchmark's and the page's
/// parameter-change path).
#[wasm_bindgen]
pub struct RigidContact {
    elements: ContactElements,
    model: ContactModel,
    frames: Vec<stancelab_core::solve::StanceFrame>,
}

impl RigidContact {
    /// Reads the mesh and poses and binds the linear law.
    ///
    /// # Errors
    /// [`StanceError`] naming the file, line or parameter at fault.
    pub fn build(
        mesh_bytes: &[u8],
        mesh_name: &str,
        poses_csv: &[u8],
        stiffness_pa_per_m: f64,
        dissipation_s_per_m: f64,
    ) -> Result<Self, StanceError> {
        let mesh = read_mesh(mesh_bytes, Some(mesh_name), Units::Auto)?.mesh;
        let elements = ContactElements::from_mesh(&mesh)?;
        let model = linear_model(&elements, stiffness_pa_per_m, dissipation_s_per_m)?;
        let frames = read_poses(poses_csv)?.stance_frames();
        Ok(Self {
            elements,
            model,
            frames,
        })
    }

    /// Simulates the stance (totals only).
    ///
    /// # Errors
    /// [`StanceError::Input`] if the frames are invalid.
    pub fn run(&self) -> Result<StanceResult, StanceError> {
        Ok(simulate_pose_driven(
            &self.model,
            &self.elements,
            None,
            &self.frames,
            PerElement::Drop,
        )?)
    }
}

#[wasm_bindgen]
impl RigidContact {
    /// Reads the mesh (STL, OBJ, VTP; units detected) and poses CSV and binds the linear law.
    ///
    /// # Errors
    /// Throws an `Error` naming the file, line or parameter at fault.
    #[wasm_bindgen(constructor)]
    pub fn new(
        mesh_bytes: &[u8],
        mesh_name: &str,
        poses_csv: &[u8],
        stiffness_pa_per_m: f64,
        dissipation_s_per_m: f64,
    ) -> Result<RigidContact, JsError> {
        Self::build(
            mesh_bytes,
            mesh_name,
            poses_csv,
            stiffness_pa_per_m,
            dissipation_s_per_m,
        )
        .map_err(|e| JsError::new(&stancelab_core::text::one_line(&e.to_string())))
    }

    /// Number of elements (mesh triangles).
    #[wasm_bindgen(getter)]
    pub fn elements(&self) -> usize {
        self.elements.len()
    }

    /// Number of frames.
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// Simulates the stance and returns the vertical force of each frame, N.
    ///
    /// # Errors
    /// Throws an `Error` if the frames are invalid.
    pub fn simulate(&self) -> Result<Vec<f64>, JsError> {
        Ok(self.run()?.frames.iter().map(|s| s.force_n.z).collect())
    }
}
