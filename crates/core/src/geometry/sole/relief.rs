//! Anatomical layout of the (right) sole: metatarsal heads, toe pads, the MTP cut, plantar
//! relief height, soft-tissue thickness, regions and mesh spacing.
//!
//! Everything here is for the right foot (medial +y) in metres; the left foot is its mirror.

use glam::DVec2;

use super::{FineRegion, Region, Segment};

/// Foot length the sole is built at and scaled from, m (seed 000 Table 1: 28.4 +- 1.9 cm; the
/// default 0.27 m). Heights scale with `length / REFERENCE_LENGTH_M`.
pub(super) const REFERENCE_LENGTH_M: f64 = 0.27;
/// Foot width the sole is built at and scaled from, m (seed 000 Table 1: 10.6 +- 0.9 cm).
pub(super) const REFERENCE_WIDTH_M: f64 = 0.10;

/// Metatarsal head centres in plan, `(x / length, y / width)`: MTH1 near 72 % and MTH5 near
/// 65 % of the foot length, each
/// 12-15 % of the width inside the border (the MUN104 forefoot peak lies near 71 %); MTH2 is the
/// most distal (parabolic head line).
const MTH1: [f64; 2] = [0.720, 0.270];
const MTH5: [f64; 2] = [0.645, -0.455];
/// Distal bulge of the head parabola at its middle, fraction of length.
const MTH_PARABOLA: f64 = 0.012;
/// The segment cut runs parallel to the head line, this far distal (fraction of length): the
/// plantar pad under the heads belongs to the foot, the toe sulcus and toes to the toes.
const CUT_DISTAL_OF_HEADS: f64 = 0.07;
/// Toe pad centres `(x / length, y / width)`: hallux, then toes 2-5.
const HALLUX_PAD: [f64; 2] = [0.905, 0.235];
const LESSER_PADS: [[f64; 2]; 4] = [
    [0.915, 0.010],
    [0.890, -0.115],
    [0.858, -0.232],
    [0.818, -0.340],
];

/// Hinge height above the sole at MTH1 and MTH5, m at the reference length: plantar tissue
/// (about 11 mm) plus the head radius (about 9 mm at MTH1, 5 mm at MTH5).
const MTP_HEIGHT_MTH1_M: f64 = 0.020;
const MTP_HEIGHT_MTH5_M: f64 = 0.015;

/// The anatomical layout for one foot size.
#[derive(Clone, Debug)]
pub(super) struct Anatomy {
    pub length_m: f64,
    pub width_m: f64,
    /// Heights scale with foot length.
    pub height_scale: f64,
    /// Metatarsal head centres in plan, m.
    pub mth: [DVec2; 5],
    /// Hallux then lesser toe pad centres, m.
    pub pads: [DVec2; 5],
    /// Medial and lateral point of the MTP cut line, m (the line, not its ends on the outline).
    pub cut: [DVec2; 2],
    /// Unit normal of the head line towards the toes.
    pub distal: DVec2,
}

/// Hermite smoothstep: 0 below `e0`, 1 above `e1`, C1 in between.
pub(super) fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// C1 bump: 0 outside `[a, b]`, 1 at the middle.
fn bump(a: f64, b: f64, x: f64) -> f64 {
    if x <= a || x >= b {
        0.0
    } else {
        libm::sin(std::f64::consts::PI * (x - a) / (b - a)).powi(2)
    }
}

impl Anatomy {
    pub(super) fn new(length_m: f64, width_m: f64) -> Self {
        let at = |p: [f64; 2]| DVec2::new(p[0] * length_m, p[1] * width_m);
        let (m1, m5) = (at(MTH1), at(MTH5));
        // Towards the toes: the head line's normal with positive x.
        let along = (m5 - m1).normalize();
        let distal = if along.perp().x > 0.0 {
            along.perp()
        } else {
            -along.perp()
        };
        let bulge = MTH_PARABOLA * length_m;
        let mth = [0.0, 0.25, 0.5, 0.75, 1.0]
            .map(|f: f64| m1.lerp(m5, f) + distal * bulge * libm::sin(std::f64::consts::PI * f));
        let shift = distal * CUT_DISTAL_OF_HEADS * length_m;
        let pads = [
            at(HALLUX_PAD),
            at(LESSER_PADS[0]),
            at(LESSER_PADS[1]),
            at(LESSER_PADS[2]),
            at(LESSER_PADS[3]),
        ];
        Self {
            length_m,
            width_m,
            height_scale: length_m / REFERENCE_LENGTH_M,
            mth,
            pads,
            cut: [m1 + shift, m5 + shift],
            distal,
        }
    }

