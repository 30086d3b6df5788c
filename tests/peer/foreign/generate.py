#!/usr/bin/env python3
"""A foreign generator of measured plantar-pressure trials, written apart from stancelab.

Needs: Python 3.9+ and numpy (nothing else; no stancelab code is imported or called).

    python generate.py --seed 3 --effects damping --out-dir /tmp/trials
    python generate.py --seed 7 --effects none --out-dir /tmp/trials --name null7

Writes, in OUT_DIR/NAME/: pressure.csv (stancelab pressure CSV, kPa, 100 Hz), grf.mot (OpenSim
ground reaction of the one foot: force, centre of pressure, free torque; y up), markers.trc
(heel, first/fifth metatarsal heads, hallux tip; mm, y up) and truth.json (hidden effects and
their parameters in stancelab's terms, the noise SD per frame, the foot's shape and tissue).

The model (see README.md in this folder):
- outline: a real footprint (MUN104 template or a Tekscan peak image), principal axes, scaled;
- plantar relief: heel cup, rolled edges, a medial arch, prominent metatarsal heads, five toe
  pads, random smooth Gaussian bumps;
- tissue: a Pasternak layer (tissue.py) on a 1 mm grid, thickness by region, a mildly stiffening
  exponential strain law;
- kinematics: foot pitch and MTP angle from the OpenSim gait2354 subject01 walk markers,
  rocker pivots (heel, then metatarsal heads), height solved per frame so that the total vertical
  force equals the right plate's measured vertical force scaled to the body mass;
- its own sensor: 5 or 5.08 mm cells at 100 Hz, a cell reads the mean pressure over its area
  (3 x 3 sub-points per tissue point), Gaussian noise 2-7 % of the frame peak, 5 kPa threshold,
  a random grid placement (a few mm, a few degrees).
"""

import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import footshape  # noqa: E402
import tissue  # noqa: E402

GAIT = os.path.join(footshape.DATA, "opensim_gait", "gait2354_subject01")
SUBJECT_MASS_KG = 72.6  # gait2354 subject01
RATE_HZ = 100.0
GRID_H = 1.0e-3  # tissue grid spacing, m
THRESHOLD_KPA = 5.0
PAD_FRAMES = 8  # unloaded frames before and after the stance
# The plantar skin bends over the metatarsal heads instead of tearing open at the toe segment's
# edge: the MTP rotation grows smoothly from 0 to all of it over this distance into the segment.
TOE_BEND_M = 0.010

EFFECTS = [
    "damping",
    "nonlinear-stiffness",
    "regional-stiffness",
    "thickness-stiffness",
    "geometry-offset",
    "toe-flexion",
    "sensor-blur",
    "sensor-saturation",
]


# ----------------------------------------------------------------------------- real walk data
def read_trc(path):
    with open(path) as fh:
        lines = fh.read().split("\n")
    names = [n for n in lines[3].split("\t")[2:] if n.strip()]
    rows = [ln.split("\t") for ln in lines[6:] if ln.strip()]
    n = len(names)
    data = np.array(
        [[float(x) if x.strip() else np.nan for x in r[: 2 + 3 * n]] for r in rows]
    )
    return names, data


def read_mot(path):
    with open(path) as f:
        lines = f.read().split("\n")
    end = next(i for i, ln in enumerate(lines) if ln.strip().lower() == "endheader")
    labels = lines[end + 1].split()
    data = np.array([[float(v) for v in ln.split()] for ln in lines[end + 2 :] if ln.strip()])
    return {lab: data[:, i] for i, lab in enumerate(labels)}


def walk_kinematics():
    """The right stance of subject01_walk1: times (s, from the plate's first loaded sample),
    vertical force (N), foot pitch and MTP dorsiflexion (rad) on the same times, and the
    horizontal force (N, walking direction and medio-lateral)."""
    grf = read_mot(os.path.join(GAIT, "subject01_walk1_grf.mot"))
    t, fy = grf["time"], grf["ground_force_vy"]
    on = fy > 10.0
    # the first complete stance: rising edge then falling edge
    rise = np.nonzero(~on[:-1] & on[1:])[0][0] + 1
    fall = rise + np.nonzero(~on[rise:])[0][0]
    t0, t1 = t[rise - 1], t[fall]
    names, data = read_trc(os.path.join(GAIT, "subject01_walk1.trc"))
    snames, static = read_trc(os.path.join(GAIT, "subject01_static.trc"))

    def angles(d, names):
        def mk(d, n):
            j = names.index(n)
            return d[:, 2 + 3 * j : 5 + 3 * j]

        heel, tip = mk(d, "R.Heel"), mk(d, "R.Toe.Tip")
        mth = 0.5 * (mk(d, "R.Toe.Med") + mk(d, "R.Toe.Lat"))  # the markers over the heads

        def pitch(a, b):  # positive: the distal point lower (heel raised / toes down)
            v = b - a
            return np.arctan2(-v[:, 1], np.hypot(v[:, 0], v[:, 2]))

        return pitch(heel, mth), pitch(mth, tip)

    fs, ts = angles(static, snames)
    fw, tw = angles(data, names)
    foot_pitch = fw - np.nanmean(fs)
    toe_pitch = tw - np.nanmean(ts)
    mtp = foot_pitch - toe_pitch
    tm = data[:, 1]
    return dict(
        t0=t0,
        t1=t1,
        grf_t=t,
        grf_fy=fy,
        grf_fx=grf["ground_force_vx"],
        grf_fz=grf["ground_force_vz"],
        mk_t=tm,
        pitch=foot_pitch,
        mtp=mtp,
    )


