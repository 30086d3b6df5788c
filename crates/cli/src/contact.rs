//! `stancelab contact`: evaluate a contact law on a rigid mesh over a pose sequence.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use serde::Serialize;
use stancelab_core::geometry::ContactElements;
use stancelab_core::laws::{ContactModel, ElementProperties, NormalLaw};
use stancelab_core::solve::{simulate_pose_driven, FrameSummary, PerElement, StanceResult};
use stancelab_meshio::Units;

use crate::io;
use crate::law_args::LawArgs;

/// Length unit of the mesh file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum UnitsArg {
    /// Detect from the mesh's size (a foot is 0.01-0.5 m across).
    Auto,
    /// Metres.
    M,
    /// Millimetres.
    Mm,
}

impl From<UnitsArg> for Units {
    fn from(u: UnitsArg) -> Self {
        match u {
            UnitsArg::Auto => Units::Auto,
            UnitsArg::M => Units::Metres,
            UnitsArg::Mm => Units::Millimetres,
        }
    }
}

/// Arguments of `stancelab contact`.
#[derive(Args, Debug)]
pub struct ContactArgs {
    /// Mesh file (STL, OBJ, VTP or legacy VTK), outward normals.
    #[arg(long)]
    pub mesh: PathBuf,
    /// Poses CSV: `t,x,y,z,qw,qx,qy,qz` and optionally `vx,vy,vz,wx,wy,wz`; SI units, lab frame z up.
    #[arg(long)]
    pub poses: PathBuf,
    /// Length unit of the mesh file.
    #[arg(long, value_enum, default_value = "auto")]
    pub units: UnitsArg,
    /// Also print every element's pressure (Pa) per frame.
    #[arg(long)]
    pub per_element: bool,
    #[command(flatten)]
    pub law: LawArgs,
}

/// One frame of the output.
#[derive(Serialize)]
pub struct FrameOut {
    /// Time, s.
    pub t: f64,
    /// Total force on the body, N.
    pub force: [f64; 3],
    /// Centre of pressure on z = 0, m; null without vertical load.
    pub cop: Option<[f64; 3]>,
    /// Loaded area, m2.
    pub contact_area: f64,
    /// Vertical moment about the centre of pressure, N m.
    pub free_moment: f64,
    /// Largest element pressure, Pa.
    pub peak_pressure: f64,
}

impl FrameOut {
    fn new(t: f64, s: &FrameSummary) -> Self {
        Self {
            t,
            force: s.force_n.to_array(),
            cop: s.cop_m.map(|c| c.to_array()),
            contact_area: s.contact_area_m2,
            free_moment: s.free_moment_nm,
            peak_pressure: s.peak_pressure_pa,
        }
    }
}

#[derive(Serialize)]
struct MeshOut {
    file: String,
    triangles: usize,
    units: &'static str,
    extent_m: f64,
}

#[derive(Serialize)]
struct ElementsOut {
    area: Vec<f64>,
    pressure: Vec<Vec<f64>>,
}

#[derive(Serialize)]
struct ContactOut {
    frames: Vec<FrameOut>,
    mesh: MeshOut,
    law: NormalLaw,
    #[serde(skip_serializing_if = "Option::is_none")]
    elements: Option<ElementsOut>,
}

/// Frames of a stance result as output rows.
pub fn frames_out(result: &StanceResult) -> Vec<FrameOut> {
    result
        .t_s
        .iter()
        .zip(&result.frames)
        .map(|(&t, s)| FrameOut::new(t, s))
        .collect()
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &ContactArgs) -> Result<serde_json::Value> {
    let imported = io::mesh(&args.mesh, args.units.into())?;
    let elements = ContactElements::from_mesh(&imported.mesh)?;
    let law = args.law.normal_law()?;
    let props = ElementProperties {
        tissue_thickness_m: Some(vec![args.law.thickness_m()?; elements.len()]),
        ..ElementProperties::default()
    };
    let model = ContactModel::new(law, args.law.friction_law()?, &elements, &props)?;
    let frames = io::poses(&args.poses)?;
    let result = simulate_pose_driven(
        &model,
        &elements,
        None,
        &frames,
        PerElement::when(args.per_element),
    )?;
    let elements_out = result.elements.as_ref().map(|series| ElementsOut {
        area: elements.areas_m2().to_vec(),
        pressure: series
            .pressure_pa
            .chunks(series.n_elements.max(1))
            .map(<[f64]>::to_vec)
            .collect(),
    });
    let out = ContactOut {
        frames: frames_out(&result),
        mesh: MeshOut {
            file: args.mesh.display().to_string(),
            triangles: imported.mesh.len(),
            units: imported.unit.name(),
            extent_m: io::extent_m(&imported.mesh),
        },
        law,
        elements: elements_out,
    };
    Ok(serde_json::to_value(out)?)
}
