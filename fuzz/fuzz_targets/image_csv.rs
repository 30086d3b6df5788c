//! The pressure-image CSV of footprint fitting (one line per row of cells).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::check;
use stancelab_trial::read_image_csv;

fuzz_target!(|bytes: &[u8]| {
    check("image", read_image_csv(bytes, "image.csv"), |image| {
        if image.values.len() == image.rows * image.cols {
            Ok(())
        } else {
            Err(format!(
                "{} values for {} x {} cells",
                image.values.len(),
                image.rows,
                image.cols
            ))
        }
    });
});
