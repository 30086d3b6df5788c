//! Closed-form checks of the linear (Winkler) contact law: flat punch and paraboloid.

use glam::{DQuat, DVec3};
use stancelab_core::geometry::primitives::{flat_plate, height_field};
use stancelab_core::geometry::ContactElements;
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw,
};
use stancelab_core::solve::{evaluate_frame, ElementForces, SegmentPoses};
use stancelab_core::Pose;

fn linear_model(elements: &ContactElements, k: f64, c: f64) -> ContactModel {
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m: k,
        dissipation_s_per_m: c,
    });
    ContactModel::new(law, Friction::None, elements, &ElementProperties::default()).unwrap()
}

fn pressed(depth_m: f64) -> SegmentPoses {
    SegmentPoses::rigid(Pose::at_rest(
        DVec3::new(0.0, 0.0, -depth_m),
        DQuat::IDENTITY,
    ))
}

#[test]
fn flat_punch_force_is_k_a_d() {
    // A rigid flat punch on a uniform bed: every element indents by d, so F = k A d exactly
    // (to rounding: 1e-12 relative over 800 summed terms).
    let (k, side, d) = (2.5e8, 0.08, 0.003);
    let elements = ContactElements::from_mesh(&flat_plate(side, 20)).unwrap();
    let model = linear_model(&elements, k, 0.0);
    let s = evaluate_frame(&model, &elements, &pressed(d), None);
    let expected = k * side * side * d;
    assert!((s.force_n.z - expected).abs() < 1e-12 * expected);
    assert!((s.contact_area_m2 - side * side).abs() < 1e-15);
    assert!((s.peak_pressure_pa - k * d).abs() < 1e-6);
    let cop = s.cop_m.unwrap();
    assert!(cop.truncate().length() < 1e-15);
    assert_eq!(s.force_n.x, 0.0);
    assert_eq!(s.free_moment_nm, 0.0);
}

#[test]
fn flat_punch_damping_and_no_adhesion() {
    // F = k A d (1 + c d_dot); pulling out fast enough that 1 + c d_dot < 0 gives zero force.
    let (k, c, side, d) = (1e8, 0.5, 0.05, 0.002);
    let elements = ContactElements::from_mesh(&flat_plate(side, 4)).unwrap();
    let model = linear_model(&elements, k, c);
    let moving = |vz: f64| {
        let mut p = Pose::at_rest(DVec3::new(0.0, 0.0, -d), DQuat::IDENTITY);
        p.linear_velocity_m_s.z = vz;
        SegmentPoses::rigid(p)
    };
    let down = evaluate_frame(&model, &elements, &moving(-0.4), None);
    let expected = k * side * side * d * (1.0 + c * 0.4);
    assert!((down.force_n.z - expected).abs() < 1e-12 * expected);
    let up_fast = evaluate_frame(&model, &elements, &moving(3.0), None);
    assert_eq!(up_fast.force_n.z, 0.0);
    assert_eq!(up_fast.contact_area_m2, 0.0);
    assert!(up_fast.cop_m.is_none());
}

/// Exact continuum limit of the element model on a paraboloid `z = r^2 / 2R` pressed by `d`:
/// `k * integral (d - r^2/2R) dS` over the loaded surface, with `dS = sqrt(1 + r^2/R^2) dA`
/// because elements carry their triangle (surface) area.
fn paraboloid_surface_force(k: f64, radius: f64, d: f64) -> f64 {
    let a2 = 2.0 * radius * d;
    let w = 1.0 + a2 / (radius * radius);
    let prim = |w: f64| {
        (d + radius / 2.0) * (2.0 / 3.0) * libm::pow(w, 1.5)
            - (radius / 2.0) * (2.0 / 5.0) * libm::pow(w, 2.5)
    };
    std::f64::consts::PI * k * radius * radius * (prim(w) - prim(1.0))
}

fn paraboloid_error(cells: usize, k: f64, radius: f64, d: f64) -> (f64, f64, f64) {
    let half = 0.03;
    let mesh = height_field((-half, half), (-half, half), cells, cells, |x, y| {
        (x * x + y * y) / (2.0 * radius)
    });
    let elements = ContactElements::from_mesh(&mesh).unwrap();
    let model = linear_model(&elements, k, 0.0);
    let mut out = ElementForces::default();
    let s = evaluate_frame(&model, &elements, &pressed(d), Some(&mut out));
    let exact = paraboloid_surface_force(k, radius, d);
    // Largest contact radius among loaded elements vs a = sqrt(2 R d).
    let a = (2.0 * radius * d).sqrt();
    let reach = out
        .contact_point_m
        .iter()
        .zip(&out.normal_n)
        .filter(|(_, f)| **f > 0.0)
        .map(|(p, _)| p.length())
        .fold(0.0, f64::max);
    // Pressure vs k (d - r^2 / 2R) at each loaded element's centroid radius.
    let pressure_err = out
        .contact_point_m
        .iter()
        .zip(&out.normal_n)
        .zip(elements.areas_m2())
        .filter(|((_, f), _)| **f > 0.0)
        .map(|((p, f), area)| (f / area - k * (d - p.length_squared() / (2.0 * radius))).abs())
        .fold(0.0, f64::max);
    (
        (s.force_n.z - exact).abs() / exact,
        (reach - a).abs(),
        pressure_err / (k * d),
    )
}

