"""Reading a stancelab results document (format "stancelab-results", version 1).

The schema is crates/results/RESULTS.md. Everything is SI: m, s, N, Pa, rad. A file that is
not such a document raises ResultsFileError with a message naming the file and the field, so
the command line can print it instead of a traceback.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import numpy as np

FORMAT = "stancelab-results"
VERSION = 1


class ResultsFileError(Exception):
    """A results file that cannot be shown; the message says what is wrong and how to fix it."""


@dataclass
class Track:
    """Per-frame force (N, lab) and centre of pressure (m, lab x, y; NaN without load)."""

    force_n: np.ndarray  # (frames, 3)
    cop_m: np.ndarray  # (frames, 2)


@dataclass
class Grid:
    """Sensor grid placement: cell (r, c) covers local x in [c, c+1] x col pitch, y in
    [r, r+1] x row pitch; lab = origin + R(angle) local (README, Sensor grids)."""

    rows: int
    cols: int
    row_pitch_m: float
    col_pitch_m: float
    origin_m: np.ndarray  # (2,)
    angle_rad: float


@dataclass
class Ankle:
    """The talus in the foot frame with cartilage pressure per time point (Pa)."""

    positions_m: np.ndarray  # (vertices, 3)
    triangles: np.ndarray  # (triangles, 3)
    times_s: np.ndarray  # (points,)
    pressure_pa: np.ndarray  # (points, triangles)


@dataclass
class Outline:
    """A personal outline (`model.config.outline`, crates/core OutlineWarp): a stretch along the
    foot (knots `along_from_m` -> `along_to_m`, piecewise linear, rigid beyond the end knots),
    then at each stretched station the cross-section `y -> shift + scale * y` (linear between
    stations, held beyond them)."""

    along_from_m: np.ndarray  # (knots,), may be empty
    along_to_m: np.ndarray  # (knots,)
    stations_m: np.ndarray  # (stations,)
    shift_m: np.ndarray  # (stations,)
    scale: np.ndarray  # (stations,)

    def undo(self, xy_m: np.ndarray) -> np.ndarray:
        """The generic sole's plan points (n, 2) that the warp moved to `xy_m`, m."""
        xy = np.asarray(xy_m, dtype=float)
        shift = np.interp(xy[:, 0], self.stations_m, self.shift_m)
        scale = np.interp(xy[:, 0], self.stations_m, self.scale)
        y = (xy[:, 1] - shift) / scale
        x = xy[:, 0].copy()
        f, t = self.along_from_m, self.along_to_m
        if len(f) >= 2:
            x = np.interp(xy[:, 0], t, f)
            before, after = xy[:, 0] < t[0], xy[:, 0] > t[-1]
            x[before] = xy[before, 0] - t[0] + f[0]
            x[after] = xy[after, 0] - t[-1] + f[-1]
        return np.column_stack([x, y])


@dataclass
class Relief:
    """A personal plantar relief (`model.config.relief`): heights over the foot frame, m,
    positive raised, read bilinearly between nodes and zero outside them (crates/core
    ReliefMap). Node (r, c) is at origin + (c, r) x pitch."""

    origin_m: np.ndarray  # (2,)
    pitch_m: float
    heights_m: np.ndarray  # (rows, cols)

    def height_m(self, xy_m: np.ndarray) -> np.ndarray:
        """Heights at foot-frame plan points (n, 2), m: bilinear, 0 outside the raster."""
        rows, cols = self.heights_m.shape
        g = (np.asarray(xy_m, dtype=float) - self.origin_m) / self.pitch_m
        with np.errstate(invalid="ignore"):
            cr = np.floor(g)
        inside = np.all(np.isfinite(g), axis=1) & np.all(g >= 0, axis=1)
        inside &= (cr[:, 0] + 1 < cols) & (cr[:, 1] + 1 < rows)
        out = np.zeros(len(g))
        c, r = cr[inside, 0].astype(np.intp), cr[inside, 1].astype(np.intp)
        fx, fy = g[inside, 0] - c, g[inside, 1] - r
        h = self.heights_m
        out[inside] = (
            h[r, c] * (1 - fx) * (1 - fy) + h[r, c + 1] * fx * (1 - fy) + h[r + 1, c] * (1 - fx) * fy + h[r + 1, c + 1] * fx * fy
        )
        return out

    @property
    def nonzero(self) -> int:
        """Nodes that carry a height."""
        return int(np.count_nonzero(self.heights_m))


