"""The companion reads results documents and refuses bad ones with a readable message.

Run: python -m unittest discover -s companion/tests (from the repository root). Set
STANCELAB_RESULTS_EXAMPLE to a file written by `stancelab export` to also check a real one
(scripts/test.sh's test-companion stage does).
"""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

COMPANION = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(COMPANION))

from stancelab_companion import ResultsFileError, load_results, parse_results  # noqa: E402
from stancelab_companion.colors import nice_max_kpa, pressure_rgba  # noqa: E402
from stancelab_companion.scene import shared_max_kpa  # noqa: E402


def minimal_document() -> dict:
    """Two triangles (one per segment, four vertices, the shared edge duplicated), two
    simulation frames, a 2 x 3 grid with two map frames."""
    frames = 2
    pose = {"position_m": [[0.0, 0.0, 0.0]] * frames, "quaternion_wxyz": [[1.0, 0.0, 0.0, 0.0]] * frames}
    track = {"force_n": [[0.0, 0.0, 0.0], [0.0, 0.0, 100.0]], "cop_m": [None, [0.05, 0.0]]}
    return {
        "format": "stancelab-results",
        "version": 1,
        "units": {"length": "m", "time": "s", "force": "N", "pressure": "Pa", "angle": "rad"},
        "trial": {"file": "t.stlb", "subject": "S1", "side": "right", "stance_index": 0,
                  "stance": {"first": 0, "end": 2, "start_s": 0.0, "end_s": 0.01, "complete": True},
                  "drive": "pressure", "registration": "footprint", "notes": []},
        "model": {"name": "dem", "config": {"law": {"kind": "linear"}}},
        "sole": {
            "segments": ["foot", "toes"],
            "positions_m": [0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0.1, 0, 0, 0, 0.1, 0, 0.1, 0.1, 0],
            "triangles": [0, 2, 1, 3, 4, 5],
            "triangle_segment": [0, 1],
            "vertex_segment": [0, 0, 0, 1, 1, 1],
            "triangle_area_m2": [0.005, 0.005],
        },
        "simulation": {
            "times_s": [0.0, 0.01],
            "poses": {"foot": pose, "toes": copy.deepcopy(pose)},
            "mtp_angle_rad": [0.0, 0.0],
            "pressure_pa": [[0.0, 0.0], [12000.0, 8000.0]],
            "simulated": track,
            "measured": copy.deepcopy(track),
        },
        "maps": {
            "grid": {"rows": 2, "cols": 3, "row_pitch_m": 0.005, "col_pitch_m": 0.005,
                     "origin_m": [-0.01, -0.01], "angle_rad": 0.0},
            "sensor_mask": [True] * 6,
            "times_s": [0.0, 0.01],
            "measured_pa": [[0.0] * 6, [0.0, 1000.0, 2000.0, 0.0, 0.0, 201000.0]],
            "simulated_pa": [[0.0] * 6, [0.0, 900.0, 2100.0, 0.0, 0.0, 150000.0]],
        },
        "instants": [{"name": "IC", "t_s": 0.0, "map_frame": 0, "simulation_frame": 0}],
    }


def run_companion(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "stancelab_companion", str(path), "--port", "0"],
        cwd=COMPANION, capture_output=True, text=True, timeout=60,
    )