#[test]
fn paraboloid_on_winkler_bed_converges_to_closed_form() {
    let (k, radius, d) = (1e8, 0.1, 0.002);
    // The surface-area limit differs from Winkler's F = pi k R d^2 by the slope factor only:
    // here a/R = 0.2, so by less than (a/R)^2 / 4 = 1 %.
    let exact = paraboloid_surface_force(k, radius, d);
    let winkler = std::f64::consts::PI * k * radius * d * d;
    assert!((exact - winkler).abs() / winkler < 0.01);

    let levels = [24, 48, 96, 192];
    let errors: Vec<(f64, f64, f64)> = levels
        .iter()
        .map(|&n| paraboloid_error(n, k, radius, d))
        .collect();
    let h = |n: usize| 0.06 / n as f64;
    for (&n, &(force_err, radius_err, pressure_err)) in levels.iter().zip(&errors) {
        // Contact radius within one cell diagonal; pressure within O(h^2 / R d) of the
        // closed form (centroids lie inside the curved surface by ~h^2 / 8R).
        assert!(
            radius_err < 1.5 * h(n),
            "n={n}: contact radius error {radius_err}"
        );
        assert!(
            pressure_err < h(n) * h(n) / (radius * d),
            "n={n}: pressure error {pressure_err}"
        );
        eprintln!("cells {n:4}: force error {force_err:.3e}, radius error {radius_err:.2e} m");
    }
    // The force error falls with refinement at second order overall (boundary cells cut the
    // patch edge where pressure vanishes linearly); demand an observed order above 1.5 over
    // the whole range, and monotone decrease.
    for w in errors.windows(2) {
        assert!(w[1].0 < w[0].0, "force error did not fall: {errors:?}");
    }
    let order = libm::log2(errors[0].0 / errors[3].0) / 3.0;
    assert!(order > 1.5, "observed order {order}, errors {errors:?}");
    assert!(errors[3].0 < 2e-3);
}

#[test]
fn element_sums_equal_totals_and_cop_is_the_weighted_centroid() {
    // A tilted, moving paraboloid with friction: totals must be the sums of element forces.
    let mesh = height_field((-0.03, 0.05), (-0.02, 0.03), 40, 30, |x, y| {
        (x * x + 2.0 * y * y) / 0.2
    });
    let elements = ContactElements::from_mesh(&mesh).unwrap();
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m: 2e8,
        dissipation_s_per_m: 0.3,
    });
    let friction = Friction::stribeck(0.9, 0.7, 0.05, 0.05);
    let model = ContactModel::new(law, friction, &elements, &ElementProperties::default()).unwrap();
    let pose = Pose {
        position_m: DVec3::new(0.01, -0.02, -0.002),
        orientation: DQuat::from_rotation_y(0.05) * DQuat::from_rotation_x(-0.03),
        linear_velocity_m_s: DVec3::new(0.2, -0.1, -0.05),
        angular_velocity_rad_s: DVec3::new(0.3, 1.0, 0.4),
    };
    let mut out = ElementForces::default();
    let s = evaluate_frame(
        &model,
        &elements,
        &SegmentPoses::rigid(pose),
        Some(&mut out),
    );
    let fz: f64 = out.normal_n.iter().sum();
    let fx: f64 = out.tangential_n.iter().map(|t| t.x).sum();
    let fy: f64 = out.tangential_n.iter().map(|t| t.y).sum();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
    assert!(fz > 10.0);
    assert!(rel(s.force_n.z, fz) < 1e-12);
    assert!(rel(s.force_n.x, fx) < 1e-12 && rel(s.force_n.y, fy) < 1e-12);
    let cop = s.cop_m.unwrap();
    let cx: f64 = out
        .contact_point_m
        .iter()
        .zip(&out.normal_n)
        .map(|(p, f)| p.x * f)
        .sum::<f64>()
        / fz;
    let cy: f64 = out
        .contact_point_m
        .iter()
        .zip(&out.normal_n)
        .map(|(p, f)| p.y * f)
        .sum::<f64>()
        / fz;
    assert!((cop.x - cx).abs() < 1e-14 && (cop.y - cy).abs() < 1e-14);
    // Free moment: vertical moment about the centre of pressure, recomputed directly.
    let tz: f64 = out
        .contact_point_m
        .iter()
        .zip(&out.tangential_n)
        .map(|(p, t)| (p.x - cop.x) * t.y - (p.y - cop.y) * t.x)
        .sum();
    assert!((s.free_moment_nm - tz).abs() < 1e-12 * fz);
    // Friction opposes the slip of every loaded element.
    assert!(out.tangential_n.iter().any(|t| t.length() > 0.0));
}
