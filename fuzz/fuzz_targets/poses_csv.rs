//! The poses CSV of `stancelab contact --poses` (time, position, quaternion, velocities).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::check;
use stancelab_meshio::read_poses;

fuzz_target!(|bytes: &[u8]| {
    check("poses", read_poses(bytes), |poses| {
        if poses.t.len() == poses.poses.len() {
            Ok(())
        } else {
            Err(format!(
                "{} times for {} poses",
                poses.t.len(),
                poses.poses.len()
            ))
        }
    });
});