@dataclass
class Results:
    """One results document as numpy arrays."""

    path: str
    trial_file: str
    subject: str
    side: str
    model_name: str
    model_config: dict
    # Sole, foot frame.
    positions_m: np.ndarray  # (vertices, 3)
    triangles: np.ndarray  # (triangles, 3)
    triangle_segment: np.ndarray  # (triangles,), 0 foot, 1 toes
    vertex_segment: np.ndarray  # (vertices,)
    # Simulation frames.
    times_s: np.ndarray  # (frames,)
    foot_position_m: np.ndarray  # (frames, 3)
    foot_wxyz: np.ndarray  # (frames, 4)
    toes_position_m: np.ndarray
    toes_wxyz: np.ndarray
    pressure_pa: np.ndarray  # (frames, triangles)
    simulated: Track
    measured: Track
    # Maps.
    grid: Grid
    map_times_s: np.ndarray  # (map frames,)
    measured_pa: np.ndarray  # (map frames, rows, cols)
    simulated_pa: np.ndarray  # (map frames, rows, cols)
    instants: list = field(default_factory=list)  # [(name, t_s)]
    ankle: Optional[Ankle] = None
    relief: Optional[Relief] = None  # the model's; `positions_m` already include it
    outline: Optional[Outline] = None  # the model's; `positions_m` already include it

    @property
    def generic_positions_m(self) -> np.ndarray:
        """The sole without the model's relief and outline: the relief moves vertices only in
        z, by its height under them, after the outline moved them in plan (RESULTS.md,
        `model.config.relief`, `model.config.outline`)."""
        if self.relief is None and self.outline is None:
            return self.positions_m
        out = self.positions_m.copy()
        if self.relief is not None:
            out[:, 2] -= self.relief.height_m(self.positions_m[:, :2])
        if self.outline is not None:
            out[:, :2] = self.outline.undo(out[:, :2])
        return out

    @property
    def label(self) -> str:
        """Menu label: model (`+ relief` with a personal relief), subject and file."""
        relief = " + relief" if self.relief is not None and self.relief.nonzero > 0 else ""
        relief = (" + outline" if self.outline is not None else "") + relief
        return f"{self.model_name}{relief} · {self.subject} ({Path(self.path).name})"


def _get(obj: Any, key: str, where: str) -> Any:
    if not isinstance(obj, dict):
        raise ResultsFileError(f"{where} is not an object")
    if key not in obj:
        raise ResultsFileError(f"missing field `{where}.{key}`" if where else f"missing field `{key}`")
    return obj[key]


def _array(value: Any, where: str, dtype: Any, shape_tail: tuple = ()) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as e:
        raise ResultsFileError(f"`{where}` is not an array of numbers of one shape ({e})") from None
    if shape_tail and (arr.ndim != 1 + len(shape_tail) or arr.shape[1:] != shape_tail):
        if arr.size == 0:
            return arr.reshape((0,) + shape_tail)
        raise ResultsFileError(f"`{where}` has shape {arr.shape}, expected (n, {', '.join(map(str, shape_tail))})")
    return arr


def _rows(value: Any, where: str, n: int, width: int) -> np.ndarray:
    arr = _array(value, where, float, (width,))
    if len(arr) != n:
        raise ResultsFileError(f"`{where}` has {len(arr)} entries, expected {n} (one per frame)")
    return arr


def _cops(value: Any, where: str, n: int) -> np.ndarray:
    if not isinstance(value, list) or len(value) != n:
        raise ResultsFileError(f"`{where}` must be a list of {n} [x, y] pairs or nulls")
    out = np.full((n, 2), np.nan)
    for i, c in enumerate(value):
        if c is not None:
            out[i] = _array(c, f"{where}[{i}]", float)
    return out


def _flat(value: Any, where: str, dtype: Any, width: int) -> np.ndarray:
    arr = _array(value, where, dtype)
    if arr.ndim != 1 or arr.size % width:
        raise ResultsFileError(f"`{where}` must be a flat array of {width}-tuples ({arr.size} numbers)")
    return arr.reshape(-1, width)


def _frames(value: Any, where: str, n: int, size: int) -> np.ndarray:
    arr = _array(value, where, float)
    if arr.size == 0 and n == 0:
        return np.zeros((0, size))
    if arr.ndim != 2 or arr.shape != (n, size):
        raise ResultsFileError(f"`{where}` has shape {arr.shape}, expected ({n}, {size})")
    return arr


