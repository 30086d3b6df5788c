//! Writes the measured and simulated peak-pressure maps of a trial (and their difference) as
//! JSON, for looking at where a model misfits: `residual_maps TRIAL MODEL.json OUT.json`.

use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions};
use stancelab_trial::{read_any, ReadOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, trial, model, out] = args.as_slice() else {
        return Err("usage: residual_maps TRIAL MODEL.json OUT.json".into());
    };
    #[allow(clippy::disallowed_methods)]
    let bytes = std::fs::read(trial)?;
    let (trial, _) = read_any(&bytes, trial, &ReadOptions::default())?;
    #[allow(clippy::disallowed_methods)]
    let model: ModelConfig = serde_json::from_str(&std::fs::read_to_string(model)?)?;
    let prepared = prepare(&trial, &PrepareOptions::default())?;
    let sim = prepared.simulate(&model)?;
    let m = prepared.measured();
    let cells = m.rows * m.cols;
    let frames: Vec<usize> = (prepared.stance().first..prepared.stance().end).collect();
    let frame = |s: &[f64], f: usize| s[f * cells..(f + 1) * cells].to_vec();
    let doc = serde_json::json!({
        "rows": m.rows, "cols": m.cols, "frames": frames,
        "measured": frames.iter().map(|&f| frame(&m.frames_pa, f)).collect::<Vec<_>>(),
        "simulated": frames.iter().map(|&f| frame(&sim.simulated.frames_pa, f)).collect::<Vec<_>>(),
        "side": format!("{:?}", prepared.side()),
        "frame": format!("{:?}", prepared.frame()),
    });
    #[allow(clippy::disallowed_methods)]
    std::fs::write(out, serde_json::to_string(&doc)?)?;
    Ok(())
}
