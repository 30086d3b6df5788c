"""Pressure colours: the web viewer's shared kPa scale (viridis, 0 to a rounded maximum) and
its difference scale (reversed RdBu, -max to +max); relief colours: its personal relief
scale (BrBG, -limit to +limit mm, web/relief_map.js)."""

from __future__ import annotations

import math

import numpy as np

from .colormaps import DIFFERENCE, RELIEF, VIRIDIS

VIRIDIS_TABLE = np.asarray(VIRIDIS, dtype=np.uint8)
DIFFERENCE_TABLE = np.asarray(DIFFERENCE, dtype=np.uint8)
RELIEF_TABLE = np.asarray(RELIEF, dtype=np.uint8)

#: Colour of unloaded sole elements (at or below the threshold).
UNLOADED_RGB = (205, 205, 200)


def nice_max_kpa(kpa: float) -> float:
    """The top of the scale: the maximum rounded up to 50 kPa, as web/legend.js niceMaxKpa."""
    if not (kpa > 0) or not math.isfinite(kpa):
        return 100.0
    return math.ceil(kpa / 50.0) * 50.0


def nice_limit_mm(mm: float) -> float:
    """The relief scale's limit: 1, 2 or 5 times a power of ten at or above `mm`, as
    web/relief_map.js niceLimitMm."""
    if not (mm > 0) or not math.isfinite(mm):
        return 1.0
    power = 10.0 ** math.floor(math.log10(mm))
    return next((s * power for s in (1, 2, 5, 10) if s * power >= mm * (1 - 1e-12)), 10 * power)


def _index(values: np.ndarray, lo: float, hi: float) -> np.ndarray:
    t = np.clip((values - lo) / (hi - lo), 0.0, 1.0)
    return np.rint(t * 255).astype(np.intp)


def pressure_rgb(pressure_pa: np.ndarray, max_kpa: float) -> np.ndarray:
    """Viridis RGB (uint8, shape + (3,)) of pressures on the 0..max_kpa scale."""
    return VIRIDIS_TABLE[_index(np.asarray(pressure_pa) / 1000.0, 0.0, max_kpa)]


def pressure_rgba(pressure_pa: np.ndarray, max_kpa: float, threshold_kpa: float = 0.0) -> np.ndarray:
    """Viridis RGBA with cells at or below the threshold transparent (web/pressure_map.js)."""
    kpa = np.asarray(pressure_pa) / 1000.0
    rgba = np.empty(kpa.shape + (4,), dtype=np.uint8)
    rgba[..., :3] = pressure_rgb(pressure_pa, max_kpa)
    rgba[..., 3] = np.where(kpa > threshold_kpa, 255, 0)
    return rgba


def difference_rgba(difference_pa: np.ndarray, max_kpa: float, support: np.ndarray) -> np.ndarray:
    """Reversed RdBu RGBA of simulated minus measured on -max..+max; transparent off `support`
    (cells where neither map is loaded)."""
    kpa = np.asarray(difference_pa) / 1000.0
    rgba = np.empty(kpa.shape + (4,), dtype=np.uint8)
    rgba[..., :3] = DIFFERENCE_TABLE[_index(kpa, -max_kpa, max_kpa)]
    rgba[..., 3] = np.where(support, 255, 0)
    return rgba


def relief_rgb(heights_m: np.ndarray, limit_mm: float) -> np.ndarray:
    """BrBG RGB (uint8, shape + (3,)) of relief heights on -limit..+limit mm: raised
    blue-green, lowered brown; zero heights (no relief there) get UNLOADED_RGB."""
    mm = np.asarray(heights_m) * 1000.0
    rgb = RELIEF_TABLE[_index(mm, -limit_mm, limit_mm)]
    rgb[mm == 0.0] = UNLOADED_RGB
    return rgb