def _relief(config: Any) -> Optional[Relief]:
    """The relief of a model config, or None; checked like the rest of the document."""
    if not isinstance(config, dict) or config.get("relief") is None:
        return None
    where = "model.config.relief"
    r = config["relief"]
    try:
        rows, cols = int(_get(r, "rows", where)), int(_get(r, "cols", where))
        pitch = float(_get(r, "pitch_m", where))
    except (TypeError, ValueError) as e:
        raise ResultsFileError(f"`{where}` has a field of the wrong type ({e})") from None
    origin = _array(_get(r, "origin_m", where), f"{where}.origin_m", float)
    heights = _array(_get(r, "heights_m", where), f"{where}.heights_m", float)
    if origin.shape != (2,):
        raise ResultsFileError(f"`{where}.origin_m` must be [x, y], m")
    if not (pitch > 0) or not np.isfinite(pitch):
        raise ResultsFileError(f"`{where}.pitch_m` is {pitch}, expected a positive node spacing, m")
    if rows < 0 or cols < 0 or heights.shape != (rows * cols,):
        raise ResultsFileError(f"`{where}.heights_m` has {heights.size} entries, expected rows x cols = {rows} x {cols}")
    return Relief(origin_m=origin, pitch_m=pitch, heights_m=heights.reshape(rows, cols))


def _outline(config: Any) -> Optional[Outline]:
    """The outline of a model config, or None; checked like the rest of the document."""
    if not isinstance(config, dict) or config.get("outline") is None:
        return None
    where = "model.config.outline"
    o = config["outline"]
    if not isinstance(o, dict):
        raise ResultsFileError(f"`{where}` must be an object")
    arrays = {
        key: _array(o.get(key, []), f"{where}.{key}", float)
        for key in ("along_from_m", "along_to_m", "stations_m", "shift_m", "scale")
    }
    n = arrays["stations_m"].shape
    if n[0] < 2 or arrays["shift_m"].shape != n or arrays["scale"].shape != n:
        raise ResultsFileError(f"`{where}` needs at least 2 stations with one shift and one scale each")
    if arrays["along_from_m"].shape != arrays["along_to_m"].shape:
        raise ResultsFileError(f"`{where}.along_to_m` needs one target per knot of `along_from_m`")
    if not all(np.all(np.isfinite(a)) for a in arrays.values()) or not np.all(arrays["scale"] > 0):
        raise ResultsFileError(f"`{where}` holds a value that is not finite, or a scale that is not positive")
    for key in ("stations_m", "along_from_m", "along_to_m"):
        if np.any(np.diff(arrays[key]) <= 0):
            raise ResultsFileError(f"`{where}.{key}` must be strictly ascending")
    return Outline(**arrays)


