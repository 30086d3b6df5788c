//! Seed 002_e0727bf93a70e9fa.txt, Results, on the default parametric ankle and stance: what the
//! paper reports for EDEM versus DEM must hold for this model too.

use stancelab_ankle::{
    default_stance, AnkleConfig, AnkleModel, ContactModel, ParametricAnkle, StanceSolution,
};

fn run(model: &AnkleModel, kind: ContactModel) -> StanceSolution {
    let config = AnkleConfig {
        model: kind,
        ..AnkleConfig::default()
    };
    model
        .simulate(&default_stance(65), &config)
        .expect("default stance solves")
}

fn models() -> (AnkleModel, StanceSolution, StanceSolution) {
    let model = AnkleModel::new(ParametricAnkle::default().build().expect("valid")).expect("valid");
    let edem = run(&model, ContactModel::Edem);
    let dem = run(&model, ContactModel::Dem);
    (model, edem, dem)
}

#[test]
fn edem_contact_area_is_larger_than_dem_over_stance() {
    let (_, edem, dem) = models();
    // EDEM's talus sits closer to the tibia, so more springs are under the threshold while the
    // joint is loaded (15 to 90 % of stance, loads above 800 N). Below 100 N (heel strike) both
    // beds are the same to a few springs, and as the load falls after toe-off EDEM's talus moves
    // back and releases springs faster than DEM's fresh bed ("sharply shrinking afterwards").
    let smaller = edem
        .points
        .iter()
        .zip(&dem.points)
        .filter(|(e, d)| e.contact_area_m2 < d.contact_area_m2)
        .map(|(e, _)| e.stance_percent)
        .filter(|p| (15.0..=90.0).contains(p))
        .collect::<Vec<_>>();
    assert!(smaller.is_empty(), "EDEM smaller at {smaller:?} %");
    let (me, md) = (edem.mean_contact_area_m2(), dem.mean_contact_area_m2());
    // Paper: 4.67 vs 4.18 cm2, EDEM 11 % larger; require at least 5 %.
    assert!(me > 1.05 * md, "EDEM {me} DEM {md}");
    // Literature range the paper cites: 2.7 to 6.2 cm2.
    for m in [me, md] {
        assert!((2.7e-4..=6.2e-4).contains(&m), "mean area {m} m2");
    }
}

#[test]
fn peak_pressure_near_80_percent_on_the_anterior_talus() {
    let (_, edem, dem) = models();
    let edem_peak = edem.peak_point().expect("points").peak_pressure_pa;
    // Literature range the paper cites for its EDEM result: 1.9 to 14 MPa.
    assert!((1.9e6..=14e6).contains(&edem_peak), "{edem_peak}");
    for s in [&edem, &dem] {
        let peak = s.peak_point().expect("points");
        // Paper: maximum at 78-80 % of stance (the load peak of Table 1 is at 78 %).
        assert!(
            (72.0..=88.0).contains(&peak.stance_percent),
            "{}",
            peak.stance_percent
        );
        // Anterior talus: x > 0 in the ankle frame.
        let at = peak.peak_location_m.expect("active");
        assert!(at[0] > 0.0, "peak at x = {} m", at[0]);
    }
}

#[test]
fn talus_rises_a_fraction_of_a_millimetre_and_moves_back() {
    let (_, edem, _) = models();
    let peak = edem.peak_point().expect("points");
    let rise_m = peak.talus_displacement_m[2];
    // Paper: 0.57 mm superior at 80 %; "a fraction of a millimetre".
    assert!((0.1e-3..1.0e-3).contains(&rise_m), "{rise_m}");
    let last = edem.points.last().expect("points").talus_displacement_m[2];
    // After toe-off the load falls to 250 N: the talus returns most of the way.
    assert!(last < 0.25 * rise_m, "last {last} peak {rise_m}");
}

#[test]
fn central_region_under_the_plafond_depressions_stays_inactive() {
    let (model, edem, _) = models();
    let n = edem.triangles;
    let never: Vec<usize> = (0..n)
        .filter(|&i| {
            (0..edem.points.len()).all(|t| edem.pressures_at(t).is_some_and(|p| p[i] == 0.0))
        })
        .collect();
    // Triangles within 1 mm of talar arc -4 mm and 0.8 mm of medial/lateral 4.5 mm: always
    // under a depression's flat bottom or upper taper (centre at tibial arc -7 mm, half-length
    // 8 mm; the tibia turns -0.6 to 17 deg, carrying it 0.2 mm back to 6 mm forward).
    let r = 20e-3;
    let core: Vec<usize> = (0..n)
        .filter(|&i| {
            let c = model.bed.centres_m[i];
            let s = r * libm::atan2(c.x, c.z);
            (s + 4e-3).abs() < 1.0e-3 && (c.y.abs() - 4.5e-3).abs() < 0.8e-3
        })
        .collect();
    assert!(core.len() > 20, "{}", core.len());
    for i in &core {
        assert!(
            never.contains(i),
            "triangle {i} under a depression became active"
        );
    }
    // And the region is surrounded by contact: the triangle between the depressions (y = 0) is
    // active at the load peak.
    let peak_index = edem
        .points
        .iter()
        .position(|p| p.stance_percent > 78.0)
        .expect("points");
    let ridge = (0..n)
        .min_by(|&a, &b| {
            let d = |i: usize| {
                let c = model.bed.centres_m[i];
                (r * libm::atan2(c.x, c.z) + 4e-3).abs() + c.y.abs()
            };
            d(a).total_cmp(&d(b))
        })
        .expect("triangles");
    assert!(edem.pressures_at(peak_index).expect("row")[ridge] > 0.0);
}

#[test]
fn forces_balance_at_every_point() {
    let (_, edem, dem) = models();
    for s in [&edem, &dem] {
        for p in &s.points {
            let f = glam::DVec3::from(p.force_n);
            let springs = glam::DVec3::from(p.spring_force_n);
            let ligaments = glam::DVec3::from(p.ligament_force_n);
            // Springs push the talus away (-n), ligaments pull: residual 1e-6 of the load.
            let residual = (f - springs + ligaments).length();
            assert!(
                residual <= 1e-6 * f.length().max(1.0),
                "{} %: residual {residual} N",
                p.stance_percent
            );
        }
    }
}
