//! Seed 002 sensitivity finding (threshold matters far more than ligament modulus) on a coarse
//! grid, and the least-squares cylinder fit of the ankle axis (synthetic and the OpenSim talus).

use glam::{DQuat, DVec3};
use stancelab_ankle::sensitivity::{sensitivity, SensitivityGrid, SensitivityRun};
use stancelab_ankle::{default_stance, fit_cylinder, AnkleConfig, AnkleModel, ParametricAnkle};
use stancelab_core::geometry::TriMesh;

#[test]
fn threshold_dominates_ligament_modulus() {
    let model = AnkleModel::new(ParametricAnkle::default().build().expect("valid")).expect("valid");
    let grid = SensitivityGrid {
        threshold_steps: 3,
        modulus_steps: 3,
        ..SensitivityGrid::default()
    };
    let mut calls = 0;
    let s = sensitivity(
        &model,
        &default_stance(65),
        &AnkleConfig::default(),
        &grid,
        |done, total| {
            calls += 1;
            assert_eq!(total, 9);
            done <= total
        },
    )
    .expect("solves");
    assert_eq!(calls, 9);
    // Paper: 30 % across 2.5-4.5 mm, 3 % across 200-350 MPa; require the threshold effect to be
    // at least 5 times the modulus effect, and stiffer ligaments to lower the peak.
    assert!(
        s.threshold_change_percent.abs() > 5.0 * s.modulus_change_percent.abs(),
        "{s:?}"
    );
    assert!(
        s.modulus_change_percent < 0.0,
        "{}",
        s.modulus_change_percent
    );
    // More springs recruited at a longer threshold: lower peak.
    assert!(s.gradient_threshold_pa_per_m.iter().all(|&g| g < 0.0));
    // Cancelling stops the sweep with an error.
    assert!(sensitivity(
        &model,
        &default_stance(3),
        &AnkleConfig::default(),
        &grid,
        |_, _| false
    )
    .is_err());
}

/// EDEM peak pressure (Pa) on the 3 x 4 grid of `examples/grid_golden.rs`, printed by that
/// example at commit 40b76be, before the sweep was sped up (walk hints per point, packed
/// equilibrium, rows in parallel).
const GOLDEN_3X4_PA: [f64; 12] = [
    14275500.05674263,
    14081033.63398878,
    13899961.682932397,
    13710993.9229079,
    10023170.98087869,
    9892795.741105264,
    9750466.004448466,
    9636205.139383944,
    8602610.442212645,
    8499833.81899871,
    8400711.889016047,
    8299521.736379828,
];

#[test]
fn faster_grid_matches_the_old_surface() {
    let model = AnkleModel::new(ParametricAnkle::default().build().expect("valid")).expect("valid");
    let stance = default_stance(65);
    let base = AnkleConfig::default();
    let grid = SensitivityGrid {
        threshold_steps: 3,
        modulus_steps: 4,
        ..SensitivityGrid::default()
    };
    let swept = sensitivity(&model, &stance, &base, &grid, |_, _| true).expect("solves");
    // The same values as before the speed-up to 1e-9 relative (the ray-walk arithmetic now
    // divides once per ray: differences are rounding, seen 4e-16).
    for (new, old) in swept.peak_pressure_pa.iter().zip(GOLDEN_3X4_PA) {
        assert!((new - old).abs() <= 1e-9 * old, "{new} vs {old}");
    }
    // The Web Worker's node-by-node run gives the same bits as the (parallel) sweep: each
    // threshold row carries its own hints in both.
    let mut run = SensitivityRun::new(&grid).expect("valid");
    while run.step(&model, &stance, &base).expect("solves") {}
    let stepped = run.finish(&base).expect("done");
    assert_eq!(stepped.peak_pressure_pa, swept.peak_pressure_pa);
    // And each node equals a full simulate() with its settings (hints only pick where the
    // walks start; a ray on a shared edge may end in either triangle: 1e-12).
    for (k, &value) in swept.peak_pressure_pa.iter().enumerate() {
        let config = AnkleConfig {
            threshold_m: swept.thresholds_m[k / 4],
            ligament_modulus_pa: swept.moduli_pa[k % 4],
            ..base
        };
        let full = model.simulate(&stance, &config).expect("solves");
        let peak = full.peak_point().expect("points").peak_pressure_pa;
        assert!(
            (value - peak).abs() <= 1e-12 * peak,
            "node {k}: {value} vs {peak}"
        );
    }
}

