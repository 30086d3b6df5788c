//! The `sensor-blur` kernel: the same separable, 3-SD-cut, normalised Gaussian with zero padding
//! as the synthetic sensor (`stancelab_synth::SensorModel`), so a hidden blur can be undone
//! exactly.

/// Normalised 1-D Gaussian weights for offsets `-radius..=radius`, radius `ceil(3 sigma)`.
fn gaussian_kernel(sigma: f64) -> Vec<f64> {
    let radius = (3.0 * sigma).ceil() as i64;
    let w: Vec<f64> = (-radius..=radius)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let total: f64 = w.iter().sum();
    w.iter().map(|x| x / total).collect()
}

/// Blurs one row-major `rows x cols` map in place (load is kept except what spreads past the
/// grid's edge). `map.len()` must be `rows * cols`; shorter maps are left unchanged.
pub(crate) fn blur_map(
    map: &mut [f64],
    rows: usize,
    cols: usize,
    sigma: f64,
    scratch: &mut Vec<f64>,
) {
    if map.len() != rows * cols || sigma.is_nan() || sigma <= 0.0 {
        return;
    }
    let kernel = gaussian_kernel(sigma);
    let radius = (kernel.len() / 2) as isize;
    for (stride, len, lines, step) in [(1usize, cols, rows, cols), (cols, rows, cols, 1usize)] {
        for line in 0..lines {
            let base = line * step;
            scratch.clear();
            scratch.extend((0..len).map(|i| map[base + i * stride]));
            for i in 0..len {
                let mut acc = 0.0;
                for (k, w) in kernel.iter().enumerate() {
                    let j = i as isize + k as isize - radius;
                    if let Some(v) = usize::try_from(j).ok().and_then(|j| scratch.get(j)) {
                        acc += w * v;
                    }
                }
                map[base + i * stride] = acc;
            }
        }
    }
}