def parse_results(doc: Any, path: str = "<results>") -> Results:
    """Checks a parsed JSON document and returns it as arrays.

    Format and version are checked first, so a document of another version says so rather
    than which field it lacks.
    """
    if not isinstance(doc, dict):
        raise ResultsFileError("the file is JSON but not an object: not a stancelab results document")
    fmt = doc.get("format")
    if fmt != FORMAT:
        raise ResultsFileError(
            f"format is {fmt!r}, expected {FORMAT!r}: write one with `stancelab export TRIAL --out FILE`"
        )
    version = doc.get("version")
    if version != VERSION:
        raise ResultsFileError(
            f"{FORMAT} version {version!r} cannot be read; this companion reads version {VERSION}: "
            "re-export the trial with the matching stancelab (`stancelab export`)"
        )
    trial = _get(doc, "trial", "")
    model = _get(doc, "model", "")
    sole = _get(doc, "sole", "")
    sim = _get(doc, "simulation", "")
    maps = _get(doc, "maps", "")

    positions = _flat(_get(sole, "positions_m", "sole"), "sole.positions_m", float, 3)
    triangles = _flat(_get(sole, "triangles", "sole"), "sole.triangles", np.int64, 3)
    tri_seg = _array(_get(sole, "triangle_segment", "sole"), "sole.triangle_segment", np.int64)
    vert_seg = _array(_get(sole, "vertex_segment", "sole"), "sole.vertex_segment", np.int64)
    if len(tri_seg) != len(triangles):
        raise ResultsFileError(f"`sole.triangle_segment` has {len(tri_seg)} entries, expected {len(triangles)}")
    if len(vert_seg) != len(positions):
        raise ResultsFileError(f"`sole.vertex_segment` has {len(vert_seg)} entries, expected {len(positions)}")
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(positions)):
        raise ResultsFileError(f"`sole.triangles` names vertex {int(triangles.max())} of {len(positions)}")

    times = _array(_get(sim, "times_s", "simulation"), "simulation.times_s", float)
    n = len(times)
    if n == 0:
        raise ResultsFileError("`simulation.times_s` is empty: the export kept no simulation frame")
    poses = _get(sim, "poses", "simulation")
    foot = _get(poses, "foot", "simulation.poses")
    toes = _get(poses, "toes", "simulation.poses")
    tracks = {}
    for key in ("simulated", "measured"):
        t = _get(sim, key, "simulation")
        tracks[key] = Track(
            force_n=_rows(_get(t, "force_n", f"simulation.{key}"), f"simulation.{key}.force_n", n, 3),
            cop_m=_cops(_get(t, "cop_m", f"simulation.{key}"), f"simulation.{key}.cop_m", n),
        )

    g = _get(maps, "grid", "maps")
    try:
        grid = Grid(
            rows=int(_get(g, "rows", "maps.grid")),
            cols=int(_get(g, "cols", "maps.grid")),
            row_pitch_m=float(_get(g, "row_pitch_m", "maps.grid")),
            col_pitch_m=float(_get(g, "col_pitch_m", "maps.grid")),
            origin_m=_array(_get(g, "origin_m", "maps.grid"), "maps.grid.origin_m", float).reshape(2),
            angle_rad=float(_get(g, "angle_rad", "maps.grid")),
        )
    except (TypeError, ValueError) as e:
        raise ResultsFileError(f"`maps.grid` has a field of the wrong type ({e})") from None
    map_times = _array(_get(maps, "times_s", "maps"), "maps.times_s", float)
    cells = grid.rows * grid.cols
    measured_pa = _frames(_get(maps, "measured_pa", "maps"), "maps.measured_pa", len(map_times), cells)
    simulated_pa = _frames(_get(maps, "simulated_pa", "maps"), "maps.simulated_pa", len(map_times), cells)

    instants = []
    for i, e in enumerate(_get(doc, "instants", "")):
        instants.append((str(_get(e, "name", f"instants[{i}]")), float(_get(e, "t_s", f"instants[{i}]"))))

    ankle = None
    if doc.get("ankle") is not None:
        a = doc["ankle"]
        a_pos = _flat(_get(a, "positions_m", "ankle"), "ankle.positions_m", float, 3)
        a_tri = _flat(_get(a, "triangles", "ankle"), "ankle.triangles", np.int64, 3)
        a_times = _array(_get(a, "times_s", "ankle"), "ankle.times_s", float)
        a_p = _frames(_get(a, "pressure_pa", "ankle"), "ankle.pressure_pa", len(a_times), len(a_tri))
        if a_tri.size and (a_tri.min() < 0 or a_tri.max() >= len(a_pos)):
            raise ResultsFileError(f"`ankle.triangles` names vertex {int(a_tri.max())} of {len(a_pos)}")
        ankle = Ankle(a_pos, a_tri, a_times, a_p)

    config = _get(model, "config", "model")
    relief = _relief(config)
    outline = _outline(config)
    return Results(
        path=path,
        trial_file=str(_get(trial, "file", "trial")),
        subject=str(_get(trial, "subject", "trial")),
        side=str(_get(trial, "side", "trial")),
        model_name=str(_get(model, "name", "model")),
        model_config=config,
        positions_m=positions,
        triangles=triangles,
        triangle_segment=tri_seg,
        vertex_segment=vert_seg,
        times_s=times,
        foot_position_m=_rows(_get(foot, "position_m", "simulation.poses.foot"), "simulation.poses.foot.position_m", n, 3),
        foot_wxyz=_rows(_get(foot, "quaternion_wxyz", "simulation.poses.foot"), "simulation.poses.foot.quaternion_wxyz", n, 4),
        toes_position_m=_rows(_get(toes, "position_m", "simulation.poses.toes"), "simulation.poses.toes.position_m", n, 3),
        toes_wxyz=_rows(_get(toes, "quaternion_wxyz", "simulation.poses.toes"), "simulation.poses.toes.quaternion_wxyz", n, 4),
        pressure_pa=_frames(_get(sim, "pressure_pa", "simulation"), "simulation.pressure_pa", n, len(triangles)),
        simulated=tracks["simulated"],
        measured=tracks["measured"],
        grid=grid,
        map_times_s=map_times,
        measured_pa=measured_pa.reshape(-1, grid.rows, grid.cols),
        simulated_pa=simulated_pa.reshape(-1, grid.rows, grid.cols),
        instants=instants,
        ankle=ankle,
        relief=relief,
        outline=outline,
    )


def load_results(path: str | Path) -> Results:
    """Reads and checks a results file; ResultsFileError names the file and the problem."""
    path = str(path)
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as e:
        raise ResultsFileError(f"{path}: cannot read it ({e.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ResultsFileError(f"{path}: not JSON ({e}): not a stancelab results document") from None
    try:
        return parse_results(doc, path)
    except ResultsFileError as e:
        raise ResultsFileError(f"{path}: {e}") from None