#[test]
fn cylinder_fit_recovers_a_moved_dome() {
    let g = ParametricAnkle::default().build().expect("valid");
    let turn = DQuat::from_euler(glam::EulerRot::XYZ, 0.2, -0.3, 0.1);
    let shift = DVec3::new(0.01, -0.02, 0.03);
    let moved = TriMesh::new(
        g.talus
            .positions
            .iter()
            .map(|&p| turn * p + shift)
            .collect(),
        g.talus.triangles.clone(),
    );
    let fit = fit_cylinder(&moved, turn * DVec3::Y).expect("fits");
    // Vertices lie on the cylinder to rounding: the fit is exact to 1e-9 (m and rad).
    assert!((fit.radius_m - 0.020).abs() < 1e-9, "{}", fit.radius_m);
    assert!((fit.axis_direction - turn * DVec3::Y).length() < 1e-9);
    let off_axis = (fit.axis_point_m - shift)
        .cross(fit.axis_direction)
        .length();
    assert!(off_axis < 1e-9, "{off_axis}");
    assert!(fit.rms_residual_m < 1e-9);
}

#[test]
fn opensim_talus_dome_gives_a_plausible_axis() {
    // Real bone: the OpenSim gait2354 talus (194 triangles, metres, y up). Its trochlear dome is
    // the triangles facing up in the upper part; the fitted radius must be anatomical (15-30 mm,
    // Modenese et al. 2018 report about 20 mm) and the axis roughly medio-lateral (z in OpenSim).
    let bytes = stancelab_testdata::shared_bytes("data/real/opensim_gait/geometry/r_talus.vtp");
    let talus =
        stancelab_meshio::read_mesh(&bytes, Some("r_talus.vtp"), stancelab_meshio::Units::Metres)
            .expect("talus is a valid closed mesh")
            .mesh;
    let (lo, hi) = talus.bounds().expect("non-empty");
    let up = DVec3::Y;
    let cut = lo.y + 0.6 * (hi.y - lo.y);
    let dome: Vec<[u32; 3]> = (0..talus.len())
        .filter(|&i| talus.area_vector(i).normalize().dot(up) > 0.5 && talus.centroid(i).y > cut)
        .map(|i| talus.triangles[i])
        .collect();
    assert!(dome.len() >= 10, "{} dome triangles", dome.len());
    let dome = TriMesh::new(talus.positions.clone(), dome);
    let used: Vec<DVec3> = {
        let mut idx: Vec<u32> = dome.triangles.iter().flatten().copied().collect();
        idx.sort_unstable();
        idx.dedup();
        idx.iter().map(|&i| talus.positions[i as usize]).collect()
    };
    let surface = TriMesh::new(
        used.clone(),
        dome.triangles
            .iter()
            .map(|t| {
                t.map(|v| {
                    used.iter()
                        .position(|p| *p == talus.positions[v as usize])
                        .unwrap_or(0) as u32
                })
            })
            .collect(),
    );
    let fit = fit_cylinder(&surface, DVec3::Z).expect("fits");
    eprintln!(
        "OpenSim talus dome: {} triangles, radius {:.2} mm, axis {:?}, rms {:.2} mm",
        surface.len(),
        fit.radius_m * 1e3,
        fit.axis_direction,
        fit.rms_residual_m * 1e3
    );
    assert!((0.015..0.030).contains(&fit.radius_m), "{}", fit.radius_m);
    assert!(fit.axis_direction.z.abs() > 0.8, "{:?}", fit.axis_direction);
}
