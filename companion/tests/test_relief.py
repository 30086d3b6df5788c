"""A results document whose model has a personal plantar relief: the companion reads the relief,
gives back the generic sole the relief was added to, colours it on the page's relief scale, and
refuses a malformed relief by name.

Run: python -m unittest discover -s companion/tests (from the repository root). With STANCELAB set
to the CLI binary, it also exports the example trial with and without a relief and checks that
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
from stancelab_companion.colors import RELIEF_TABLE, UNLOADED_RGB, nice_limit_mm, relief_rgb  # noqa: E402
from stancelab_companion.scene import relief_summary, vertex_relief_m  # noqa: E402
from test_document import minimal_document, run_companion  # noqa: E402


def band_relief(origin=(0.0, -0.06), pitch=0.005, cols=56, rows=25) -> dict:
    """The midfoot raised 4 mm and the metatarsal heads lowered 1.5 mm, in bands across a
    0.27 x 0.12 m plan (x as a fraction of a 0.26 m foot)."""
    x = (origin[0] + pitch * np.arange(cols)) / 0.26
    row = 0.004 * np.exp(-(((x - 0.45) / 0.08) ** 2)) - 0.0015 * np.exp(-(((x - 0.72) / 0.05) ** 2))
    return {"origin_m": list(origin), "pitch_m": pitch, "cols": cols, "rows": rows, "heights_m": np.tile(row, rows).tolist()}


def with_relief(relief: dict) -> dict:
    doc = minimal_document()
    doc["model"]["config"]["relief"] = relief
    return doc


class ReadsTheRelief(unittest.TestCase):
    def test_heights_are_bilinear_between_nodes_and_zero_outside(self):
        # A 3 x 3 raster, 10 mm apart, from (0, 0): only the middle node, at (10, 10) mm, is 2 mm.
        relief = {"origin_m": [0.0, 0.0], "pitch_m": 0.01, "cols": 3, "rows": 3, "heights_m": [0, 0, 0, 0, 0.002, 0, 0, 0, 0]}
        r = parse_results(with_relief(relief)).relief
        self.assertEqual(r.heights_m.shape, (3, 3))
        self.assertEqual(r.nonzero, 1)
        points = [[0.01, 0.01], [0.015, 0.01], [0.01, 0.005], [0.005, 0.005], [0.0125, 0.0175], [-0.001, 0.0], [0.03, 0.0], [0.0, 0.021]]
        # At the node; halfway to a neighbour along x and along y; a quarter of its weight in
        # the middle of a cell; (1 - 0.25)(1 - 0.75) of it off-centre; 0 outside (as
        # crates/core ReliefMap::height_m).
        np.testing.assert_allclose(r.height_m(np.array(points)), [0.002, 0.001, 0.001, 0.0005, 0.000375, 0.0, 0.0, 0.0], atol=1e-15)

    def test_the_generic_sole_is_the_exported_one_lowered_by_the_relief_in_z_only(self):
        doc = with_relief(band_relief())
        # Put the two triangles' vertices under the raised midfoot band.
        positions = np.array(doc["sole"]["positions_m"], dtype=float).reshape(-1, 3)
        positions[:, 0] = 0.112 + 0.1 * positions[:, 0]
        positions[:, 1] *= 0.3
        positions[:, 2] = 0.004
        doc["sole"]["positions_m"] = positions.ravel().tolist()
        r = parse_results(doc)
        generic = r.generic_positions_m
        np.testing.assert_array_equal(generic[:, :2], r.positions_m[:, :2])
        np.testing.assert_allclose(r.positions_m[:, 2] - generic[:, 2], r.relief.height_m(positions[:, :2]), atol=1e-18)
        self.assertTrue(np.all(r.positions_m[:, 2] - generic[:, 2] > 0.001), "under the raised band")
        plain = parse_results(minimal_document())
        self.assertIsNone(plain.relief)
        self.assertIs(plain.generic_positions_m, plain.positions_m, "without a relief the sole is the generic one")
        self.assertEqual(relief_summary(plain), "sole: generic (parametric)")
        self.assertEqual(relief_summary(r), "sole: personalised, relief -1.5 to +4.0 mm over 1400 nodes")

    def test_relief_colours_are_symmetric_about_zero_and_zero_is_no_relief(self):
        # The page's scale (web/relief_map.js niceLimitMm): 1, 2, 5 x 10^k mm at or above the
        # largest height.
        self.assertEqual([nice_limit_mm(v) for v in (0.0, 0.4, 1.0, 3.0, 4.0, 12.0)], [1.0, 0.5, 1.0, 5.0, 5.0, 20.0])
        rgb = relief_rgb(np.array([0.004, -0.004, 0.002, -0.002, 0.0, 0.02]), 4.0)
        self.assertEqual(rgb[0].tolist(), RELIEF_TABLE[255].tolist())
        self.assertEqual(rgb[1].tolist(), RELIEF_TABLE[0].tolist())
        # +-2 of 4 mm: entries rint(0.75 x 255) = 191 and rint(0.25 x 255) = 64, mirror images.
        self.assertEqual(rgb[2].tolist(), RELIEF_TABLE[191].tolist())
        self.assertEqual(rgb[3].tolist(), RELIEF_TABLE[64].tolist())
        self.assertEqual(tuple(rgb[4]), UNLOADED_RGB)
        self.assertEqual(rgb[5].tolist(), RELIEF_TABLE[255].tolist(), "clamped")
        # BrBG: raised blue-green, lowered brown.
        self.assertGreater(int(RELIEF_TABLE[255][2]), int(RELIEF_TABLE[255][0]))
        self.assertGreater(int(RELIEF_TABLE[0][0]), int(RELIEF_TABLE[0][2]))

    def test_a_relief_of_the_wrong_size_is_refused_by_name(self):
        relief = band_relief()
        relief["heights_m"].pop()
        with self.assertRaisesRegex(ResultsFileError, r"model\.config\.relief\.heights_m.*1399 entries.*25 x 56"):
            parse_results(with_relief(relief))
        tmp = Path(tempfile.mkdtemp(prefix="companion-relief-")) / "results.json"
        tmp.write_text(json.dumps(with_relief(relief)), encoding="utf-8")
        done = run_companion(tmp)
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertRegex(done.stderr.strip(), r"^error: .*results\.json: `model\.config\.relief\.heights_m` has 1399 entries")
        del relief["pitch_m"]
        with self.assertRaisesRegex(ResultsFileError, r"missing field `model\.config\.relief\.pitch_m`"):
            parse_results(with_relief(relief))


@unittest.skipUnless(os.environ.get("STANCELAB"), "set STANCELAB to the CLI binary")
class ExportedRelief(unittest.TestCase):
    def export(self, out: Path, *extra: str):
        trial = COMPANION.parent / "examples" / "synthetic.stlb"
        cmd = [os.environ["STANCELAB"], "export", str(trial), "--out", str(out), "--max-frames", "10", *extra]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        self.assertEqual(done.returncode, 0, done.stderr)
        return load_results(out)

    def test_the_companions_generic_sole_is_the_one_export_writes_without_the_relief(self):
        tmp = Path(tempfile.mkdtemp(prefix="companion-relief-export-"))
        model = tmp / "model.json"
        relief = band_relief()
        model.write_text(json.dumps({"relief": relief}), encoding="utf-8")
        personal = self.export(tmp / "personal.json", "--model", str(model))
        generic = self.export(tmp / "generic.json")
        self.assertEqual(personal.model_config["relief"], relief)
        self.assertIsNone(generic.relief)
        # The relief in Python (bilinear, as crates/core) undoes the relief in Rust: the
        # companion's generic sole is the exported generic sole to rounding (heights of
        # millimetres, f64: 1e-15 m).
        np.testing.assert_allclose(personal.generic_positions_m, generic.positions_m, rtol=0, atol=1e-15)
        lifted = vertex_relief_m(personal)
        self.assertGreater(int(np.count_nonzero(lifted > 0.001)), 100, "the midfoot band raises the sole")
        np.testing.assert_allclose(personal.positions_m[:, 2] - generic.positions_m[:, 2], lifted, atol=1e-15)


if __name__ == "__main__":
    unittest.main()