# ----------------------------------------------------------------------------- the foot
def smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def distance_inside(mask, max_cells):
    """Cells' distance (in cells, 4-neighbour erosion count) to the outside, up to max_cells."""
    d = np.zeros(mask.shape)
    cur = mask.copy()
    for i in range(max_cells):
        d += cur
        nxt = cur.copy()
        nxt[1:, :] &= cur[:-1, :]
        nxt[:-1, :] &= cur[1:, :]
        nxt[:, 1:] &= cur[:, :-1]
        nxt[:, :-1] &= cur[:, 1:]
        nxt[0, :] = nxt[-1, :] = nxt[:, 0] = nxt[:, -1] = False
        cur = nxt
    return d


class Foot:
    """Outline, relief, thickness and regions on a 1 mm grid in the foot frame (origin at the
    rearmost heel point, x anterior from the heel marker to the metatarsal-head markers' midpoint,
    y to the left, z up)."""

    def __init__(self, rng, source, side, length_m, width_m):
        fp = footshape.footprint(source)
        self.source, self.side, self.L, self.W = source, side, length_m, width_m
        sgn = 1.0 if side == "right" else -1.0  # medial is +y for a right foot
        L, W = length_m, width_m
        # heel centre across (m units) from the footprint's heel
        ss = np.linspace(0.04, 0.2, 30)
        mm = np.linspace(-0.3, 1.3, 161)
        ins = fp.inside(ss[:, None] + 0 * mm[None, :], mm[None, :] + 0 * ss[:, None])
        m_heel = float(np.mean([mm[r].mean() for r in ins if r.any()]))

        def to_sm(x, y, alpha=0.0, x0=0.0):
            xr = (x + x0) * np.cos(alpha) - y * np.sin(alpha)
            yr = (x + x0) * np.sin(alpha) + y * np.cos(alpha)
            return xr / L, m_heel + sgn * yr / W

        # Metatarsal heads in normalised coordinates (per-foot variation).
        s1 = 0.725 + rng.uniform(-0.02, 0.02)
        s5 = 0.64 + rng.uniform(-0.02, 0.02)
        # their across positions from the outline's edges at those lengths
        def edges(s):
            m = np.linspace(-0.3, 1.3, 321)
            inside = fp.inside(np.full_like(m, s), m)
            return m[inside].min(), m[inside].max()

        lat1, med1 = edges(s1)
        lat5, med5 = edges(s5)
        heads_sm = np.array(
            [
                [s1, med1 - 0.16 * (med1 - lat1)],
                [s1 + 0.012, med1 - 0.36 * (med1 - lat1)],
                [0.5 * (s1 + s5) + 0.004, 0.5 * (med1 + lat5) - 0.02],
                [s5 + 0.01, lat5 + 0.3 * (med5 - lat5)],
                [s5, lat5 + 0.12 * (med5 - lat5)],
            ]
        )
        # PCA-frame metres of the markers over the heads (medial/lateral skin)
        def xy(s, m):
            return np.array([s * L, sgn * (m - m_heel) * W])

        mt1_mark = xy(s1, med1 - 0.02)
        mt5_mark = xy(s5, lat5 + 0.02)
        mid = 0.5 * (mt1_mark + mt5_mark)
        alpha = float(np.arctan2(mid[1], mid[0]))  # the marker axis relative to the PCA axis
        # grid in the marker frame; first pass to find the rearmost point
        h = GRID_H
        xs = np.arange(-0.03, L + 0.03, h)
        ys = np.arange(-0.75 * W, 0.75 * W, h)
        X, Y = np.meshgrid(xs, ys)
        s, m = to_sm(X, Y, alpha)
        inside = fp.inside(s, m)
        x_back = X[inside].min()
        xs = np.arange(0.0, L + 0.03, h) + 0.5 * h
        X, Y = np.meshgrid(xs, ys)
        s, m = to_sm(X, Y, alpha, x_back)
        inside = fp.inside(s, m)
        cols = np.nonzero(inside.any(axis=0))[0]
        rows = np.nonzero(inside.any(axis=1))[0]
        sl = (slice(max(rows[0] - 3, 0), rows[-1] + 4), slice(0, cols[-1] + 4))
        self.X, self.Y, self.mask = X[sl], Y[sl], inside[sl]
        self.s, self.m = s[sl], m[sl]
        self.alpha, self.x_back = alpha, x_back

        def to_foot(pt):
            x, y = pt
            xr = x * np.cos(-alpha) - y * np.sin(-alpha) - x_back
            yr = x * np.sin(-alpha) + y * np.cos(-alpha)
            return np.array([xr, yr])

        heads = np.array([to_foot(xy(*hm)) for hm in heads_sm])
        self.heads = heads
        self.length_along_m = float(self.X[self.mask].max())
        X, Y, M = self.X, self.Y, self.mask
        sN = X / L  # normalised along the marker axis
        # heel centre
        hc = np.array([0.13 * L, 0.0])
        # medial/lateral: across coordinate 0 (lateral) .. 1 (medial) from the grid
        across = self.m

        # toe crease: a line 0.07 L in front of the heads line, toes anterior of it
        p1 = heads[0] + np.array([0.075 * L, 0.0])
        p5 = heads[4] + np.array([0.07 * L, 0.0])
        dvec = p1 - p5
        nrm = np.array([dvec[1], -dvec[0]]) / np.linalg.norm(dvec)
        if nrm[0] < 0:
            nrm = -nrm
        ahead = (X - p5[0]) * nrm[0] + (Y - p5[1]) * nrm[1]
        self.toe = M & (ahead > 0)  # the toes (regions, relief)
        # the segment that turns with the MTP angle: from just in front of the heads (the skin
        # between the heads and the toe sulcus bends with the toes)
        seg = (X - (heads[4][0] + 0.025 * L)) * nrm[0] + (Y - heads[4][1]) * nrm[1]
        self.toe_segment = M & (seg > 0)
        self.toe_bend = np.where(self.toe_segment, np.clip(seg / TOE_BEND_M, 0.0, 1.0), 0.0)
        self.toe_bend = self.toe_bend**2 * (3.0 - 2.0 * self.toe_bend)  # smoothstep
        ff_back = (X - (heads[4][0] - 0.06 * L)) * nrm[0] + (Y - heads[4][1]) * nrm[1]
        self.forefoot = M & (ff_back > 0) & ~self.toe
        self.hind = M & (sN < 0.3)
        self.crease_point, self.crease_normal = p5, nrm

        # --- relief (undeformed sole height above the foot's plantar plane), m
        z = np.zeros_like(X)
        R_heel = rng.uniform(0.05, 0.08)
        r2 = (X - hc[0]) ** 2 + (Y - hc[1]) ** 2
        heel_w = 1.0 - smoothstep((sN - 0.22) / 0.15)
        z += heel_w * r2 / (2 * R_heel)
        # rolled edges
        d_edge = distance_inside(M, 12) * GRID_H
        E = rng.uniform(3e-3, 6e-3)
        z += E * np.clip(1.0 - d_edge / 10e-3, 0, 1) ** 2
        # medial arch (high for some feet) plus a little lateral midfoot lift
        A = rng.uniform(4e-3, 12e-3)
        s_a = rng.uniform(0.42, 0.5)
        arch = np.exp(-(((sN - s_a) / 0.13) ** 2)) * smoothstep((across - 0.2) / 0.7)
        z += A * arch
        z += rng.uniform(0.5e-3, 2.5e-3) * np.exp(-(((sN - 0.45) / 0.1) ** 2))
        # forefoot: heads prominent, transverse arch between them slightly raised
        P = rng.uniform(0.5e-3, 1.5e-3)
        ff = np.exp(-(((sN - 0.5 * (heads[0][0] + heads[4][0]) / L) / 0.08) ** 2))
        z += 1.0e-3 * ff
        for j, hd in enumerate(heads):
            z -= (P + 1.0e-3) * np.exp(-((X - hd[0]) ** 2 + (Y - hd[1]) ** 2) / (2 * 0.007**2))
        # toes: lifted everywhere in front of the crease except five pads
        lanes = [(0.68, 1.05, 0.011), (0.51, 0.68, 0.0065), (0.35, 0.51, 0.006), (0.19, 0.35, 0.0055), (-0.05, 0.19, 0.005)]
        pads = []
        for lo, hi, r in lanes:
            lane = self.toe & (across >= lo) & (across < hi)
            if not lane.any():
                continue
            front = X[lane].max()
            yc = Y[lane][X[lane] > front - 0.01].mean()
            pads.append((front - r - 0.002, yc, r))
        self.pads = pads
        lift = rng.uniform(4e-3, 6e-3)
        near = np.zeros_like(X)
        for (px, py, r) in pads:
            d2 = ((X - px) ** 2 + (Y - py) ** 2) / r**2
            near = np.maximum(near, np.exp(-(d2**2)))
        # the pads' bottoms sit 0.5-2.5 mm above the heads' (the toes load at push-off)
        pad_level = -(P + 1.0e-3) + rng.uniform(0.5e-3, 2.5e-3)
        z += np.where(self.toe, lift * (1 - near) + pad_level * near, 0.0)
        z += np.where(self.toe, 1.5e-3 * smoothstep(1 - ahead / 0.008), 0.0)  # the crease
        # random smooth relief: a few Gaussian bumps
        nb = rng.integers(4, 8)
        rel = np.zeros_like(X)
        for _ in range(nb):
            cx, cy = rng.uniform(0, L), rng.uniform(-0.4 * W, 0.4 * W)
            sg = rng.uniform(0.012, 0.035)
            rel += rng.normal() * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / (2 * sg**2))
        amp = rng.uniform(1e-3, 3e-3)
        rel *= amp / max(np.abs(rel[M]).max(), 1e-12)
        z += rel
        # level the sole: a plane through the lowest heel point and the lowest point under the
        # heads, so that standing (pitch 0, as in the static trial) loads both
        hsel = M & (sN < 0.3)
        fsel = M & (sN > heads[4][0] / L - 0.05) & ~self.toe
        ih, jf = np.argmin(np.where(hsel, z, np.inf)), np.argmin(np.where(fsel, z, np.inf))
        xh, zh, xf, zf = X.flat[ih], z.flat[ih], X.flat[jf], z.flat[jf]
        tilt = rng.uniform(-0.5e-3, 0.5e-3)  # heel slightly lower or higher than the heads
        z -= zh + (zf - zh) * (X - xh) / (xf - xh) - tilt * (X - xf) / (xh - xf)
        z -= z[M].min()
        self.z0 = np.where(M, z, 0.0)
        # --- tissue thickness by region, m
        th_heel = rng.uniform(0.014, 0.019)
        th_mth = rng.uniform(0.009, 0.012)
        th_toe = rng.uniform(0.006, 0.008)
        knots = [0.0, 0.25, 0.5, heads[4][0] / L, heads[0][0] / L, 1.0]
        vals = [th_heel, th_heel * 0.9, 0.010, th_mth, th_mth, th_toe]
        self.thick = np.interp(sN, knots, vals)
        self.thick = np.where(self.toe, th_toe, self.thick)
        self.params = dict(
            source=fp.source,
            source_side_evidence=fp.side_evidence,
            side=side,
            length_m=L,
            width_m=W,
            outline_length_along_axis_m=self.length_along_m,
            axis_rotation_from_principal_rad=alpha,
            heel_radius_m=R_heel,
            edge_roll_m=E,
            arch_height_m=A,
            arch_centre_fraction=s_a,
            head_prominence_m=P + 1.0e-3,
            toe_lift_m=lift,
            random_relief_amplitude_m=amp,
            random_relief_bumps=int(nb),
            thickness_m=dict(heel=th_heel, heads=th_mth, toes=th_toe, midfoot=0.010),
            heads_m=heads.tolist(),
            toe_pads_m=[list(p) for p in pads],
        )
        # marker points in the foot frame (skin): heel, MT1, MT5 (rearfoot) and hallux tip (toes)
        self.markers = dict(
            heel=np.array([0.004, 0.0, 0.11 * L]),
            mt1=np.r_[to_foot(mt1_mark), 0.017],
            mt5=np.r_[to_foot(mt5_mark), 0.013],
        )
        hx = pads[0] if pads else (L, 0.0, 0.01)
        self.markers["toe"] = np.array([hx[0] + hx[2], hx[1], 0.018])
        hinge = 0.5 * (heads[0] + heads[4])
        self.hinge_point = np.array([hinge[0], hinge[1], 0.013])
        ax = np.r_[heads[0] - heads[4], 0.0]
        ax /= np.linalg.norm(ax)
        if ax[1] < 0:  # positive rotation about +y-ish axis lowers the toes; use -angle to lift
            ax = -ax
        self.hinge_axis = ax
        self.rocker_heel = np.array([hc[0] - 0.02 * L, 0.0, 0.0])
        self.rocker_heads = np.array([hinge[0], hinge[1], 0.0])


