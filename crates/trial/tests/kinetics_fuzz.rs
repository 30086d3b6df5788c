//! Importers never panic on damaged input: every real file cut at many offsets and with bytes flipped
//! (deterministically) must give Ok or Err. A panic in wasm is an opaque "unreachable".

use stancelab_trial::kinetics::{
    grf_force_plates, read_c3d, read_external_loads, read_mot, read_trc,
};

fn real(path: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/{path}"))
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

/// Runs `read` on `bytes` cut at `cuts` offsets, and on `flips` copies with 1-8 random bytes changed.
/// The flipped positions favour the first 4 KiB, where headers and C3D parameters live; every fourth copy
/// gets digits, which keep text numbers parseable so that the whole import runs on odd values. `read` says
/// whether the input was accepted: both outcomes must occur, or the damage never got past the first check.
fn damage(bytes: &[u8], cuts: usize, flips: usize, seed: u64, read: &dyn Fn(&[u8]) -> bool) {
    let n = bytes.len();
    let mut accepted = 0;
    for k in 0..cuts {
        accepted += usize::from(read(&bytes[..k * n / cuts]));
    }
    let mut rng = Rng(seed);
    for k in 0..flips {
        let mut copy = bytes.to_vec();
        let span = if k % 2 == 0 { n.min(4096) } else { n };
        for _ in 0..1 + rng.next() % 8 {
            let at = (rng.next() % span as u64) as usize;
            copy[at] = if k % 4 == 3 {
                b'0' + (rng.next() % 10) as u8
            } else {
                (rng.next() & 0xFF) as u8
            };
        }
        accepted += usize::from(read(&copy));
    }
    assert!(
        accepted > 0 && accepted < cuts + flips,
        "{accepted} of {} accepted",
        cuts + flips
    );
}

#[test]
fn c3d_files_survive_truncation_and_byte_flips() {
    for (name, seed) in [("Eb015pi.c3d", 1), ("Walking_Hybrid_1_1.c3d", 2)] {
        let bytes = real(&format!("c3d_org_samples/{name}"));
        damage(&bytes, 300, 600, seed, &|b| read_c3d(b, name).is_ok());
    }
}

#[test]
fn opensim_text_files_survive_truncation_and_byte_flips() {
    let dir = "opensim_gait/gait2354_subject01";
    let mot = |b: &[u8]| read_mot(b, "f.mot").is_ok_and(|t| grf_force_plates(&t, "f.mot").is_ok());
    let table = |b: &[u8]| read_mot(b, "f.mot").is_ok();
    let trc = |b: &[u8]| read_trc(b, "f.trc").is_ok_and(|m| m.foot_markers().left.found() > 0);
    let xml = |b: &[u8]| read_external_loads(b, "f.xml").is_ok();
    let file = |name: &str| real(&format!("{dir}/{name}"));
    damage(&file("subject01_walk1_grf.mot"), 150, 150, 3, &mot);
    damage(
        &file("subject01_walk1_ik.COMPUTED.mot"),
        150,
        150,
        4,
        &table,
    );
    damage(&file("subject01_walk1.trc"), 150, 150, 5, &trc);
    damage(&file("subject01_walk1_grf.xml"), 200, 200, 6, &xml);
}
