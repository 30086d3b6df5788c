//! The same seed gives the same numbers natively and on wasm32, checked by one test body on
//! both targets (`cargo test`, and `wasm-pack test --node crates/synth`). Golden values were
//! printed by these tests natively (x86_64 Linux) and hold on wasm32 as stated below.
//!
//! Bit-exact on both: the noise stream (integer xoshiro256** and `libm` for Box-Muller), the
//! stored `f32` pressure frames, the `f64` force plate and markers, and so the whole bundle:
//! every transcendental function of the workspace goes through the pure-Rust `libm` on both
//! targets (before that, the platform's libm natively made the `f64` parts differ from wasm32
//! in the last bits, 3.5e-16 and 2e-15 relative).

use stancelab_synth::{synthesize, Rng, SensorModel, TruthModel};

macro_rules! both_targets_test {
    (fn $name:ident() $body:block) => {
        #[cfg_attr(not(target_arch = "wasm32"), test)]
        #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
        fn $name() $body
    };
}

/// FNV-1a, 64 bit.
fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn trial() -> stancelab_trial::Trial {
    let mut model = TruthModel::healthy_default();
    model.walking.frames = 30;
    model.sensor = SensorModel {
        blur_sigma_cells: Some(0.8),
        insole_mask: true,
        ..SensorModel::emed_like()
    };
    synthesize(&model, 42).unwrap().0
}

both_targets_test!(
    fn noise_stream_is_golden() {
        let mut rng = Rng::new(42);
        let bits: Vec<u8> = (0..10_000)
            .flat_map(|_| rng.normal().to_bits().to_le_bytes())
            .collect();
        assert_eq!(fnv1a(bits), 0xfdb3_bc7b_0667_9bb4);
    }
);

both_targets_test!(
    fn pressure_frames_and_kinetics_are_golden() {
        let t = trial();
        let frames = t.pressure[0].frames_pa.iter().flat_map(|v| v.to_le_bytes());
        assert_eq!(
            fnv1a(frames),
            0x0210_0389_9fab_d7a6,
            "pressure frames digest"
        );
        let plate: f64 = t.force_plates[0].force_n.iter().map(|f| f[2]).sum();
        let markers: f64 = t
            .markers
            .as_ref()
            .unwrap()
            .positions_m
            .iter()
            .flatten()
            .sum();
        // The same sums to 1e-12 as before the move to libm (last bits only).
        assert!(
            (plate - 1.532_603_447_248_028_2e4).abs() < 1e-12 * plate,
            "{plate:.17e}"
        );
        assert!(
            (markers - 3.313_059_851_128_432e1).abs() < 1e-12 * markers,
            "{markers:.17e}"
        );
    }
);

both_targets_test!(
    fn bundle_bytes_are_golden() {
        let bytes = stancelab_trial::write_bundle(&trial()).unwrap();
        let digest = fnv1a(bytes);
        // Regenerated when the load-driven solver began recomputing the previous frame's
        // heights, when it gained the least-squares fallback for unreachable centres of
        // pressure, and when std's transcendental functions gave way to libm's (the f64
        // force plate and markers changed in the last bits; the f32 frames did not).
        assert_eq!(digest, 0x4d94_b9b9_a5db_4846, "bundle digest {digest:#x}");
    }
);