class ReadsDocuments(unittest.TestCase):
    def test_a_minimal_document_becomes_arrays_of_the_documented_shapes(self):
        r = parse_results(minimal_document())
        self.assertEqual(r.positions_m.shape, (6, 3))
        self.assertEqual(r.triangles.tolist(), [[0, 2, 1], [3, 4, 5]])
        self.assertEqual(r.measured_pa.shape, (2, 2, 3))
        # Row-major: cell (1, 2) is the last of frame 1.
        self.assertEqual(r.measured_pa[1, 1, 2], 201000.0)
        self.assertTrue(np.isnan(r.simulated.cop_m[0]).all())
        self.assertEqual(r.simulated.cop_m[1].tolist(), [0.05, 0.0])
        self.assertIsNone(r.ankle)

    def test_the_shared_scale_is_the_largest_map_pressure_rounded_up_to_50_kpa(self):
        # 201 kPa measured is the largest map value: 250 kPa, as web/legend.js niceMaxKpa.
        self.assertEqual(shared_max_kpa(parse_results(minimal_document())), 250.0)
        self.assertEqual(nice_max_kpa(0.0), 100.0)
        rgba = pressure_rgba(np.array([0.0, 125000.0, 250000.0, 900000.0]), 250.0)
        # Unloaded cells are transparent; viridis ends at (68, 1, 84) and (253, 231, 37).
        self.assertEqual(rgba[0, 3], 0)
        self.assertEqual(rgba[2, :3].tolist(), [253, 231, 37])
        self.assertEqual(rgba[3, :3].tolist(), [253, 231, 37])
        self.assertEqual(pressure_rgba(np.array([1.0]), 250.0)[0, :3].tolist(), [68, 1, 84])

    def test_an_ankle_section_is_read_when_present(self):
        doc = minimal_document()
        doc["ankle"] = {"positions_m": [0, 0, 0.05, 0.01, 0, 0.05, 0, 0.01, 0.05], "triangles": [0, 1, 2],
                        "times_s": [0.0, 0.01], "pressure_pa": [[0.0], [2.0e6]]}
        ankle = parse_results(doc).ankle
        self.assertEqual(ankle.pressure_pa.shape, (2, 1))
        doc["ankle"]["pressure_pa"] = [[0.0]]
        with self.assertRaisesRegex(ResultsFileError, r"ankle\.pressure_pa.*\(2, 1\)"):
            parse_results(doc)

    @unittest.skipUnless(os.environ.get("STANCELAB_RESULTS_EXAMPLE"), "set STANCELAB_RESULTS_EXAMPLE to an exported file")
    def test_an_exported_document_carries_the_simulated_vertical_force_in_its_element_pressures(self):
        r = load_results(os.environ["STANCELAB_RESULTS_EXAMPLE"])
        a, b, c = (r.positions_m[r.triangles[:, i]] for i in range(3))
        area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
        fz = r.pressure_pa @ area
        # Pressures are rounded to 1 Pa: at most 0.5 Pa x ~0.03 m2 of sole, < 0.02 N.
        np.testing.assert_allclose(fz, r.simulated.force_n[:, 2], atol=0.02, rtol=1e-9)
        self.assertGreater(r.simulated.force_n[:, 2].max(), 300.0, "a walking stance carries body weight")


class RefusesBadInput(unittest.TestCase):
    def write(self, doc, text=None) -> Path:
        tmp = Path(tempfile.mkdtemp(prefix="companion-test-"))
        path = tmp / "results.json"
        path.write_text(text if text is not None else json.dumps(doc), encoding="utf-8")
        return path

    def assertRefused(self, path: Path, *fragments: str):
        done = run_companion(path)
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertNotIn("Traceback", done.stderr)
        lines = done.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, done.stderr)
        self.assertTrue(lines[0].startswith("error: "), lines[0])
        self.assertIn(str(path), lines[0])
        for fragment in fragments:
            self.assertIn(fragment, lines[0])
        self.assertEqual(done.stdout, "", "nothing served, no URL printed")

    def test_another_version_says_which_version_and_what_to_do(self):
        doc = minimal_document()
        doc["version"] = 2
        self.assertRefused(self.write(doc), "version 2 cannot be read", "reads version 1", "stancelab export")

    def test_a_missing_section_is_named(self):
        doc = minimal_document()
        del doc["sole"]
        self.assertRefused(self.write(doc), "missing field `sole`")

    def test_a_missing_nested_field_is_named_with_its_path(self):
        doc = minimal_document()
        del doc["simulation"]["poses"]["toes"]["quaternion_wxyz"]
        self.assertRefused(self.write(doc), "missing field `simulation.poses.toes.quaternion_wxyz`")

    def test_a_short_pressure_frame_is_named(self):
        doc = minimal_document()
        doc["simulation"]["pressure_pa"][1].pop()
        self.assertRefused(self.write(doc), "simulation.pressure_pa")

    def test_another_format_and_not_json_are_refused(self):
        doc = minimal_document()
        doc["format"] = "something-else"
        self.assertRefused(self.write(doc), "format is 'something-else'")
        self.assertRefused(self.write(None, text="{not json"), "not JSON")

    @unittest.skipUnless(os.environ.get("STANCELAB"), "set STANCELAB to the CLI binary")
    def test_a_trial_whose_export_fails_reports_the_cli_error_on_one_line(self):
        trial = COMPANION.parent / "examples" / "synthetic.stlb"
        done = subprocess.run(
            [sys.executable, "-m", "stancelab_companion", str(trial), "--", "--law", "bogus"],
            cwd=COMPANION, capture_output=True, text=True, timeout=120,
        )
        self.assertEqual(done.returncode, 2, done.stderr)
        lines = done.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, done.stderr)
        self.assertTrue(lines[0].startswith(f"error: stancelab export {trial}: "), lines[0])
        self.assertIn("bogus", lines[0])

    def test_a_missing_file_is_refused(self):
        missing = Path(tempfile.gettempdir()) / "no-such-dir-companion" / "results.json"
        self.assertRefused(missing, "no such file")


if __name__ == "__main__":
    unittest.main()
