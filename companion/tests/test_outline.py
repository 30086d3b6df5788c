"""A results document whose model has a personal outline: the companion reads it, gives back the
generic sole the outline (and relief) reshaped, names it in the sole line, and refuses a malformed
outline by name.

Run: python -m unittest discover -s companion/tests (from the repository root). With STANCELAB set
to the CLI binary, it also exports the example trial with and without an outline and checks that
the companion's generic sole is the one `stancelab export` writes.
"""

from __future__ import annotations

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
sys.path.insert(0, str(Path(__file__).resolve().parent))

from stancelab_companion import ResultsFileError, load_results, parse_results  # noqa: E402
from stancelab_companion.scene import relief_summary  # noqa: E402
from test_document import minimal_document  # noqa: E402
from test_relief import band_relief  # noqa: E402


def outline() -> dict:
    """The heel 8 % narrower, the forefoot 6 % wider and 3 mm to the left, the heads' line 4 mm
    further back (a 0.26 m foot)."""
    return {
        "along_from_m": [0.0, 0.185, 0.26],
        "along_to_m": [0.0, 0.181, 0.258],
        "stations_m": [0.03, 0.08, 0.13, 0.18, 0.22],
        "shift_m": [0.0, 0.0, 0.0, 0.003, 0.001],
        "scale": [0.92, 0.95, 1.0, 1.06, 1.02],
    }


def with_model(**config) -> dict:
    doc = minimal_document()
    doc["model"]["config"].update(config)
    return doc


class ReadsTheOutline(unittest.TestCase):
    def test_undo_inverts_the_stretch_and_the_cross_sections(self):
        o = parse_results(with_model(outline=outline())).outline
        generic = np.array([[0.1, 0.02], [0.2, -0.03], [0.27, 0.01], [-0.005, 0.0]])
        # The warp as crates/core OutlineWarp::apply: stretch, then shift + scale at the
        # stretched x; rigid beyond the end knots.
        f, t = np.array(outline()["along_from_m"]), np.array(outline()["along_to_m"])
        x = np.interp(generic[:, 0], f, t)
        x[generic[:, 0] > f[-1]] = generic[generic[:, 0] > f[-1], 0] - f[-1] + t[-1]
        x[generic[:, 0] < f[0]] = generic[generic[:, 0] < f[0], 0] - f[0] + t[0]
        st = outline()["stations_m"]
        y = np.interp(x, st, outline()["shift_m"]) + np.interp(x, st, outline()["scale"]) * generic[:, 1]
        np.testing.assert_allclose(o.undo(np.column_stack([x, y])), generic, atol=1e-15)

    def test_the_sole_line_names_the_outline(self):
        self.assertEqual(relief_summary(parse_results(with_model(outline=outline()))), "sole: personal outline, no relief")
        both = relief_summary(parse_results(with_model(outline=outline(), relief=band_relief())))
        self.assertTrue(both.startswith("sole: personalised, relief") and both.endswith(", personal outline"), both)

    def test_a_malformed_outline_is_refused_by_name(self):
        for key, value, words in [
            ("scale", [1.0, 1.0], "one shift and one scale"),
            ("stations_m", [0.03, 0.02, 0.13, 0.18, 0.22], "strictly ascending"),
            ("along_to_m", [0.0, 0.1], "one target per knot"),
            ("scale", [0.92, 0.95, -1.0, 1.06, 1.02], "not positive"),
        ]:
            bad = outline()
            bad[key] = value
            with self.assertRaises(ResultsFileError) as caught:
                parse_results(with_model(outline=bad))
            self.assertIn("model.config.outline", str(caught.exception))
            self.assertIn(words, str(caught.exception))


@unittest.skipUnless(os.environ.get("STANCELAB"), "set STANCELAB to the CLI binary")
class ExportedOutline(unittest.TestCase):
    def export(self, out: Path, *extra: str):
        trial = COMPANION.parent / "examples" / "synthetic.stlb"
        cmd = [os.environ["STANCELAB"], "export", str(trial), "--out", str(out), "--max-frames", "10", *extra]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        self.assertEqual(done.returncode, 0, done.stderr)
        return load_results(out)

    def test_the_companions_generic_sole_is_the_one_export_writes_without_the_outline(self):
        tmp = Path(tempfile.mkdtemp(prefix="companion-outline-export-"))
        model = tmp / "model.json"
        model.write_text(json.dumps({"outline": outline(), "relief": band_relief()}), encoding="utf-8")
        personal = self.export(tmp / "personal.json", "--model", str(model))
        generic = self.export(tmp / "generic.json")
        self.assertIsNotNone(personal.outline)
        self.assertIsNone(generic.outline)
        # The plan moved (by millimetres) and Python's inverse brings it back to rounding.
        moved = np.abs(personal.positions_m[:, :2] - generic.positions_m[:, :2]).max()
        self.assertGreater(moved, 0.002)
        np.testing.assert_allclose(personal.generic_positions_m, generic.positions_m, rtol=0, atol=1e-12)


if __name__ == "__main__":
    unittest.main()
