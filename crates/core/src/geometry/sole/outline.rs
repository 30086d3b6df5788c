//! Plan-view outline of the (right) foot sole and polyline helpers.

use glam::DVec2;

/// Outline of a right foot as `(x / foot length, y / foot width)`, medial +y, counter-clockwise
/// seen from above, starting at the rearmost heel point.
///
/// Drawn after the MUN104 mean peak-pressure footprint (Pataky et al. 2011, Gait Posture
/// 33:418; `shared/data/real/mun104_emed_template/MUN104R.csv`): heel breadth 0.62 of the
/// forefoot breadth, the forefoot widest across the metatarsal heads (MTH1 near 72 %, MTH5
/// near 65 % of the length), a medial border that is straight along the arch, toes tapering to
/// the hallux tip (the longest point) with the second toe on the long axis (y = 0).
const CONTROL: [[f64; 2]; 32] = [
    [0.000, 0.000],
    [0.015, -0.180],
    [0.055, -0.275],
    [0.120, -0.312],
    [0.200, -0.319],
    [0.300, -0.350],
    [0.400, -0.395],
    [0.500, -0.455],
    [0.590, -0.530],
    [0.650, -0.575],
    [0.710, -0.560],
    [0.770, -0.505],
    [0.830, -0.430],
    [0.885, -0.320],
    [0.935, -0.185],
    [0.970, -0.070],
    [0.985, 0.010],
    [0.985, 0.090],
    [0.990, 0.150],
    [1.000, 0.230],
    [0.990, 0.330],
    [0.955, 0.395],
    [0.890, 0.425],
    [0.800, 0.428],
    [0.720, 0.420],
    [0.620, 0.370],
    [0.520, 0.322],
    [0.420, 0.292],
    [0.320, 0.282],
    [0.220, 0.298],
    [0.120, 0.305],
    [0.045, 0.255],
];

/// Samples per control-point interval of the dense outline.
const SAMPLES_PER_SPAN: usize = 32;

/// The dense closed outline in metres (first point not repeated), counter-clockwise from above.
///
/// Normalised so that the rearmost point is the origin, x spans exactly `[0, length_m]` and y
/// spans exactly `width_m`; for the right foot medial is +y.
pub(super) fn dense_outline(length_m: f64, width_m: f64) -> Vec<DVec2> {
    let ctrl: Vec<DVec2> = CONTROL.iter().map(|p| DVec2::new(p[0], p[1])).collect();
    let n = ctrl.len();
    let mut pts = Vec::with_capacity(n * SAMPLES_PER_SPAN);
    for i in 0..n {
        let p = [
            ctrl[(i + n - 1) % n],
            ctrl[i],
            ctrl[(i + 1) % n],
            ctrl[(i + 2) % n],
        ];
        for k in 0..SAMPLES_PER_SPAN {
            pts.push(centripetal_catmull_rom(
                p,
                k as f64 / SAMPLES_PER_SPAN as f64,
            ));
        }
    }
    let (lo, hi) = pts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let rear = pts
        .iter()
        .copied()
        .fold(pts[0], |best, p| if p.x < best.x { p } else { best });
    let scale = DVec2::new(length_m / (hi.x - lo.x), width_m / (hi.y - lo.y));
    pts.iter()
        .map(|p| (*p - DVec2::new(lo.x, rear.y)) * scale)
        .collect()
}

/// Centripetal Catmull-Rom point between `p[1]` and `p[2]` at fraction `t` (Barry-Goldman form):
/// no cusps or self-loops between unevenly spaced control points.
fn centripetal_catmull_rom(p: [DVec2; 4], t: f64) -> DVec2 {
    let knot = |a: DVec2, b: DVec2| a.distance(b).sqrt().max(1e-12);
    let t0 = 0.0;
    let t1 = t0 + knot(p[0], p[1]);
    let t2 = t1 + knot(p[1], p[2]);
    let t3 = t2 + knot(p[2], p[3]);
    let t = t1 + t * (t2 - t1);
    let lerp = |a: DVec2, b: DVec2, ta: f64, tb: f64| {
        a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta))
    };
    let a1 = lerp(p[0], p[1], t0, t1);
    let a2 = lerp(p[1], p[2], t1, t2);
    let a3 = lerp(p[2], p[3], t2, t3);
    let b1 = lerp(a1, a2, t0, t2);
    let b2 = lerp(a2, a3, t1, t3);
    lerp(b1, b2, t1, t2)
}

/// Points along the open polyline `poly` spaced about `spacing(p)` apart: includes the first
/// point, excludes the last; at least one interval.
pub(super) fn resample(poly: &[DVec2], spacing: impl Fn(DVec2) -> f64) -> Vec<DVec2> {
    // Cumulative "number of spacings" along the polyline.
    let mut cum = Vec::with_capacity(poly.len());
    cum.push(0.0);
    for w in poly.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let last = cum.last().copied().unwrap_or(0.0);
        cum.push(last + w[0].distance(w[1]) / spacing(mid));
    }
    let total = cum.last().copied().unwrap_or(0.0);
    let intervals = total.round().max(1.0) as usize;
    let mut out = Vec::with_capacity(intervals);
    let mut seg = 0;
    for k in 0..intervals {
        let target = total * k as f64 / intervals as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < target {
            seg += 1;
        }
        let span = (cum[seg + 1] - cum[seg]).max(1e-300);
        let f = ((target - cum[seg]) / span).clamp(0.0, 1.0);
        out.push(poly[seg].lerp(poly[seg + 1], f));
    }
    out
}

/// Splits the closed polyline `ring` at its two crossings of the line through `a` and `b`.
///
/// Returns the two open arcs, each from one crossing to the other (both crossings included as
/// the arcs' end points), the first being the arc on the side `(b - a).perp()` points to; `None`
/// unless the line crosses the ring exactly twice.
pub(super) fn split_at_line(ring: &[DVec2], a: DVec2, b: DVec2) -> Option<[Vec<DVec2>; 2]> {
    let normal = (b - a).perp();
    let side = |p: DVec2| (p - a).dot(normal);
    let n = ring.len();
    let mut crossings = Vec::new();
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        let (sp, sq) = (side(p), side(q));
        if (sp < 0.0) != (sq < 0.0) {
            let f = sp / (sp - sq);
            crossings.push((i, p.lerp(q, f), sq >= 0.0));
        }
    }
    let [(i0, c0, into_pos0), (i1, c1, _)] = crossings.as_slice() else {
        return None;
    };
    // Arc from crossing 0 forward to crossing 1, and from crossing 1 forward to crossing 0.
    let arc = |from: usize, c_from: DVec2, to: usize, c_to: DVec2| {
        let mut v = vec![c_from];
        let mut i = (from + 1) % n;
        loop {
            v.push(ring[i]);
            if i == to {
                break;
            }
            i = (i + 1) % n;
        }
        v.push(c_to);
        v
    };
    let forward = arc(*i0, *c0, *i1, *c1);
    let back = arc(*i1, *c1, *i0, *c0);
    Some(if *into_pos0 {
        [forward, back]
    } else {
        [back, forward]
    })
}

/// True when `p` is inside the closed polygon `ring` (even-odd rule).
pub fn contains(ring: &[DVec2], p: DVec2) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the segment `a`-`b`.
pub(super) fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Distance from `p` to the closed polyline `ring`.
pub fn ring_distance(ring: &[DVec2], p: DVec2) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| segment_distance(p, ring[i], ring[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}
