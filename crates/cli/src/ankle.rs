//! `stancelab ankle`: tibiotalar cartilage pressure over stance with EDEM or DEM (seed
//! 002_e0727bf93a70e9fa.txt), optionally the threshold x ligament-modulus sensitivity grid, and
//! a timing mode for bench/ankle.mjs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use stancelab_ankle::sensitivity::{sensitivity, SensitivityGrid};
use stancelab_ankle::{
    default_stance, parse_curve_csv, parse_joint_reaction_sto, AnkleConfig, AnkleError,
    AnkleGeometry, AnkleModel, BoneImport, ContactModel, ParametricAnkle, StancePoint,
    StanceSolution,
};

/// Contact model on the command line.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ModelArg {
    /// Extended DEM: the talus tracks its translation (eq. 1).
    Edem,
    /// Classic DEM: the talus stays put (eq. 3).
    Dem,
}

/// Arguments of `stancelab ankle`.
#[derive(Args, Debug)]
pub struct AnkleArgs {
    /// Contact model.
    #[arg(long, value_enum, default_value = "edem")]
    pub model: ModelArg,
    /// Stance curve: CSV with the columns of seed 002 Table 1, or an OpenSim joint-reaction .sto.
    #[arg(long)]
    pub curve: Option<PathBuf>,
    /// Spring length threshold, mm.
    #[arg(long, default_value_t = 3.5, value_parser = crate::finite_f64)]
    pub threshold_mm: f64,
    /// Ligament Young's modulus, MPa.
    #[arg(long, default_value_t = 255.0, value_parser = crate::finite_f64)]
    pub ligament_mpa: f64,
    /// Real talus surface (whole bone in its OpenSim body frame, metres; .vtp/.stl/.obj), e.g.
    /// opensim_gait/geometry/r_talus.vtp of the shared data; needs --tibia.
    #[arg(long, requires = "tibia")]
    pub talus: Option<PathBuf>,
    /// Real tibia surface (OpenSim body frame, metres; may be non-manifold); needs --talus.
    #[arg(long, requires = "talus")]
    pub tibia: Option<PathBuf>,
    /// Also run the 20 x 20 sensitivity grid (threshold 2.5-4.5 mm x ligaments 200-350 MPa).
    #[arg(long)]
    pub sensitivity: bool,
    /// Time the 65-point EDEM and DEM stances and the grid instead (for bench/ankle.mjs).
    #[arg(long)]
    pub bench: bool,
    /// Print JSON (the only output format; accepted for symmetry with the other commands).
    #[arg(long)]
    pub json: bool,
}

fn read_curve(path: &Path) -> Result<Vec<StancePoint>> {
    let bytes = crate::io::read_bytes(path)?;
    let name = path.display().to_string();
    let is_sto = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("sto") || e.eq_ignore_ascii_case("mot"));
    Ok(if is_sto {
        parse_joint_reaction_sto(&bytes, &name, None)?
    } else {
        parse_curve_csv(&bytes, &name)?
    })
}

fn summary(s: &StanceSolution) -> Value {
    let peak = s.peak_point();
    json!({
        "model": s.model,
        "mean_contact_area_m2": s.mean_contact_area_m2(),
        "max_peak_pressure_pa": peak.map(|p| p.peak_pressure_pa),
        "max_peak_stance_percent": peak.map(|p| p.stance_percent),
        "max_peak_location_m": peak.and_then(|p| p.peak_location_m),
        "points": s.points,
    })
}

/// Runs `stancelab ankle`.
///
/// # Errors
/// Unreadable or malformed curve files, invalid settings and solver errors, with the fix.
pub fn run(args: &AnkleArgs) -> Result<Value> {
    let stance = match &args.curve {
        Some(path) => read_curve(path)?,
        None => default_stance(65),
    };
    let (geometry, bones) = match (&args.talus, &args.tibia) {
        (Some(talus), Some(tibia)) => {
            let (t, b) = (crate::io::read_bytes(talus)?, crate::io::read_bytes(tibia)?);
            let (tn, bn) = (talus.display().to_string(), tibia.display().to_string());
            let (g, report) =
                AnkleGeometry::from_mesh_bytes((&t, &tn), (&b, &bn), &BoneImport::default())?;
            (g, Some(report))
        }
        _ => (ParametricAnkle::default().build()?, None),
    };
    let model = AnkleModel::new(geometry)?;
    let config = AnkleConfig {
        model: match args.model {
            ModelArg::Edem => ContactModel::Edem,
            ModelArg::Dem => ContactModel::Dem,
        },
        threshold_m: args.threshold_mm * 1e-3,
        ligament_modulus_pa: args.ligament_mpa * 1e6,
        ..AnkleConfig::default()
    };
    if args.bench {
        return bench(&model, &stance, &config);
    }
    let solution = model.simulate(&stance, &config).map_err(with_flag_hint)?;
    let mut out = json!({
        "talar_triangles": model.bed.len(),
        "bones": bones,
        "threshold_m": config.threshold_m,
        "ligament_modulus_pa": config.ligament_modulus_pa,
        "stance": summary(&solution),
    });
    if args.sensitivity {
        let surface = sensitivity(
            &model,
            &stance,
            &config,
            &SensitivityGrid::default(),
            |_, _| true,
        )?;
        out["sensitivity"] = serde_json::to_value(surface)?;
    }
    Ok(out)
}

/// Adds the command-line flag that fixes an ankle error, where there is one.
fn with_flag_hint(e: AnkleError) -> anyhow::Error {
    match e {
        AnkleError::NoSprings { .. } => anyhow::anyhow!("{e} (--threshold-mm)"),
        e => e.into(),
    }
}

fn time_ms(mut f: impl FnMut() -> Result<()>, repeat: usize) -> Result<(f64, f64)> {
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        f()?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[0], times[times.len() / 2]))
}

fn bench(model: &AnkleModel, stance: &[StancePoint], config: &AnkleConfig) -> Result<Value> {
    let edem = AnkleConfig {
        model: ContactModel::Edem,
        ..*config
    };
    let dem = AnkleConfig {
        model: ContactModel::Dem,
        ..*config
    };
    let (edem_min, edem_median) = time_ms(
        || {
            std::hint::black_box(model.simulate(stance, &edem)?);
            Ok(())
        },
        20,
    )?;
    let (dem_min, dem_median) = time_ms(
        || {
            std::hint::black_box(model.simulate(stance, &dem)?);
            Ok(())
        },
        20,
    )?;
    let t0 = Instant::now();
    let grid = sensitivity(
        model,
        stance,
        config,
        &SensitivityGrid::default(),
        |_, _| true,
    )?;
    let grid_ms = t0.elapsed().as_secs_f64() * 1e3;
    Ok(json!({
        "springs": model.bed.len(),
        "points": stance.len(),
        "edem_stance_ms": { "min": edem_min, "median": edem_median },
        "dem_stance_ms": { "min": dem_min, "median": dem_median },
        "edem_over_dem": edem_median / dem_median,
        "grid_runs": grid.peak_pressure_pa.len(),
        "grid_ms": grid_ms,
        "grid_over_dem_stance": grid_ms / dem_median,
        "threshold_change_percent": grid.threshold_change_percent,
        "modulus_change_percent": grid.modulus_change_percent,
    }))
}
