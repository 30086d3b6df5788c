"""Foot outlines from real footprints (MUN104 EMED template, Tekscan F-Scan peak images).

Needs: Python 3.9+, numpy. Written apart from stancelab: nothing here reads or copies its sole.

A footprint is a peak-pressure image; it is thresholded, its long axis found from the principal
axes of the loaded cells, the heel end told from the toe end by the width (the forefoot is wider),
the medial side from the arch (the midfoot's loaded area shifts laterally) checked against the
hallux (the most anterior toe is medial). The result maps normalised foot coordinates
(s = x / length from the heel, m = across from lateral 0 to medial 1 side) to the image, so the
outline can be drawn at any size.
"""

import os

import numpy as np

# The real data beside the repository (../shared), as the Rust tests find it; STANCELAB_SHARED
# names another shared/ folder and STANCELAB_REAL_DATA the data folder itself.
_REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
_SHARED = os.environ.get("STANCELAB_SHARED", os.path.join(_REPO, "..", "shared"))
DATA = os.environ.get("STANCELAB_REAL_DATA", os.path.join(_SHARED, "data", "real"))


def _blur(img, sigma):
    """Separable Gaussian blur (cells), edge-padded; numpy only."""
    if sigma <= 0:
        return img.copy()
    r = int(np.ceil(3 * sigma))
    x = np.arange(-r, r + 1)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    k /= k.sum()
    out = np.pad(img, r, mode="edge")
    out = np.apply_along_axis(lambda v: np.convolve(v, k, mode="valid"), 0, out)
    out = np.apply_along_axis(lambda v: np.convolve(v, k, mode="valid"), 1, out)
    return out


def load_mun104(side="R"):
    """MUN104 template: 63 x 27 mean peak image at 5 mm (values near 400 at the peak)."""
    path = os.path.join(DATA, "mun104_emed_template", f"MUN104{side}.csv")
    img = np.loadtxt(path, delimiter=",")
    return img, 5.0e-3, f"mun104_emed_template/MUN104{side}.csv"


def load_tekscan(side="R"):
    """Tekscan F-Scan movie (FrasP01L/R.asf): the peak image over all frames at 5.08 mm.

    The ASCII export is a view from above; the image is used as read (rows, columns) and the
    medial side is found from the footprint itself, so a mirrored view cannot give the wrong side.
    """
    path = os.path.join(DATA, "tekscan_fscan_footpress", f"FrasP01{side}.asf")
    rows = cols = None
    frames = []
    cur = None
    with open(path, encoding="latin-1") as f:
        for line in f:
            line = line.strip()
            if line.startswith("ROWS "):
                rows = int(line.split()[1])
            elif line.startswith("COLS "):
                cols = int(line.split()[1])
            elif line.startswith("Frame"):
                if cur:
                    frames.append(cur)
                cur = []
            elif "," in line and cur is not None:
                cur.append([0.0 if v.strip() in ("B", "") else float(v) for v in line.split(",")])
    if cur:
        frames.append(cur)
    movie = np.array([fr for fr in frames if len(fr) == rows], dtype=float)
    assert movie.shape[1:] == (rows, cols), movie.shape
    return movie.max(axis=0), 5.08e-3, f"tekscan_fscan_footpress/FrasP01{side}.asf (peak over frames)"


