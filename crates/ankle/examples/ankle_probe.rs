//! Prints the default EDEM and DEM stance summaries every fourth point and the ray-cast time
//! (used to calibrate the parametric ankle): `cargo run --release -p stancelab-ankle --example ankle_probe`.
use stancelab_ankle::*;
fn main() -> Result<(), AnkleError> {
    let model = AnkleModel::new(ParametricAnkle::default().build()?)?;
    let stance = default_stance(65);
    let mut out = vec![0.0; model.bed.len()];
    let mut hints = model.bed.initial_hints();
    let t0 = std::time::Instant::now();
    for sp in &stance {
        model.bed.lengths(
            sp.angle_rad,
            glam::DVec3::ZERO,
            0.0035,
            &mut out,
            &mut hints,
        );
    }
    println!("rays {:?}", t0.elapsed());
    for m in [ContactModel::Edem, ContactModel::Dem] {
        let t0 = std::time::Instant::now();
        let s = model.simulate(
            &stance,
            &AnkleConfig {
                model: m,
                ..AnkleConfig::default()
            },
        )?;
        let dt = t0.elapsed();
        println!(
            "{m:?} {:?} mean area {:.3} cm2",
            dt,
            s.mean_contact_area_m2() * 1e4
        );
        for p in s.points.iter().step_by(4) {
            println!(
                "{:5.1}% ang {:6.2} F {:7.1} area {:5.2} cm2 peak {:5.2} MPa at {:?} disp {:?} nom {} act {} it {}",
                p.stance_percent, p.angle_rad.to_degrees(), p.force_n[2], p.contact_area_m2 * 1e4,
                p.peak_pressure_pa / 1e6, p.peak_location_m.map(|l| [(l[0]*1e3).round(), (l[1]*1e3).round()]),
                p.talus_displacement_m.map(|x| (x * 1e6).round() / 1e3), p.nominal_springs, p.active_springs, p.iterations
            );
        }
        let pk = s.peak_point().unwrap();
        println!(
            "peak {:.2} MPa at {:.1}%",
            pk.peak_pressure_pa / 1e6,
            pk.stance_percent
        );
    }
    Ok(())
}