    /// Signed distance from the head line (MTH1-MTH5), positive towards the toes, m.
    pub(super) fn past_heads_m(&self, p: DVec2) -> f64 {
        (p - self.mth[0]).dot(self.distal)
    }

    /// Signed distance from the MTP cut line, positive on the toes side, m.
    pub(super) fn past_cut_m(&self, p: DVec2) -> f64 {
        (p - self.cut[0]).dot(self.distal)
    }

    /// Hinge points at MTH1 and MTH5, `(x, y, z)` m.
    pub(super) fn hinge(&self) -> [[f64; 3]; 2] {
        let s = self.height_scale;
        [
            [self.mth[0].x, self.mth[0].y, MTP_HEIGHT_MTH1_M * s],
            [self.mth[4].x, self.mth[4].y, MTP_HEIGHT_MTH5_M * s],
        ]
    }

    /// Height of the unloaded plantar surface above its lowest point (before the edge is rounded
    /// up), m: a convex heel pad, a lateral midfoot band about 1.5 mm up, the medial arch rising
    /// to 16 mm at the medial border (a plausible plantar-skin arch; the navicular itself is near
    /// 40 mm), metatarsal heads 2 mm prominent over the pad between them, the toe sulcus 5.5 mm
    /// up and separate hallux and lesser-toe pads (tuned against the MUN104 right template).
    pub(super) fn relief_m(&self, p: DVec2) -> f64 {
        let (u, v) = (p.x / self.length_m, p.y / self.width_m);
        let heads = self.past_heads_m(p) / self.length_m;
        let cut = self.past_cut_m(p) / self.length_m;
        let heel_back = 0.0045 * ((0.16 - u) / 0.16).max(0.0).powi(2);
        let heel_sides = 0.003 * (v / 0.3).powi(2) * (1.0 - smoothstep(0.22, 0.38, u));
        let band = 0.0015 * bump(0.25, 0.62, u);
        let arch = 0.016 * bump(0.17, 0.70, u) * smoothstep(-0.21, 0.30, v);
        let gauss = |c: DVec2, sx: f64, sy: f64| {
            let d = p - c;
            libm::exp(-(d.x / sx).powi(2) - (d.y / sy).powi(2))
        };
        let sigma_head = 0.10 * self.width_m;
        let under_head = self
            .mth
            .iter()
            .map(|c| gauss(*c, sigma_head, sigma_head))
            .fold(0.0, f64::max);
        let forefoot_zone = smoothstep(-0.16, -0.07, heads) * (1.0 - smoothstep(-0.01, 0.02, cut));
        let forefoot = 0.002 * forefoot_zone * (1.0 - under_head);
        let hallux = gauss(self.pads[0], 0.065 * self.length_m, 0.13 * self.width_m);
        let lesser_sigma = 0.06 * self.width_m;
        let lesser = self.pads[1..]
            .iter()
            .map(|c| 0.9 * gauss(*c, lesser_sigma * 2.0, lesser_sigma))
            .fold(0.0, f64::max);
        let toes = 0.0055 * smoothstep(-0.01, 0.025, cut) * (1.0 - hallux.max(lesser));
        self.height_scale * (heel_back + heel_sides + band + arch + forefoot + toes)
    }

    /// Radius of the rounded sole edge (how far the sole wraps up the side), m: 12 % of the width
    /// at the heel cup, 8 % along the midfoot and forefoot, 4 % at the toes.
    pub(super) fn rim_radius_m(&self, p: DVec2) -> f64 {
        let u = p.x / self.length_m;
        let cut = self.past_cut_m(p) / self.length_m;
        self.width_m * (0.12 - 0.04 * smoothstep(0.15, 0.35, u) - 0.04 * smoothstep(0.0, 0.06, cut))
    }

