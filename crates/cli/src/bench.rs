//! `stancelab bench`: timings of the solvers, for the benchmark scripts (bench/).
//!
//! Prints times measured in this process only; ratios against other implementations are
//! formed by `bench/contact.mjs`, which runs them all in one script.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::{Args, Subcommand};
use serde_json::json;
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::ContactElements;
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw,
};
use stancelab_core::solve::{
    simulate_load_driven, simulate_pose_driven, LoadDrivenOptions, PerElement,
};

use crate::contact::UnitsArg;
use crate::io;
use crate::sole::SoleArgs;

/// Arguments of `stancelab bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
    /// Timed repetitions (the fastest and the median are reported).
    #[arg(long, global = true, default_value_t = 50)]
    pub repeat: usize,
}

/// What to time.
#[derive(Subcommand, Debug)]
pub enum BenchWhat {
    /// Pose-driven linear law on a mesh over a pose file (the OpenSim comparison case).
    Contact {
        /// Mesh file.
        #[arg(long)]
        mesh: PathBuf,
        /// Poses CSV.
        #[arg(long)]
        poses: PathBuf,
        /// Stiffness per unit area, Pa/m.
        #[arg(long, default_value_t = 2.0e7)]
        stiffness: f64,
        /// Dissipation, s/m.
        #[arg(long, default_value_t = 0.0)]
        dissipation: f64,
        /// Mesh units.
        #[arg(long, value_enum, default_value = "auto")]
        units: UnitsArg,
    },
    /// Load-driven against pose-driven on the default walking stance of the parametric sole.
    Stance {
        #[command(flatten)]
        sole: SoleArgs,
    },
}

/// Fastest and median seconds of `repeat` runs of `f`.
fn time<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    black_box(f());
    let mut t: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[0], t[t.len() / 2])
}

fn linear(k: f64, c: f64) -> NormalLaw {
    NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m: k,
        dissipation_s_per_m: c,
    })
}

/// Runs the benchmark and returns its timings.
pub fn run(args: &BenchArgs) -> Result<serde_json::Value> {
    match &args.what {
        BenchWhat::Contact {
            mesh,
            poses,
            stiffness,
            dissipation,
            units,
        } => {
            let imported = io::mesh(mesh, (*units).into())?;
            let elements = ContactElements::from_mesh(&imported.mesh)?;
            let model = ContactModel::new(
                linear(*stiffness, *dissipation),
                Friction::None,
                &elements,
                &ElementProperties::default(),
            )?;
            let frames = io::poses(poses)?;
            let run = |keep| {
                simulate_pose_driven(&model, &elements, None, &frames, PerElement::when(keep))
            };
            let (fast, median) = time(args.repeat, || run(false));
            let (fast_elements, _) = time(args.repeat, || run(true));
            let per = (elements.len() * frames.len()) as f64;
            Ok(json!({
                "case": "contact",
                "elements": elements.len(),
                "frames": frames.len(),
                "seconds_per_stance": fast,
                "seconds_per_stance_median": median,
                "ns_per_element_frame": fast / per * 1e9,
                "ns_per_element_frame_with_element_output": fast_elements / per * 1e9,
            }))
        }
        BenchWhat::Stance { sole } => {
            let sole = sole.generate()?;
            let elements = ContactElements::from_sole(&sole)?;
            let model = ContactModel::new(
                linear(4e7, 0.3),
                Friction::None,
                &elements,
                &ElementProperties::default(),
            )?;
            let hinge = sole.hinge();
            let loads = WalkingStance::default().load_frames(&sole);
            let options = LoadDrivenOptions::default();
            let solve = || {
                simulate_load_driven(
                    &model,
                    &elements,
                    Some(&hinge),
                    &loads,
                    &options,
                    PerElement::Drop,
                )
            };
            let solved = solve()?;
            let (load_fast, _) = time(args.repeat, solve);
            let (pose_fast, _) = time(args.repeat, || {
                simulate_pose_driven(
                    &model,
                    &elements,
                    Some(&hinge),
                    &solved.kinematics,
                    PerElement::Drop,
                )
            });
            let per = (elements.len() * loads.len()) as f64;
            Ok(json!({
                "case": "stance",
                "elements": elements.len(),
                "frames": loads.len(),
                "pose_driven_seconds": pose_fast,
                "load_driven_seconds": load_fast,
                "pose_driven_ns_per_element_frame": pose_fast / per * 1e9,
                "load_driven_ns_per_element_frame": load_fast / per * 1e9,
                "load_over_pose": load_fast / pose_fast,
            }))
        }
    }
}
