"""The viser scene and GUI of one or more results documents.

Scene (lab frame, z up, metres):
  /sole/foot, /sole/toes  the sole's two segments at their simulated poses, each triangle
                          coloured by its element pressure on the shared kPa scale (viridis),
                          or each vertex by the personal relief under it (BrBG, mm)
  /sole/generic/foot, /sole/generic/toes   the generic sole (the exported one without the
                          model's relief) as a wireframe at the same poses (relief only)
  /ground/grid            the ground plane z = 0
  /ground/map             the pressure map at the sensor grid's placement: simulated,
                          measured or their difference
  /grf/simulated          ground-reaction force arrow from the simulated centre of pressure
  /grf/measured           the measured (driving) force arrow
  /cop/simulated_path, /cop/measured_path   centre-of-pressure paths over the stance
  /ankle/talus            the talus coloured by cartilage pressure (ankle section only)
GUI: results selector (several files), stance-time slider with the gait instants, play
button, map toggle (simulated / measured / difference), and for a model with a personal relief
the sole colour (pressure / relief) and the generic sole's wireframe.
"""

from __future__ import annotations

import threading
import time
from typing import Optional

import numpy as np
import trimesh
import viser

from .colors import (
    UNLOADED_RGB,
    difference_rgba,
    nice_limit_mm,
    nice_max_kpa,
    pressure_rgb,
    pressure_rgba,
    relief_rgb,
)
from .document import Results

#: Arrow length per newton: 800 N (about body weight) draws 0.2 m.
ARROW_M_PER_N = 0.2 / 800.0
#: Playback speed, stance seconds per wall-clock second (a 0.6 s stance plays in 2.4 s).
PLAY_RATE = 0.25
#: Opacity of loaded map cells (0-255).
MAP_ALPHA = 200
MAP_MODES = ("simulated", "measured", "difference")
SOLE_COLOURS = ("pressure", "relief")
#: The generic sole's wireframe colour.
GENERIC_RGB = (90, 90, 90)
SCENE_NODES = (
    "/sole/foot",
    "/sole/toes",
    "/ground/grid",
    "/ground/map",
    "/grf/simulated",
    "/grf/measured",
    "/cop/simulated_path",
    "/cop/measured_path",
)


def shared_max_kpa(results: Results) -> float:
    """Top of the shared kPa scale: the largest measured or simulated map pressure, rounded
    up to 50 kPa (the web viewer's scale); element pressures above it saturate."""
    top = max(float(np.max(results.measured_pa, initial=0.0)), float(np.max(results.simulated_pa, initial=0.0)))
    return nice_max_kpa(top / 1000.0)


def _z_rotation_wxyz(angle_rad: float) -> np.ndarray:
    return np.array([np.cos(angle_rad / 2), 0.0, 0.0, np.sin(angle_rad / 2)])


def _nearest(times: np.ndarray, t: float) -> int:
    return int(np.argmin(np.abs(times - t))) if len(times) else 0


def _coloured_mesh(positions: np.ndarray, triangles: np.ndarray, rgb: np.ndarray) -> trimesh.Trimesh:
    """A mesh with one colour per triangle (unshared corners), drawn from both sides: the sole
    faces the ground and is mostly seen from above."""
    corners = positions[triangles].reshape(-1, 3)
    faces = np.arange(len(corners)).reshape(-1, 3)
    faces = np.vstack([faces, faces[:, ::-1]])
    rgba = np.empty((len(corners), 4), dtype=np.uint8)
    rgba[:, :3] = np.repeat(rgb, 3, axis=0)
    rgba[:, 3] = 255
    return trimesh.Trimesh(corners, faces, vertex_colors=rgba, process=False)


def _vertex_coloured_mesh(positions: np.ndarray, triangles: np.ndarray, rgb: np.ndarray) -> trimesh.Trimesh:
    """A mesh with one colour per vertex (`rgb` indexed as `positions`), drawn from both sides."""
    corners = positions[triangles].reshape(-1, 3)
    faces = np.arange(len(corners)).reshape(-1, 3)
    faces = np.vstack([faces, faces[:, ::-1]])
    rgba = np.empty((len(corners), 4), dtype=np.uint8)
    rgba[:, :3] = rgb[triangles].reshape(-1, 3)
    rgba[:, 3] = 255
    return trimesh.Trimesh(corners, faces, vertex_colors=rgba, process=False)


