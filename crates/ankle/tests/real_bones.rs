//! Real bones: the OpenSim talus and tibia of the shared data, cut to their articular
//! regions, placed by the Rajagopal ankle joint and refined ([`stancelab_ankle::bones`]), run
//! through the default 65-point stance with EDEM and DEM.

use glam::DVec3;
use stancelab_ankle::{
    default_stance, AnkleConfig, AnkleError, AnkleGeometry, AnkleModel, BoneImport, ContactModel,
    StanceSolution,
};
use stancelab_core::geometry::TriMesh;

/// An OpenSim bone of the shared data, or `None` (the test skips) when it is missing.
fn shared(name: &str) -> Option<Vec<u8>> {
    stancelab_testdata::read_shared(&format!("data/real/opensim_gait/geometry/{name}"))
}

fn bones() -> Option<(Vec<u8>, Vec<u8>)> {
    Some((shared("r_talus.vtp")?, shared("r_tibia.vtp")?))
}

fn run(model: &AnkleModel, kind: ContactModel) -> StanceSolution {
    let config = AnkleConfig {
        model: kind,
        ..AnkleConfig::default()
    };
    model
        .simulate(&default_stance(65), &config)
        .expect("the real-bone stance solves")
}

#[test]
fn opensim_bones_run_the_default_stance() {
    let Some((talus, tibia)) = bones() else {
        return;
    };
    let (geometry, report) = AnkleGeometry::from_mesh_bytes(
        (&talus, "r_talus.vtp"),
        (&tibia, "r_tibia.vtp"),
        &BoneImport::default(),
    )
    .expect("the shared bones import");
    let n = geometry.talus.len();
    let mean_mm2 = geometry.talus.total_area() / n as f64 * 1e6;
    eprintln!("{report:?}\ntalus {n} triangles, mean {mean_mm2:.4} mm2");
    // Seed 002: 7617 triangles of 0.15 mm2; the dome here is 1289 mm2, so about 8600. Rounding
    // n = round(sqrt(A / 0.15 mm2)) per facet keeps the mean within 5 %.
    assert!((6000..11000).contains(&n), "{n}");
    assert!((mean_mm2 - 0.15).abs() < 0.0075, "{mean_mm2}");
    // The placement moved the shortest spring to 1.75 mm (fixed-point to 1e-9 m).
    let model = AnkleModel::new(geometry).expect("valid geometry");
    let mut lengths = vec![0.0; model.bed.len()];
    let mut hints = model.bed.initial_hints();
    model
        .bed
        .lengths(0.0, DVec3::ZERO, 0.05, &mut lengths, &mut hints);
    let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((shortest - 1.75e-3).abs() < 1e-8, "{shortest}");

    let edem = run(&model, ContactModel::Edem);
    let dem = run(&model, ContactModel::Dem);
    for s in [&edem, &dem] {
        assert_eq!(s.points.len(), 65);
        for p in &s.points {
            let f = DVec3::from(p.force_n);
            let residual =
                (f - DVec3::from(p.spring_force_n) + DVec3::from(p.ligament_force_n)).length();
            // Same tolerance as the parametric ankle: 1e-6 of the load.
            assert!(residual <= 1e-6 * f.length().max(1.0), "{residual} N");
            assert!(p.active_springs > 0 && p.contact_area_m2 > 0.0);
        }
        let peak = s.peak_point().expect("points");
        eprintln!(
            "{:?}: mean area {:.2} cm2, peak {:.1} MPa at {:.0} % at {:?} mm",
            s.model,
            s.mean_contact_area_m2() * 1e4,
            peak.peak_pressure_pa / 1e6,
            peak.stance_percent,
            peak.peak_location_m
                .map(|l| l.map(|v| (v * 1e4).round() / 10.0))
        );
    }
    // Seed 002's first finding holds on real bones too: the tracking talus recruits more
    // springs (there 4.67 vs 4.18 cm2).
    assert!(
        edem.mean_contact_area_m2() > dem.mean_contact_area_m2(),
        "EDEM {} DEM {}",
        edem.mean_contact_area_m2(),
        dem.mean_contact_area_m2()
    );
    // The literature ranges the paper cites (2.7-6.2 cm2, 1.9-14 MPa) are not met on these
    // coarse, incongruent visualisation meshes; bones.rs documents the measured values and why.
}

#[test]
fn bones_that_do_not_face_each_other_are_refused() {
    let Some((talus, tibia)) = bones() else {
        return;
    };
    let read = |b: &[u8], soup: bool| {
        stancelab_meshio::read_mesh_with(
            b,
            &stancelab_meshio::ReadOptions {
                name: Some("bone.vtp"),
                units: stancelab_meshio::Units::Metres,
                drop_degenerate: false,
                allow_non_manifold: soup,
            },
        )
        .expect("reads")
        .mesh
    };
    let (talus, tibia) = (read(&talus, false), read(&tibia, true));
    // Talus 10 cm anterior of the tibia: no dome triangle meets the tibia.
    let away = TriMesh::new(
        talus
            .positions
            .iter()
            .map(|&p| p + DVec3::new(0.1, 0.0, 0.0))
            .collect(),
        talus.triangles.clone(),
    );
    let err =
        AnkleGeometry::from_meshes(&away, &tibia, &BoneImport::default()).expect_err("bones apart");
    assert!(
        matches!(err, AnkleError::NotFacing { which: "talus", .. }),
        "{err}"
    );
    assert!(err.to_string().contains("do not face each other"), "{err}");
    // Tibia upside down about its joint (rotated 180 degrees about x): nothing faces the dome.
    let flipped = TriMesh::new(
        tibia
            .positions
            .iter()
            .map(|&p| DVec3::new(p.x, -p.y - 0.8, -p.z))
            .collect(),
        tibia.triangles.clone(),
    );
    let err = AnkleGeometry::from_meshes(&talus, &flipped, &BoneImport::default())
        .expect_err("tibia flipped");
    assert!(matches!(err, AnkleError::NotFacing { .. }), "{err}");
    // The whole tibia is non-manifold: refused by the strict reader, accepted as a soup.
    let strict = stancelab_meshio::read_mesh(
        &shared("r_tibia.vtp").unwrap_or_default(),
        Some("r_tibia.vtp"),
        stancelab_meshio::Units::Metres,
    );
    assert!(strict.is_err());
}
