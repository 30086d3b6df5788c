//! Closed form: a rigid cylinder (the talar dome) in a conforming cylindrical seat with a
//! uniform cartilage gap `h`, loaded straight up. A Winkler bed of modulus `E' / h` (eq. 2)
//! compresses by `u cos(phi)`, so `F = (E' u / h) W R (a + sin a cos a)` over the arc
//! `[-a, a]` of width `W`, and the peak pressure at the top is `F / (W R (a + sin a cos a))`.

use glam::DVec3;
use stancelab_ankle::{
    AnkleConfig, AnkleModel, Cartilage, ContactModel, ParametricAnkle, StancePoint,
};

const GAP_M: f64 = 0.002;
const LOAD_N: f64 = 2000.0;

fn conforming(arc_cells: usize, width_cells: usize) -> ParametricAnkle {
    let talar_cell_m = 0.038 / arc_cells as f64;
    ParametricAnkle {
        arc_cells,
        width_cells,
        min_gap_m: GAP_M,
        ap_curvature_per_m: 0.0,
        ml_curvature_per_m: 0.0,
        lateral_slope: 0.0,
        depressions: vec![],
        tibia_cell_m: talar_cell_m,
        // Symmetric plafond: its facets mirror about the top, like the talus's.
        angle_range_rad: (-0.4, 0.4),
        ..ParametricAnkle::default()
    }
}

/// Relative errors of (peak pressure, displacement) against the closed form.
fn errors(params: &ParametricAnkle, model_kind: ContactModel) -> (f64, f64) {
    let mut geometry = params.build().expect("valid");
    geometry.ligaments.clear();
    let model = AnkleModel::new(geometry).expect("valid");
    let load = StancePoint {
        stance_percent: 0.0,
        angle_rad: 0.0,
        force_n: DVec3::new(0.0, 0.0, LOAD_N),
    };
    let config = AnkleConfig {
        model: model_kind,
        ligament_modulus_pa: 0.0,
        ..AnkleConfig::default()
    };
    let s = model.simulate(&[load], &config).expect("solves");
    let p = &s.points[0];
    let a = 0.5 * params.talar_arc_m / params.talar_radius_m;
    let support_m2 =
        params.talar_width_m * params.talar_radius_m * (a + libm::sin(a) * libm::cos(a));
    let peak_pa = LOAD_N / support_m2;
    let u_m = peak_pa * GAP_M / Cartilage::default().aggregate_modulus_pa();
    let d = DVec3::from(p.talus_displacement_m);
    // Symmetric load; every quad is split along the same diagonal, so the facets are not mirror
    // images about the top: sideways motion of the order of the chord error (below 0.2 %).
    assert!(
        d.x.abs() < 2e-3 * d.z && d.y.abs() < 1e-9 * d.z,
        "sideways motion: {d}"
    );
    (
        (p.peak_pressure_pa - peak_pa).abs() / peak_pa,
        (d.z - u_m).abs() / u_m,
    )
}

#[test]
fn matches_winkler_solution_and_converges() {
    // Facets are chords: areas, normals and ray lengths carry O(cell^2) errors.
    let coarse = errors(&conforming(38, 25), ContactModel::Dem);
    let fine = errors(&conforming(76, 50), ContactModel::Dem);
    eprintln!("relative errors (peak, rise): coarse {coarse:?}, fine {fine:?}");
    // Default resolution (0.5 mm cells on a 20 mm radius): within 0.15 % of the closed form
    // (seen: peak 0.07 %, rise 0.10 %).
    assert!(fine.0 < 1.5e-3 && fine.1 < 1.5e-3, "{fine:?}");
    // Halving the cells (talus and tibia) cuts the rise error by at least 1.5 (seen: 1.9). The
    // peak is sampled at the centroid nearest the top, whose offset halves too while the chord
    // areas err the other way: it stays within 0.1 % at both resolutions.
    assert!(coarse.1 > 1.5 * fine.1, "{coarse:?} -> {fine:?}");
    assert!(coarse.0 < 1e-3 && fine.0 < 1e-3, "{coarse:?} -> {fine:?}");
    // One point from rest: EDEM and DEM coincide.
    let edem = errors(&conforming(76, 50), ContactModel::Edem);
    assert!((edem.0 - fine.0).abs() < 1e-12 && (edem.1 - fine.1).abs() < 1e-12);
}