def relief_summary(results: Results) -> str:
    """One line naming the sole of a document: generic, or personalised with its relief's
    nodes and range (mm)."""
    relief = results.relief
    outline = ", personal outline" if results.outline is not None else ""
    if relief is None or relief.nonzero == 0:
        return "sole: personal outline, no relief" if outline else "sole: generic (parametric)"
    lo, hi = float(relief.heights_m.min()) * 1000.0, float(relief.heights_m.max()) * 1000.0
    return f"sole: personalised, relief {lo:+.1f} to {hi:+.1f} mm over {relief.nonzero} nodes{outline}"


def vertex_relief_m(results: Results) -> np.ndarray:
    """The relief's height under each sole vertex, m (zero without a relief)."""
    if results.relief is None:
        return np.zeros(len(results.positions_m))
    return results.relief.height_m(results.positions_m[:, :2])


class Companion:
    """A viser server showing results documents; `set_time` moves every node to a stance time."""

    def __init__(self, server: viser.ViserServer, documents: list[Results]):
        if not documents:
            raise ValueError("no results to show")
        self.server = server
        self.documents = documents
        self.lock = threading.RLock()
        self.playing = False
        self._play_thread: Optional[threading.Thread] = None
        self._talus: Optional[viser.GlbHandle] = None
        self._generic: dict[str, viser.MeshHandle] = {}
        self.personal = False
        self.relief_limit_mm = 1.0
        self.vertex_relief_m = np.zeros(0)
        server.scene.set_up_direction("+z")
        # No HDRI environment (it would be fetched from the network): plain lights instead.
        server.scene.configure_environment_map(None)
        server.scene.add_light_hemisphere("/lights/sky", sky_color=(255, 255, 255), ground_color=(120, 120, 120), intensity=2.0)
        server.scene.add_light_directional("/lights/sun", intensity=1.5, position=(-0.5, -1.0, 2.0), cast_shadow=False)
        server.gui.configure_theme(control_width="large")
        self._build_gui()
        self.select(0)

    # ----------------------------------------------------------------------------- GUI
    def _build_gui(self) -> None:
        gui = self.server.gui
        labels = [d.label for d in self.documents]
        self.selector = None
        if len(self.documents) > 1:
            self.selector = gui.add_dropdown("Results (law / model)", labels, initial_value=labels[0])
            self.selector.on_update(lambda _: self.select(labels.index(self.selector.value)))
        self.map_mode = gui.add_button_group("Map", MAP_MODES)
        self.map_mode_value = MAP_MODES[0]

        def on_mode(event: viser.GuiEvent) -> None:
            self.map_mode_value = str(event.target.value)
            self.render()

        self.map_mode.on_click(on_mode)
        self.sole_colour = gui.add_button_group("Sole colour", SOLE_COLOURS)
        self.sole_colour_value = SOLE_COLOURS[0]

        def on_sole_colour(event: viser.GuiEvent) -> None:
            self.sole_colour_value = str(event.target.value)
            self.render()

        self.sole_colour.on_click(on_sole_colour)
        self.show_generic = gui.add_checkbox("Show generic sole", initial_value=False)
        self.show_generic.on_update(lambda _: self.render())
        self.show_sole = gui.add_checkbox("Show sole", initial_value=True)
        self.show_map = gui.add_checkbox("Show map", initial_value=True)
        self.show_sole.on_update(lambda _: self.render())
        self.show_map.on_update(lambda _: self.render())
        self.play_button = gui.add_button("Play")
        self.play_button.on_click(lambda _: self.toggle_play())
        self.slider = None
        self.info = gui.add_markdown("")

    def _make_slider(self, doc: Results) -> None:
        t0, t1 = float(doc.times_s[0]), float(doc.times_s[-1])
        step = float(np.min(np.diff(doc.times_s))) if len(doc.times_s) > 1 else 0.001
        marks = tuple((round(t, 4), name) for name, t in doc.instants if t0 <= t <= t1) or None
        # Open at midstance, where both maps are loaded.
        start = next((t for name, t in doc.instants if name == "MS" and t0 <= t <= t1), t0)
        if self.slider is not None:
            self.slider.remove()
        self.slider = self.server.gui.add_slider(
            "Stance time (s)", min=t0, max=t1, step=max(step, 1e-4), initial_value=start, marks=marks, order=-1
        )
        self.slider.on_update(lambda _: self.render())

    # ----------------------------------------------------------------------------- scene
    def select(self, index: int) -> None:
        """Shows document `index`: rebuilds the static nodes and the slider."""
        with self.lock:
            self.doc = self.documents[index]
            doc = self.doc
            self.max_kpa = shared_max_kpa(doc)
            scene = self.server.scene
            g = doc.grid
            extent = max(g.cols * g.col_pitch_m, g.rows * g.row_pitch_m) * 2.0
            centre = g.origin_m + self._rotate(g.angle_rad, np.array([g.cols * g.col_pitch_m, g.rows * g.row_pitch_m]) / 2)
            scene.add_grid(
                "/ground/grid",
                width=extent,
                height=extent,
                plane="xy",
                cell_size=0.05,
                section_size=0.25,
                position=(centre[0], centre[1], -0.0005),
            )
            for key, colour in (("simulated", (230, 90, 40)), ("measured", (40, 40, 40))):
                cop = getattr(doc, key).cop_m
                cop = cop[np.all(np.isfinite(cop), axis=1)]
                if len(cop) >= 2:
                    pts = np.column_stack([cop, np.full(len(cop), 0.002)])
                    segments = np.stack([pts[:-1], pts[1:]], axis=1)
                    scene.add_line_segments(f"/cop/{key}_path", segments, colors=colour, line_width=3.0)
            if doc.ankle is None and self._talus is not None:
                self._talus.remove()
                self._talus = None
            self._show_relief(doc)
            self._make_slider(doc)
            self.server.initial_camera.look_at = (centre[0], centre[1], 0.0)
            self.server.initial_camera.position = (centre[0] - 0.18, centre[1] - 0.32, 0.26)
            for client in self.server.get_clients().values():
                client.camera.look_at = (centre[0], centre[1], 0.0)
                client.camera.position = (centre[0] - 0.18, centre[1] - 0.32, 0.26)
        self.render()

    def _show_relief(self, doc: Results) -> None:
        """The relief's controls and the generic sole's wireframe, for a document whose model
        has a personal relief or outline (the colour switch only with a relief); removed
        otherwise."""
        has_relief = doc.relief is not None and doc.relief.nonzero > 0
        self.personal = has_relief or doc.outline is not None
        self.sole_colour.visible = has_relief
        self.show_generic.visible = self.personal
        for handle in self._generic.values():
            handle.remove()
        self._generic = {}
        if not has_relief:
            self.sole_colour_value = SOLE_COLOURS[0]
        if not self.personal:
            return
        if has_relief:
            # The page's scale: the largest node height, on 1-2-5 mm steps.
            self.relief_limit_mm = nice_limit_mm(float(np.max(np.abs(doc.relief.heights_m))) * 1000.0)
        self.vertex_relief_m = vertex_relief_m(doc)
        generic = doc.generic_positions_m
        for seg, name in ((0, "foot"), (1, "toes")):
            mask = doc.triangle_segment == seg
            if mask.any():
                self._generic[name] = self.server.scene.add_mesh_simple(
                    f"/sole/generic/{name}",
                    generic,
                    doc.triangles[mask],
                    color=GENERIC_RGB,
                    wireframe=True,
                    visible=False,
                )

    @staticmethod
    def _rotate(angle_rad: float, v: np.ndarray) -> np.ndarray:
        c, s = np.cos(angle_rad), np.sin(angle_rad)
        return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])

    def _map_image(self, frame: int) -> np.ndarray:
        doc = self.doc
        measured = doc.measured_pa[frame]
        simulated = doc.simulated_pa[frame]
        if self.map_mode_value == "measured":
            rgba = pressure_rgba(measured, self.max_kpa)
        elif self.map_mode_value == "difference":
            rgba = difference_rgba(simulated - measured, self.max_kpa, (measured > 0) | (simulated > 0))
        else:
            rgba = pressure_rgba(simulated, self.max_kpa)
        # Loaded cells slightly see-through: the indented sole lies at and below z = 0.
        rgba[..., 3] = np.minimum(rgba[..., 3], MAP_ALPHA)
        # Row 0 is at grid-local y = 0, the bottom edge of the image plane (image rows run
        # top to bottom): flip.
        return np.ascontiguousarray(rgba[::-1])

    def render(self) -> None:
        """Moves every node to the slider's time."""
        with self.lock:
            doc = self.doc
            scene = self.server.scene
            t = float(self.slider.value) if self.slider is not None else float(doc.times_s[0])
            k = _nearest(doc.times_s, t)
            colours = pressure_rgb(doc.pressure_pa[k], self.max_kpa)
            colours[doc.pressure_pa[k] <= 0.0] = UNLOADED_RGB
            by_relief = self.personal and self.sole_colour_value == "relief"
            vertex_colours = relief_rgb(self.vertex_relief_m, self.relief_limit_mm) if by_relief else None
            for seg, name in ((0, "foot"), (1, "toes")):
                mask = doc.triangle_segment == seg
                if not mask.any():
                    continue
                position = doc.foot_position_m[k] if seg == 0 else doc.toes_position_m[k]
                wxyz = doc.foot_wxyz[k] if seg == 0 else doc.toes_wxyz[k]
                mesh = (
                    _vertex_coloured_mesh(doc.positions_m, doc.triangles[mask], vertex_colours)
                    if vertex_colours is not None
                    else _coloured_mesh(doc.positions_m, doc.triangles[mask], colours[mask])
                )
                scene.add_mesh_trimesh(
                    f"/sole/{name}", mesh, wxyz=wxyz, position=position, visible=bool(self.show_sole.value)
                )
                generic = self._generic.get(name)
                if generic is not None:
                    generic.wxyz = wxyz
                    generic.position = position
                    generic.visible = bool(self.show_generic.value)

            g = doc.grid
            f = _nearest(doc.map_times_s, t)
            size = np.array([g.cols * g.col_pitch_m, g.rows * g.row_pitch_m])
            centre = g.origin_m + self._rotate(g.angle_rad, size / 2)
            scene.add_image(
                "/ground/map",
                self._map_image(f),
                render_width=float(size[0]),
                render_height=float(size[1]),
                format="png",
                position=(centre[0], centre[1], 0.0),
                wxyz=_z_rotation_wxyz(g.angle_rad),
                visible=bool(self.show_map.value),
            )

            for key, colour in (("simulated", (230, 90, 40)), ("measured", (60, 60, 60))):
                track = getattr(doc, key)
                cop, force = track.cop_m[k], track.force_n[k]
                start = np.array([cop[0], cop[1], 0.002]) if np.all(np.isfinite(cop)) else None
                if start is None or force[2] <= 0:
                    start, force = np.zeros(3), np.zeros(3)
                end = start + force * ARROW_M_PER_N
                scene.add_arrows(
                    f"/grf/{key}",
                    np.array([[start, end]]),
                    colors=colour,
                    shaft_radius=0.003,
                    head_radius=0.008,
                    head_length=0.02,
                    visible=bool(np.linalg.norm(force) > 0),
                )

            ankle_line = ""
            if doc.ankle is not None and len(doc.ankle.times_s):
                a = doc.ankle
                j = _nearest(a.times_s, t)
                # Cartilage pressures are MPa, not kPa: the talus has its own viridis scale.
                talus_max_kpa = nice_max_kpa(float(np.max(a.pressure_pa, initial=0.0)) / 1000.0)
                ankle_line = f"  \ntalus (cartilage) scale 0-{talus_max_kpa:.0f} kPa, at {a.times_s[j]:.3f} s"
                rgb = pressure_rgb(a.pressure_pa[j], talus_max_kpa)
                rgb[a.pressure_pa[j] <= 0.0] = UNLOADED_RGB
                self._talus = scene.add_mesh_trimesh(
                    "/ankle/talus",
                    _coloured_mesh(a.positions_m, a.triangles, rgb),
                    wxyz=doc.foot_wxyz[k],
                    position=doc.foot_position_m[k],
                )

            sim_fz = doc.simulated.force_n[k][2]
            meas_fz = doc.measured.force_n[k][2]
            peak = float(np.max(doc.pressure_pa[k], initial=0.0)) / 1000.0
            relief_line = ""
            if by_relief:
                relief_line = f"  \nsole colour: relief, -{self.relief_limit_mm:g} (lowered, brown) to +{self.relief_limit_mm:g} mm (raised, blue-green)"
            self.info.content = (
                f"**{doc.model_name}** · {doc.subject} ({doc.side})  \n"
                f"{relief_summary(doc)}  \n"
                f"t = {doc.times_s[k]:.3f} s · map frame at {doc.map_times_s[f]:.3f} s  \n"
                f"F<sub>z</sub> simulated {sim_fz:.0f} N · measured {meas_fz:.0f} N  \n"
                f"peak element pressure {peak:.0f} kPa · scale 0-{self.max_kpa:.0f} kPa (viridis)"
                + relief_line
                + ankle_line
            )

    # ----------------------------------------------------------------------------- playback
    def toggle_play(self) -> None:
        self.playing = not self.playing
        self.play_button.label = "Pause" if self.playing else "Play"
        if self.playing and (self._play_thread is None or not self._play_thread.is_alive()):
            self._play_thread = threading.Thread(target=self._play, daemon=True)
            self._play_thread.start()

    def _play(self) -> None:
        last = time.monotonic()
        while self.playing:
            time.sleep(1 / 30)
            now = time.monotonic()
            slider = self.slider
            if slider is None:
                continue
            t = slider.value + (now - last) * PLAY_RATE
            last = now
            slider.value = t if t <= slider.max else slider.min
