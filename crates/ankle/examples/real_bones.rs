//! EDEM and DEM stances on the OpenSim talus and tibia of the shared data:
//! `cargo run --release -p stancelab-ankle --example real_bones -- [GEOMETRY_DIR] [MIN_GAP_MM]`.
use stancelab_ankle::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).map_or_else(
        || stancelab_testdata::shared_path("data/real/opensim_gait/geometry"),
        std::path::PathBuf::from,
    );
    let gap = std::env::args().nth(2).and_then(|g| g.parse::<f64>().ok());
    let talus = stancelab_testdata::read_path(&dir.join("r_talus.vtp"))?;
    let tibia = stancelab_testdata::read_path(&dir.join("r_tibia.vtp"))?;
    let import = BoneImport {
        min_gap_m: gap.map(|g| g * 1e-3),
        axis: if std::env::args().nth(3).as_deref() == Some("joint") {
            AxisSource::Joint
        } else {
            AxisSource::Cylinder
        },
        ..BoneImport::default()
    };
    let (geometry, report) =
        AnkleGeometry::from_mesh_bytes((&talus, "r_talus.vtp"), (&tibia, "r_tibia.vtp"), &import)?;
    println!("{report:?}");
    let mean = geometry.talus.total_area() / geometry.talus.len() as f64;
    println!(
        "talus {} triangles, mean {:.4} mm2; plafond {} triangles",
        geometry.talus.len(),
        mean * 1e6,
        geometry.tibia.len()
    );
    let model = AnkleModel::new(geometry)?;
    let stance = default_stance(65);
    for m in [ContactModel::Edem, ContactModel::Dem] {
        let s = model.simulate(
            &stance,
            &AnkleConfig {
                model: m,
                ..AnkleConfig::default()
            },
        )?;
        println!("{m:?} mean area {:.3} cm2", s.mean_contact_area_m2() * 1e4);
        for p in s.points.iter().step_by(8) {
            println!(
                "{:5.1}% ang {:6.2} F {:7.1} area {:5.2} cm2 peak {:5.2} MPa at {:?} disp {:?} nom {} act {}",
                p.stance_percent,
                p.angle_rad.to_degrees(),
                p.force_n[2],
                p.contact_area_m2 * 1e4,
                p.peak_pressure_pa / 1e6,
                p.peak_location_m.map(|l| l.map(|v| (v * 1e4).round() / 10.0)),
                p.talus_displacement_m.map(|x| (x * 1e6).round() / 1e3),
                p.nominal_springs,
                p.active_springs
            );
        }
        if let Some(pk) = s.peak_point() {
            let i = s
                .points
                .iter()
                .position(|p| std::ptr::eq(p, pk))
                .unwrap_or(0);
            let offset = if m == ContactModel::Edem && i > 0 {
                glam::DVec3::from(s.points[i - 1].talus_displacement_m)
            } else {
                glam::DVec3::ZERO
            };
            let mut h = vec![0.0; model.bed.len()];
            let mut hints = model.bed.initial_hints();
            model
                .bed
                .lengths(pk.angle_rad, offset, 0.05, &mut h, &mut hints);
            let tri = pk.peak_triangle.unwrap_or(0) as usize;
            let mut sorted: Vec<f64> = h.iter().copied().filter(|x| x.is_finite()).collect();
            sorted.sort_by(f64::total_cmp);
            println!(
                "peak triangle {tri}: h {:.4} mm, area {:.4} mm2, normal {:?}; shortest springs {:?} mm",
                h[tri] * 1e3,
                model.bed.areas_m2[tri] * 1e6,
                model.bed.normals[tri],
                sorted.iter().take(5).map(|x| (x * 1e6).round() / 1e3).collect::<Vec<_>>()
            );
            println!(
                "peak {:.2} MPa at {:.1}% at {:?} mm",
                pk.peak_pressure_pa / 1e6,
                pk.stance_percent,
                pk.peak_location_m
                    .map(|l| l.map(|v| (v * 1e4).round() / 10.0))
            );
        }
    }
    Ok(())
}
