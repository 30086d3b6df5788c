//! `stancelab sole`: write the parametric foot sole as a mesh file.

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use serde_json::json;
use stancelab_core::geometry::{Segment, Side, SoleMesh, SoleParams};
use stancelab_meshio::{write_obj, write_stl_binary};

use crate::io;

/// Which foot, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SideArg {
    /// Left foot.
    Left,
    /// Right foot.
    Right,
}

impl From<SideArg> for Side {
    fn from(s: SideArg) -> Self {
        match s {
            SideArg::Left => Side::Left,
            SideArg::Right => Side::Right,
        }
    }
}

/// Options that describe a parametric sole.
#[derive(Args, Clone, Debug)]
pub struct SoleArgs {
    /// Which foot.
    #[arg(long, value_enum, default_value = "right")]
    pub side: SideArg,
    /// Foot length, m.
    #[arg(long, default_value_t = 0.27, value_parser = crate::finite_f64)]
    pub length: f64,
    /// Foot width, m.
    #[arg(long, default_value_t = 0.10, value_parser = crate::finite_f64)]
    pub width: f64,
    /// Mesh refinement (1 = seed 000 resolution, 2 = edges half as long).
    #[arg(long, default_value_t = 1.0, value_parser = crate::finite_f64)]
    pub refinement: f64,
}

impl SoleArgs {
    /// Generates the sole.
    pub fn generate(&self) -> Result<SoleMesh> {
        let params = SoleParams {
            refinement: self.refinement,
            ..SoleParams::new(self.side.into(), self.length, self.width)
        };
        Ok(SoleMesh::generate(&params)?)
    }
}

/// Arguments of `stancelab sole`.
#[derive(Args, Debug)]
pub struct SoleCommand {
    #[command(flatten)]
    pub sole: SoleArgs,
    /// Write a closed body (sole plus a lid above it), as OpenSim's ElasticFoundationForce needs.
    #[arg(long)]
    pub closed: bool,
    /// With --closed, close only the foot segment (calcaneus to metatarsal heads), for rigid
    /// single-body comparisons where the toes would otherwise move with the foot.
    #[arg(long, requires = "closed")]
    pub foot_only: bool,
    /// Output mesh file, .obj or .stl (metres).
    #[arg(long)]
    pub out: PathBuf,
}

/// Writes the mesh and returns a summary.
pub fn run(args: &SoleCommand) -> Result<serde_json::Value> {
    let sole = args.sole.generate()?;
    let mesh = if args.closed && args.foot_only {
        sole.closed_segment(Segment::Foot).mesh
    } else if args.closed {
        sole.closed_body().mesh
    } else {
        sole.mesh.clone()
    };
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match ext.as_deref() {
        Some("obj") => write_obj(&mesh),
        Some("stl") => write_stl_binary(&mesh),
        _ => bail!(
            "{}: unknown mesh extension; use .obj or .stl",
            args.out.display()
        ),
    };
    io::write_bytes(&args.out, &bytes)?;
    let count = |s: Segment| sole.segment.iter().filter(|&&x| x == s).count();
    Ok(json!({
        "file": args.out.display().to_string(),
        "triangles": mesh.len(),
        "closed": args.closed,
        "sole_triangles": sole.mesh.len(),
        "foot_triangles": count(Segment::Foot),
        "toes_triangles": count(Segment::Toes),
        "foot_length_m": sole.params.foot_length_m,
        "foot_width_m": sole.params.foot_width_m,
        "mtp_axis_point_m": sole.mtp_axis_point.to_array(),
        "mtp_axis_direction": sole.mtp_axis_direction.to_array(),
    }))
}
