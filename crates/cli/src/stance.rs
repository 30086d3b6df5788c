//! `stancelab stance`: simulate a stance of the parametric sole, load- or pose-driven.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::ContactElements;
use stancelab_core::laws::{ContactModel, ElementProperties, RegionalModuli};
use stancelab_core::solve::{
    simulate_load_driven, simulate_pose_driven, LoadDrivenOptions, LoadFrame, PerElement,
    StanceResult,
};
use stancelab_trial::read_loads_csv;

use crate::contact::{frames_out, FrameOut};
use crate::io;
use crate::law_args::{LawArgs, LawName};
use crate::sole::SoleArgs;

/// How the stance is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Drive {
    /// Solve height, pitch and roll per frame to match measured vertical force and centre of
    /// pressure (--loads, or the built-in synthetic walking stance).
    Loads,
    /// Prescribed foot poses (--poses).
    Poses,
}

/// Arguments of `stancelab stance`.
#[derive(Args, Debug)]
pub struct StanceArgs {
    #[command(flatten)]
    pub sole: SoleArgs,
    #[command(flatten)]
    pub law: LawArgs,
    /// Use seed 003's regional moduli with seed 002 eq. 2 and the sole's tissue thickness
    /// (replaces --stiffness for --law dem).
    #[arg(long)]
    pub regional_stiffness: bool,
    /// Drive mode.
    #[arg(long, value_enum, default_value = "loads")]
    pub drive: Drive,
    /// Loads CSV with header `t,fz,cop_x,cop_y` and optionally `mtp_deg` (s, N, m, m, degrees); default: the
    /// built-in synthetic walking stance.
    #[arg(long)]
    pub loads: Option<PathBuf>,
    /// Poses CSV for --drive poses (as for `stancelab contact`).
    #[arg(long)]
    pub poses: Option<PathBuf>,
    /// Body mass for the built-in walking stance, kg.
    #[arg(long, default_value_t = 72.0, value_parser = crate::finite_f64)]
    pub body_mass: f64,
    /// Also print every element's pressure (Pa) per frame.
    #[arg(long)]
    pub per_element: bool,
    /// Write the foot's (solved) poses with velocities as a poses CSV, for `stancelab contact`.
    #[arg(long)]
    pub write_poses: Option<PathBuf>,
}

#[derive(Serialize)]
struct KinematicsOut {
    t: f64,
    position: [f64; 3],
    orientation_wxyz: [f64; 4],
    mtp_angle: f64,
}

#[derive(Serialize)]
struct StanceOut {
    frames: Vec<FrameOut>,
    kinematics: Vec<KinematicsOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    element_pressure: Option<Vec<Vec<f64>>>,
    triangles: usize,
}

/// Reads a loads CSV (`stancelab_trial::read_loads_csv`) into load frames with a flat start pose.
fn read_loads(path: &Path) -> Result<Vec<LoadFrame>> {
    let bytes = io::read_bytes(path)?;
    Ok(read_loads_csv(&bytes, &path.display().to_string())?)
}

/// Simulates and returns the stance result with the element count.
pub fn simulate(args: &StanceArgs) -> Result<(StanceResult, usize)> {
    let sole = args.sole.generate()?;
    let elements = ContactElements::from_sole(&sole)?;
    let mut props = ElementProperties {
        tissue_thickness_m: Some(sole.tissue_thickness_m.clone()),
        ..ElementProperties::default()
    };
    if args.regional_stiffness {
        if args.law.law != LawName::Dem {
            bail!("--regional-stiffness applies to --law dem only");
        }
        props.stiffness_pa_per_m = Some(
            RegionalModuli::default().element_stiffness(&sole.region, &sole.tissue_thickness_m)?,
        );
    }
    let model = ContactModel::new(
        args.law.normal_law()?,
        args.law.friction_law()?,
        &elements,
        &props,
    )?;
    let hinge = sole.hinge();
    let result = match args.drive {
        Drive::Loads => {
            let frames = match &args.loads {
                Some(path) => read_loads(path)?,
                None => WalkingStance {
                    body_mass_kg: args.body_mass,
                    ..WalkingStance::default()
                }
                .load_frames(&sole),
            };
            let options = LoadDrivenOptions::default();
            simulate_load_driven(
                &model,
                &elements,
                Some(&hinge),
                &frames,
                &options,
                PerElement::when(args.per_element),
            )?
        }
        Drive::Poses => {
            let Some(path) = &args.poses else {
                bail!("--drive poses needs --poses FILE.csv");
            };
            let frames = io::poses(path)?;
            simulate_pose_driven(
                &model,
                &elements,
                Some(&hinge),
                &frames,
                PerElement::when(args.per_element),
            )?
        }
    };
    Ok((result, elements.len()))
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &StanceArgs) -> Result<serde_json::Value> {
    let (result, triangles) = simulate(args)?;
    if let Some(path) = &args.write_poses {
        let mut csv = String::from("t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n");
        for k in &result.kinematics {
            let (p, q) = (k.foot.position_m, k.foot.orientation);
            let (v, w) = (k.foot.linear_velocity_m_s, k.foot.angular_velocity_rad_s);
            let row = [
                k.t_s, p.x, p.y, p.z, q.w, q.x, q.y, q.z, v.x, v.y, v.z, w.x, w.y, w.z,
            ];
            let fields: Vec<String> = row.iter().map(f64::to_string).collect();
            csv.push_str(&fields.join(","));
            csv.push('\n');
        }
        io::write_bytes(path, csv.as_bytes())?;
    }
    let out = StanceOut {
        frames: frames_out(&result),
        kinematics: result
            .kinematics
            .iter()
            .map(|k| KinematicsOut {
                t: k.t_s,
                position: k.foot.position_m.to_array(),
                orientation_wxyz: {
                    let q = k.foot.orientation;
                    [q.w, q.x, q.y, q.z]
                },
                mtp_angle: k.mtp_angle_rad,
            })
            .collect(),
        element_pressure: result.elements.as_ref().map(|s| {
            s.pressure_pa
                .chunks(s.n_elements.max(1))
                .map(<[f64]>::to_vec)
                .collect()
        }),
        triangles,
    };
    Ok(serde_json::to_value(out)?)
}