    /// Height the rounded edge rises to above the plantar boundary, m: the sole wraps up the
    /// sides 26 % of the width at the heel cup, 18 % along the midfoot and forefoot, 9 % at the
    /// toes (a quarter ellipse with the rim radius as its horizontal semi-axis).
    pub(super) fn rim_height_m(&self, p: DVec2) -> f64 {
        let u = p.x / self.length_m;
        let cut = self.past_cut_m(p) / self.length_m;
        self.width_m * (0.26 - 0.08 * smoothstep(0.15, 0.35, u) - 0.09 * smoothstep(0.0, 0.06, cut))
    }

    /// Target triangle edge length at `p` for a base edge length, m: 15 % finer under the
    /// metatarsal heads and 10 % finer on the toes, where the relief is most curved.
    pub(super) fn spacing_m(&self, p: DVec2, base_m: f64) -> f64 {
        let heads = self.past_heads_m(p) / self.length_m;
        let cut = self.past_cut_m(p) / self.length_m;
        base_m
            * (1.0 - 0.15 * smoothstep(-0.12, -0.06, heads) + 0.05 * smoothstep(-0.005, 0.005, cut))
    }

    /// Plantar soft-tissue thickness at `p`, m, varying smoothly between regional values:
    /// heel pad 18 mm (Prichasuk 1994, J Bone Joint Surg Br 76:140: about 18 mm in controls),
    /// midfoot 22 mm (middle of the 20-25 mm commonly quoted), metatarsal heads 11.5 mm (Abouaesha et al. 2001,
    /// Diabetes Care 24:1270: about 10-13 mm in non-diabetic controls), toes 7.5 mm (middle of the
    /// 6-9 mm commonly quoted). Values as recalled from those papers, not re-read here.
    pub(super) fn tissue_thickness_m(&self, p: DVec2) -> f64 {
        let u = p.x / self.length_m;
        let heads = self.past_heads_m(p) / self.length_m;
        let cut = self.past_cut_m(p) / self.length_m;
        // Transitions long enough that the thickness changes by under 0.5 mm per mm.
        let mm = 18.0 + 4.0 * smoothstep(0.20, 0.34, u)
            - 10.5 * smoothstep(-0.18, -0.05, heads)
            - 4.0 * smoothstep(-0.01, 0.04, cut);
        mm * 1e-3 * self.height_scale
    }

    /// Regions of a triangle with plan centroid `p` on `segment`.
    ///
    /// Heel: the rear 30 % of the foot length (the usual hindfoot mask); forefoot: from 6 % of
    /// the length behind the head line to the cut (the head pads); the rest of the foot segment
    /// is midfoot; the toes segment is toes. Fine regions split the heel at the long axis, the
    /// forefoot by nearest head, the toes between hallux and second toe.
    pub(super) fn regions(&self, p: DVec2, segment: Segment) -> (Region, FineRegion) {
        let (u, v) = (p.x / self.length_m, p.y / self.width_m);
        if segment == Segment::Toes {
            let split = 0.5 * (self.pads[0].y + self.pads[1].y) / self.width_m;
            let fine = if v > split {
                FineRegion::Hallux
            } else {
                FineRegion::LesserToes
            };
            return (Region::Toes, fine);
        }
        if self.past_heads_m(p) / self.length_m >= -0.06 {
            let nearest = (0..5)
                .min_by(|&a, &b| p.distance(self.mth[a]).total_cmp(&p.distance(self.mth[b])))
                .unwrap_or(0);
            let fine = [
                FineRegion::Mth1,
                FineRegion::Mth2,
                FineRegion::Mth3,
                FineRegion::Mth4,
                FineRegion::Mth5,
            ][nearest];
            return (Region::Forefoot, fine);
        }
        if u < 0.30 {
            let fine = if v >= 0.0 {
                FineRegion::MedialHeel
            } else {
                FineRegion::LateralHeel
            };
            return (Region::Heel, fine);
        }
        (Region::Midfoot, FineRegion::Midfoot)
    }
}