# ----------------------------------------------------------------------------- rotations
def rot_axis(axis, ang):
    axis = axis / np.linalg.norm(axis)
    x, y, z = axis
    c, s = np.cos(ang), np.sin(ang)
    C = 1 - c
    return np.array(
        [
            [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
        ]
    )


def rz(a):
    return rot_axis(np.array([0.0, 0, 1]), a)


# ----------------------------------------------------------------------------- simulation
class Trial:
    def __init__(self, seed, effects, params_override=None, sensor=None):
        self.seed = seed
        rng = np.random.default_rng(seed)
        self.rng = rng
        self.effects = {}
        ov = params_override or {}
        source = ov.get("source", footshape.SOURCES[rng.integers(len(footshape.SOURCES))])
        side = ov.get("side", "right" if rng.random() < 0.5 else "left")
        L = ov.get("length_m", rng.uniform(0.23, 0.29))
        W = ov.get("width_m", L * rng.uniform(0.36, 0.41))
        self.mass = ov.get("body_mass_kg", rng.uniform(58, 88))
        self.foot = Foot(rng, source, side, L, W)
        f = self.foot
        # tissue
        self.k0 = rng.uniform(2.5e7, 4.5e7)
        self.b = rng.uniform(1.5, 2.5)
        self.coupling = rng.uniform(0.0015, 0.003)
        k = np.full(f.X.shape, self.k0)
        # effects (parameters in stancelab's terms)
        for e in effects:
            if e == "damping":
                self.effects[e] = {"dissipation_s_per_m": rng.uniform(1.5, 3.0)}
            elif e == "nonlinear-stiffness":
                self.effects[e] = {"exponent": rng.uniform(1.6, 2.4)}
            elif e == "regional-stiffness":
                self.effects[e] = {"forefoot": rng.uniform(1.6, 2.5), "toes": rng.uniform(0.5, 2.0)}
            elif e == "thickness-stiffness":
                self.effects[e] = {"exponent": rng.uniform(0.9, 1.6)}
            elif e == "geometry-offset":
                sx, sy = rng.choice([-1, 1], 2)
                self.effects[e] = {
                    "x_m": sx * rng.uniform(0.006, 0.012),
                    "y_m": sy * rng.uniform(0.004, 0.008),
                    "yaw_rad": rng.choice([-1, 1]) * np.radians(rng.uniform(3, 6)),
                }
            elif e == "toe-flexion":
                self.effects[e] = {"extra_mtp_rad": np.radians(rng.uniform(12, 22))}
            elif e == "sensor-blur":
                self.effects[e] = {"sigma_cells": rng.uniform(0.7, 1.3)}
            elif e == "sensor-saturation":
                self.effects[e] = {"ceiling_fraction_of_peak": rng.uniform(0.55, 0.75)}
            else:
                raise SystemExit(f"unknown effect {e!r}; expected one of {', '.join(EFFECTS)} or none")
        if "regional-stiffness" in self.effects:
            r = self.effects["regional-stiffness"]
            k = np.where(f.forefoot, k * r["forefoot"], k)
            k = np.where(f.toe, k * r["toes"], k)
        if "thickness-stiffness" in self.effects:
            beta = self.effects["thickness-stiffness"]["exponent"]
            hm = f.thick[f.mask].mean()
            k = k * (hm / f.thick) ** beta
        if "nonlinear-stiffness" in self.effects:
            law = tissue.Law("power", k, f.thick, n=self.effects["nonlinear-stiffness"]["exponent"])
        else:
            law = tissue.Law("exp", k, f.thick, b=self.b)
        self.layer = tissue.Layer(f.mask, GRID_H, law, self.coupling)
        # sensor
        sensor = sensor or {}
        self.pitch_cell = sensor.get("pitch_m", 5.0e-3 if rng.random() < 0.5 else 5.08e-3)
        self.noise_frac = sensor.get("noise_fraction", rng.uniform(0.02, 0.07))
        self.threshold_kpa = sensor.get("threshold_kpa", THRESHOLD_KPA)
        self.subpoints = sensor.get("subpoints", 3)
        # placement in the lab
        self.yaw = rng.uniform(-0.15, 0.15)
        self.origin = np.array([0.12, 0.10]) + rng.uniform(-0.01, 0.01, 2)
        self.roll = np.radians(rng.uniform(-1.5, 1.5))
        self.grid_rot = self.yaw + np.radians(rng.uniform(-3, 3))
        self.grid_shift = rng.uniform(-0.004, 0.004, 2)

    # -- body points (tissue grid) in the foot frame for a given MTP angle, offset applied
    def body_points(self, mtp, offset=True, extra_toe=True):
        f = self.foot
        P = np.stack([f.X, f.Y, f.z0], axis=-1)
        if extra_toe and "toe-flexion" in self.effects:
            mtp = mtp + self.effects["toe-flexion"]["extra_mtp_rad"]
        if mtp != 0.0:
            # dorsiflexion lifts the toes: each point turns by its share of -mtp about the hinge
            # (Rodrigues' formula per point), all of it beyond the bend, none behind the segment
            k = f.hinge_axis / np.linalg.norm(f.hinge_axis)
            a = (-mtp * f.toe_bend)[..., None]
            v = P - f.hinge_point
            T = (
                v * np.cos(a)
                + np.cross(k, v) * np.sin(a)
                + k * (v @ k)[..., None] * (1.0 - np.cos(a))
                + f.hinge_point
            )
            P = np.where(f.toe_segment[..., None], T, P)
        if offset and "geometry-offset" in self.effects:
            g = self.effects["geometry-offset"]
            P = P @ rz(g["yaw_rad"]).T + np.array([g["x_m"], g["y_m"], 0.0])
        return P

    def pose(self, pitch):
        """Rotation and translation (without height) of the foot frame for a pitch: about the
        heel rocker before foot-flat (pitch < 0), about the heads after heel-off."""
        f = self.foot
        pivot = f.rocker_heel if pitch < 0 else f.rocker_heads
        Rfoot = rot_axis(np.array([0.0, 1, 0]), pitch) @ rot_axis(np.array([1.0, 0, 0]), self.roll)
        Rlab = rz(self.yaw) @ Rfoot
        t = rz(self.yaw) @ (pivot - Rfoot @ pivot) + np.r_[self.origin, 0.0]
        return Rlab, t

    def world(self, P, R, t, zc):
        return P @ R.T + t + np.array([0, 0, zc])

    def run(self, max_frames=None):
        """Simulates the stance (the first `max_frames` frames only, when given: for tests)."""
        kin = walk_kinematics()
        f = self.foot
        n_st = int(np.floor((kin["t1"] - kin["t0"]) * RATE_HZ))
        n = n_st + 2 * PAD_FRAMES
        if max_frames is not None:
            n = min(n, max_frames)
        times = np.arange(n) / RATE_HZ
        t_real = kin["t0"] + (np.arange(n) - PAD_FRAMES) / RATE_HZ
        fz = np.interp(t_real, kin["grf_t"], kin["grf_fy"]) * self.mass / SUBJECT_MASS_KG
        stance = (np.arange(n) >= PAD_FRAMES) & (np.arange(n) < PAD_FRAMES + n_st)
        fz = np.where(stance & (fz > 2.0), fz, 0.0)
        fx_walk = np.interp(t_real, kin["grf_t"], kin["grf_fx"]) * self.mass / SUBJECT_MASS_KG
        fz_ml = np.interp(t_real, kin["grf_t"], kin["grf_fz"]) * self.mass / SUBJECT_MASS_KG
        pitch = np.interp(t_real, kin["mk_t"], kin["pitch"])
        mtp = np.clip(np.interp(t_real, kin["mk_t"], kin["mtp"]), np.radians(-5), None)
        self.kin = dict(times=times, fz_target=fz, pitch=pitch, mtp=mtp)
        h2 = GRID_H**2
        w = np.zeros(f.X.shape)
        w_prev = np.zeros(f.X.shape)
        c = self.effects.get("damping", {}).get("dissipation_s_per_m", 0.0)
        dt = 1.0 / RATE_HZ
        forces = np.zeros(n)
        heights = np.zeros(n)
        p_frames = []
        pos_frames = []
        depth = 0.0
        for i in range(n):
            R, t = self.pose(pitch[i])
            P = self.body_points(mtp[i])
            W0 = self.world(P, R, t, 0.0)
            zmin = W0[..., 2][f.mask].min()
            target = fz[i]

            def force_at(d):
                zc = -zmin - d
                g = -(W0[..., 2] + zc)
                ww, p, _ = self.layer.solve(g, w)
                if c > 0:
                    p = p * np.maximum(1.0 + c * (ww - w_prev) / dt, 0.0)
                return p.sum() * h2, p, zc

            if target <= 0:
                zc = -zmin + 0.01 + 0.002 * abs(i - (n // 2)) / 10
                p = np.zeros(f.X.shape)
                w[:] = 0.0
                F = 0.0
                depth = 0.0
            else:
                # bracketed secant (Illinois) on the deepest penetration d
                lo, flo = 0.0, -target
                d = max(depth, 5e-4)
                F, p, zc = force_at(d)
                hi, fhi = None, None
                while F < target:
                    lo, flo = d, F - target
                    d *= 1.6
                    F, p, zc = force_at(d)
                hi, fhi = d, F - target
                side = 0
                for _ in range(40):
                    if abs(F - target) < max(0.05, 2e-4 * target):
                        break
                    d = hi - fhi * (hi - lo) / (fhi - flo)
                    F, p, zc = force_at(d)
                    r = F - target
                    if r > 0:
                        hi, fhi = d, r
                        if side == 1:
                            flo *= 0.5
                        side = 1
                    else:
                        lo, flo = d, r
                        if side == -1:
                            fhi *= 0.5
                        side = -1
                depth = d
            w_prev = w.copy()
            forces[i] = F
            heights[i] = zc
            p_frames.append(p.astype(np.float64))
            pos_frames.append(W0[..., :2].copy())
        self.forces, self.heights = forces, heights
        self.p_frames, self.pos_frames = p_frames, pos_frames
        self.fx_walk, self.fz_ml = fx_walk, fz_ml
        return self

    # -- sensor
    def grid(self):
        f = self.foot
        pc = self.pitch_cell
        margin = 0.02
        cols = int(np.ceil((f.length_along_m + 0.03 + 2 * margin) / pc))
        half = 0.75 * f.W + margin
        rows = int(np.ceil(2 * half / pc))
        # grid local origin: behind the heel and to the right of the foot, then the random shift
        ang = self.grid_rot
        local0 = np.array([-margin, -half]) + self.grid_shift
        origin = self.origin + rz(self.yaw)[:2, :2] @ local0
        return rows, cols, origin, ang

    def read(self):
        """Sensor readings, kPa: (frames, rows, cols), the noise SD per frame and the noise-free
        cell means."""
        rows, cols, origin, ang = self.grid()
        pc = self.pitch_cell
        f = self.foot
        m = f.mask
        k = self.subpoints
        offs = (np.arange(k) + 0.5) / k - 0.5
        Rg = rz(-ang)[:2, :2]
        clean = []
        for p, xy in zip(self.p_frames, self.pos_frames):
            on = p[m] > 0
            F = p[m][on] * GRID_H**2
            frame = np.zeros(rows * cols)
            if F.sum() > 0:
                # sub-points across each tissue point's footprint (foot-frame axes on the ground)
                ex = rz(self.yaw)[:2, 0] * GRID_H
                ey = rz(self.yaw)[:2, 1] * GRID_H
                pts = xy[m][on]
                for a in offs:
                    for b in offs:
                        q = (pts + a * ex + b * ey - origin) @ Rg.T
                        ci = np.floor(q[:, 0] / pc).astype(int)
                        ri = np.floor(q[:, 1] / pc).astype(int)
                        ok = (ci >= 0) & (ci < cols) & (ri >= 0) & (ri < rows)
                        if not ok.all():
                            raise RuntimeError("the foot left the sensor grid")
                        frame += np.bincount(ri * cols + ci, weights=F / k**2, minlength=rows * cols)
            clean.append(frame.reshape(rows, cols) / pc**2 / 1e3)  # kPa
        clean = np.array(clean)
        out = clean.copy()
        if "sensor-blur" in self.effects:
            s = self.effects["sensor-blur"]["sigma_cells"]
            out = np.array([footshape._blur_zero(fr, s) for fr in out])
        sd = np.zeros(len(out))
        nrng = np.random.default_rng(self.seed + 7919)
        for i, fr in enumerate(out):
            peak = fr.max()
            if peak <= 0:
                continue
            sd[i] = self.noise_frac * peak
            # noise on the loaded cells: an unloaded sensel gives no signal (a plate reads 0 off
            # the foot), so the footprint is not widened by noise
            fr += np.where(fr > 0, nrng.normal(0.0, sd[i], fr.shape), 0.0)
        if "sensor-saturation" in self.effects:
            e = self.effects["sensor-saturation"]
            ceiling = e["ceiling_fraction_of_peak"] * clean.max()
            e["ceiling_pa"] = float(ceiling * 1e3)
            out = np.minimum(out, ceiling)
        out = np.where(out < self.threshold_kpa, 0.0, out)
        return out, sd, clean

    # -- outputs
    def write(self, out_dir, name):
        d = os.path.join(out_dir, name)
        os.makedirs(d, exist_ok=True)
        frames, sd, clean = self.read()
        rows, cols, origin, ang = self.grid()
        n = len(frames)
        times = self.kin["times"]
        pc_mm = self.pitch_cell * 1e3
        with open(os.path.join(d, "pressure.csv"), "w") as fh:
            fh.write("# stancelab-pressure-csv: 1\n")
            fh.write(f"# rows: {rows}\n# cols: {cols}\n")
            fh.write(f"# row_pitch_mm: {pc_mm}\n# col_pitch_mm: {pc_mm}\n")
            fh.write(f"# rate_hz: {RATE_HZ}\n# units: kPa\n# frames: {n}\n")
            fh.write("# anterior: plus_x\n")
            fh.write(f"# origin_m: {float(origin[0])!r}, {float(origin[1])!r}\n# angle_rad: {float(ang)!r}\n")
            fh.write("# written by tests/peer/foreign/generate.py (a generator apart from stancelab)\n")
            fh.write("t_s," + ",".join(f"c{i}" for i in range(rows * cols)) + "\n")
            for i in range(n):
                fh.write(f"{times[i]:.4f}," + ",".join(f"{v:.3f}" if v else "0" for v in frames[i].ravel()) + "\n")
        # force plate: vertical force = the generator's total force, CoP from its pressure field
        cop = np.zeros((n, 2))
        for i in range(n):
            p = self.p_frames[i][self.foot.mask]
            if p.sum() > 0:
                cop[i] = (self.pos_frames[i][self.foot.mask] * p[:, None]).sum(axis=0) / p.sum()
        self.cop = cop
        loaded = self.forces > 0
        fwd = rz(self.yaw)[:2, 0]
        lat = rz(self.yaw)[:2, 1]
        # the real plate's shear, turned into the foot's heading (OpenSim z is lab -y)
        shear = np.where(loaded[:, None], np.outer(self.fx_walk, fwd) + np.outer(-self.fz_ml, lat), 0.0)
        labels = ["time", "ground_force_vx", "ground_force_vy", "ground_force_vz", "ground_force_px",
                  "ground_force_py", "ground_force_pz", "ground_torque_x", "ground_torque_y", "ground_torque_z"]
        with open(os.path.join(d, "grf.mot"), "w") as fh:
            fh.write(f"grf.mot\nversion=1\nnRows={n}\nnColumns={len(labels)}\ninDegrees=yes\nendheader\n")
            fh.write("\t".join(labels) + "\n")
            for i in range(n):
                # lab (x, y, z up) -> OpenSim (x, y up, z = -lab y)
                row = [times[i], shear[i, 0], self.forces[i], -shear[i, 1],
                       cop[i, 0] if loaded[i] else 0.0, 0.0, -cop[i, 1] if loaded[i] else 0.0, 0.0, 0.0, 0.0]
                fh.write("\t".join(f"{v:.8g}" for v in row) + "\n")
        # markers: from the kinematics without the hidden geometry offset / toe flexion
        f = self.foot
        sidec = "R" if f.side == "right" else "L"
        names = [f"{sidec}.Heel", f"{sidec}.MT1", f"{sidec}.MT5", f"{sidec}.Toe.Tip"]
        mk = np.zeros((n, 4, 3))
        for i in range(n):
            R, t = self.pose(self.kin["pitch"][i])
            pts = [f.markers["heel"], f.markers["mt1"], f.markers["mt5"]]
            mtp = self.kin["mtp"][i]
            Rt = rot_axis(f.hinge_axis, -mtp)
            pts.append((f.markers["toe"] - f.hinge_point) @ Rt.T + f.hinge_point)
            for j, pnt in enumerate(pts):
                mk[i, j] = R @ pnt + t + np.array([0, 0, self.heights[i]])
        if f.side == "left":
            pass  # the foot frame is mirrored by construction (medial is -y); markers follow
        with open(os.path.join(d, "markers.trc"), "w") as fh:
            fh.write("PathFileType\t4\t(X/Y/Z)\tmarkers.trc\n")
            fh.write("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n")
            fh.write(f"{RATE_HZ:.2f}\t{RATE_HZ:.2f}\t{n}\t{len(names)}\tmm\t{RATE_HZ:.2f}\t1\t{n}\n")
            fh.write("Frame#\tTime\t" + "\t".join(nm + "\t\t" for nm in names) + "\n")
            fh.write("\t\t" + "\t".join(f"X{j+1}\tY{j+1}\tZ{j+1}" for j in range(len(names))) + "\n\n")
            for i in range(n):
                vals = []
                for j in range(len(names)):
                    x, y, z = mk[i, j] * 1e3
                    vals += [x, z, -y]
                fh.write(f"{i+1}\t{times[i]:.6f}\t" + "\t".join(f"{v:.4f}" for v in vals) + "\n")
        self.markers_lab = mk
        truth = dict(
            generator="tests/peer/foreign/generate.py",
            seed=self.seed,
            effects=self.effects,
            body_mass_kg=self.mass,
            foot=f.params,
            tissue=dict(
                small_strain_stiffness_pa_per_m=self.k0,
                law="p = k t / b (exp(b w / t) - 1)" if "nonlinear-stiffness" not in self.effects else "p = k d_ref (w/d_ref)^n",
                law_b=self.b,
                coupling_length_m=self.coupling,
                pasternak_shear_n_per_m=self.k0 * self.coupling**2,
                grid_m=GRID_H,
            ),
            sensor=dict(
                pitch_mm=pc_mm,
                rows=rows,
                cols=cols,
                rate_hz=RATE_HZ,
                noise_fraction_of_frame_peak=self.noise_frac,
                noise_sd_kpa=sd.tolist(),
                noise_sd_kpa_mean_loaded=float(sd[sd > 0].mean()) if (sd > 0).any() else 0.0,
                threshold_kpa=self.threshold_kpa,
                grid_origin_m=origin.tolist(),
                grid_angle_rad=ang,
                grid_yaw_relative_to_foot_rad=ang - self.yaw,
            ),
            placement=dict(foot_origin_m=self.origin.tolist(), foot_yaw_rad=self.yaw, roll_rad=self.roll),
            kinematics=dict(
                source="opensim gait2354 subject01_walk1 (right stance)",
                times_s=self.kin["times"].tolist(),
                pitch_rad=self.kin["pitch"].tolist(),
                mtp_rad=self.kin["mtp"].tolist(),
                height_m=self.heights.tolist(),
                force_target_n=self.kin["fz_target"].tolist(),
                force_n=self.forces.tolist(),
            ),
            peak_clean_kpa=float(clean.max()),
        )
        with open(os.path.join(d, "truth.json"), "w") as fh:
            json.dump(truth, fh, indent=1)
        return d, truth, frames, clean


def dilate(mask, r):
    out = mask.copy()
    for _ in range(r):
        m = out.copy()
        m[1:, :] |= out[:-1, :]
        m[:-1, :] |= out[1:, :]
        m[:, 1:] |= out[:, :-1]
        m[:, :-1] |= out[:, 1:]
        out = m
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--effects", default="none", help="comma-separated: " + ", ".join(EFFECTS) + ", or none")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--name")
    a = ap.parse_args(argv)
    effects = [] if a.effects in ("", "none") else a.effects.split(",")
    name = a.name or f"seed{a.seed:03d}_{'+'.join(effects) or 'none'}"
    tr = Trial(a.seed, effects).run()
    d, truth, frames, _ = tr.write(a.out_dir, name)
    print(json.dumps({"dir": d, "effects": truth["effects"], "frames": len(frames),
                      "peak_kpa": float(frames.max()), "noise_sd_kpa": truth["sensor"]["noise_sd_kpa_mean_loaded"]}))


if __name__ == "__main__":
    main()
