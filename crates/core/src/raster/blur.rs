//! The Gaussian spread of a measuring system: the synthetic sensor's blur and the `sensor-blur`
//! effect of the model are this one kernel, so a hidden blur can be matched exactly.

/// Normalised 1-D Gaussian weights for offsets `-radius..=radius`, radius `ceil(3 sigma)`.
fn gaussian_kernel(sigma: f64) -> Vec<f64> {
    let radius = (3.0 * sigma).ceil() as i64;
    let w: Vec<f64> = (-radius..=radius)
        .map(|i| libm::exp(-0.5 * (i as f64 / sigma).powi(2)))
        .collect();
    let total: f64 = w.iter().sum();
    w.iter().map(|x| x / total).collect()
}

/// Separable Gaussian blur (standard deviation `sigma_cells`, cut at 3 SD, weights summing to
/// 1, zero padding) of a row-major `rows x cols` map, in place: the total is kept except what
/// spreads past the grid's edge. A map whose length is not `rows * cols`, or a `sigma_cells`
/// that is not a positive number, leaves the map unchanged. `scratch` is reused between calls.
///
/// ```
/// use stancelab_core::raster::gaussian_blur;
/// let mut map = vec![0.0; 49];
/// map[24] = 1.0; // the centre of a 7 x 7 map
/// gaussian_blur(&mut map, 7, 7, 0.8, &mut Vec::new());
/// assert!((map.iter().sum::<f64>() - 1.0).abs() < 1e-12);
/// assert!(map[24] < 1.0 && map[23] == map[25] && map[17] == map[31]);
/// ```
pub fn gaussian_blur(
    map: &mut [f64],
    rows: usize,
    cols: usize,
    sigma_cells: f64,
    scratch: &mut Vec<f64>,
) {
    if map.len() != rows.saturating_mul(cols) || sigma_cells.is_nan() || sigma_cells <= 0.0 {
        return;
    }
    let kernel = gaussian_kernel(sigma_cells);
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