class Footprint:
    """A thresholded footprint in its principal-axis frame."""

    def __init__(self, img, pitch_m, source, threshold=0.05):
        self.source = source
        self.pitch_m = pitch_m
        img = np.asarray(img, dtype=float)
        self.img = img / img.max()
        mask = self.img > threshold
        r, c = np.nonzero(mask)
        pts = np.column_stack([c * pitch_m, r * pitch_m]) + 0.5 * pitch_m
        centre = pts.mean(axis=0)
        cov = np.cov((pts - centre).T)
        evals, evecs = np.linalg.eigh(cov)
        e1 = evecs[:, np.argmax(evals)]
        e2 = np.array([-e1[1], e1[0]])
        u = (pts - centre) @ e1
        v = (pts - centre) @ e2
        # The forefoot is wider than the heel: flip so that +u is anterior.
        lo, hi = u.min(), u.max()
        span = hi - lo
        width_at = lambda a, b: np.ptp(v[(u >= lo + a * span) & (u <= lo + b * span)])
        if width_at(0.05, 0.25) > width_at(0.65, 0.85):
            e1, e2 = -e1, -e2
            u, v = -u, -v
            lo, hi = u.min(), u.max()
        self.centre, self.e1, self.e2 = centre, e1, e2
        self.u0, self.length_m = lo, hi - lo
        s = (u - lo) / self.length_m
        # Medial side from the arch: the midfoot's loaded cells shift laterally relative to
        # the heel-forefoot line. Hallux check: the most anterior loaded cells are medial.
        band = lambda a, b: v[(s >= a) & (s <= b)].mean()
        heel, mid, fore = band(0.0, 0.25), band(0.38, 0.58), band(0.62, 0.8)
        arch_sign = np.sign(mid - 0.5 * (heel + fore))  # +1: lateral is +v
        tip = v[s >= 0.93].mean() - fore
        hallux_sign = -np.sign(tip)  # hallux medial, so lateral is the other way
        self.lateral_sign = arch_sign if arch_sign != 0 else hallux_sign
        self.side_evidence = {
            "arch_lateral_sign": float(arch_sign),
            "hallux_lateral_sign": float(hallux_sign),
            "agree": bool(arch_sign == hallux_sign),
        }
        # Across coordinate: 0 at the lateral edge, 1 at the medial edge of the forefoot.
        lat = -self.lateral_sign * v  # larger = more medial
        fore_sel = (s >= 0.55) & (s <= 0.85)
        self.m_lo, self.m_hi = lat[fore_sel].min(), lat[fore_sel].max()
        self.width_m = self.m_hi - self.m_lo
        self.soft = _blur(mask.astype(float), 0.6)

    def inside(self, s, m):
        """Indicator (bool) of normalised coordinates inside the outline (bilinear on a
        slightly blurred mask, level 0.5)."""
        return self.sample(self.soft, s, m) > 0.5

    def peak(self, s, m):
        """The normalised peak image at normalised coordinates."""
        return self.sample(self.img, s, m)

    def sample(self, field, s, m):
        u = self.u0 + np.asarray(s) * self.length_m
        lat = self.m_lo + np.asarray(m) * self.width_m
        v = -self.lateral_sign * lat
        p = self.centre + np.multiply.outer(u, self.e1) + np.multiply.outer(v, self.e2)
        cx = p[..., 0] / self.pitch_m - 0.5
        ry = p[..., 1] / self.pitch_m - 0.5
        rows, cols = field.shape
        c0 = np.clip(np.floor(cx).astype(int), -1, cols - 1)
        r0 = np.clip(np.floor(ry).astype(int), -1, rows - 1)
        fx, fy = cx - c0, ry - r0
        pad = np.pad(field, 1)
        g = lambda r, c: pad[np.clip(r + 1, 0, rows + 1), np.clip(c + 1, 0, cols + 1)]
        return (
            g(r0, c0) * (1 - fx) * (1 - fy)
            + g(r0, c0 + 1) * fx * (1 - fy)
            + g(r0 + 1, c0) * (1 - fx) * fy
            + g(r0 + 1, c0 + 1) * fx * fy
        )


def footprint(name):
    """`mun104-L`, `mun104-R`, `tekscan-L`, `tekscan-R`."""
    kind, side = name.split("-")
    img, pitch, src = (load_mun104 if kind == "mun104" else load_tekscan)(side)
    return Footprint(img, pitch, src, threshold=0.05 if kind == "mun104" else 0.04)


# tekscan-R is left out: its peak image carries stripe artefacts (columns loaded along the whole
# insole) that no threshold separates from the foot, so its outline is not a foot.
SOURCES = ["mun104-L", "mun104-R", "tekscan-L"]


def _blur_zero(img, sigma):
    """Gaussian blur (cells) cut at 3 SD and normalised, zero outside the image: the total is
    kept as long as nothing spills over the edge."""
    r = int(np.ceil(3 * sigma))
    x = np.arange(-r, r + 1)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    k /= k.sum()
    out = np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 0, img)
    return np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 1, out)
