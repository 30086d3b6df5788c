"""Tests of the foreign generator (unittest; needs numpy).

    python -m unittest tests/peer/foreign/test_generate.py      (from the repository root)

The stance is cut to its first 34 frames (8 unloaded, heel strike to foot-flat) to keep the test
short (about 20 s on one core).
"""

import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import generate  # noqa: E402

FRAMES = 34


def mot_vertical(path):
    with open(path) as f:
        lines = f.read().split("\n")
    end = next(i for i, ln in enumerate(lines) if ln.strip() == "endheader")
    labels = lines[end + 1].split("\t")
    data = np.array([[float(v) for v in ln.split("\t")] for ln in lines[end + 2:] if ln.strip()])
    col = {k: data[:, i] for i, k in enumerate(labels)}
    return col["ground_force_vy"], col["ground_force_px"], -col["ground_force_pz"]


class GeneratorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.a = generate.Trial(11, ["damping"]).run(max_frames=FRAMES)
        cls.b = generate.Trial(11, ["damping"]).run(max_frames=FRAMES)
        cls.dir = tempfile.mkdtemp(prefix="foreign-test-")
        cls.out, cls.truth, cls.frames, cls.clean = cls.a.write(cls.dir, "t")

    def test_deterministic_for_a_seed(self):
        for pa, pb in zip(self.a.p_frames, self.b.p_frames):
            np.testing.assert_array_equal(pa, pb)
        fa, sda, _ = self.a.read()
        fb, sdb, _ = self.b.read()
        np.testing.assert_array_equal(fa, fb)
        np.testing.assert_array_equal(sda, sdb)
        c = generate.Trial(12, ["damping"]).run(max_frames=FRAMES)
        self.assertFalse(np.array_equal(c.forces, self.a.forces), "another seed gives another trial")

    def test_total_force_follows_the_target(self):
        # The height root find stops at |F - target| < max(0.05 N, 2e-4 target) (generate.py,
        # Trial.run); 0.1 N or 0.05 % leaves room for the last secant step's rounding. The target
        # is the real plate's vertical force scaled to the body mass, so this is the GRF.
        target = self.a.kin["fz_target"]
        self.assertGreater(target.max(), 300.0)
        tol = np.maximum(0.1, 5e-4 * target)
        np.testing.assert_array_less(np.abs(self.a.forces - target), tol)

    def test_pressure_field_force_equals_the_mot_force(self):
        fz, cx, cy = mot_vertical(os.path.join(self.out, "grf.mot"))
        field = np.array([p.sum() * generate.GRID_H**2 for p in self.a.p_frames])
        np.testing.assert_allclose(fz, field, rtol=1e-7, atol=1e-6)  # %.8g in the file
        loaded = field > 0
        np.testing.assert_allclose(cx[loaded], self.a.cop[loaded, 0], atol=1e-7)
        np.testing.assert_allclose(cy[loaded], self.a.cop[loaded, 1], atol=1e-7)

    def test_ideal_sensor_keeps_total_force(self):
        # No noise, no threshold, no blur: every tissue point's force lands in one cell (3 x 3
        # sub-points, all inside the grid), so the total is kept to rounding; the centre of
        # pressure moves by at most the cell averaging (half a cell).
        t = generate.Trial(11, ["damping"], sensor={"noise_fraction": 0.0, "threshold_kpa": 0.0})
        t.run(max_frames=FRAMES)
        frames, sd, clean = t.read()
        np.testing.assert_array_equal(frames, clean)
        area = t.pitch_cell**2
        total = frames.reshape(len(frames), -1).sum(axis=1) * 1e3 * area
        np.testing.assert_allclose(total, t.forces, rtol=1e-9, atol=1e-9)
        rows, cols, origin, ang = t.grid()
        c = (np.arange(cols) + 0.5) * t.pitch_cell
        r = (np.arange(rows) + 0.5) * t.pitch_cell
        R = generate.rz(ang)[:2, :2]
        for i in np.nonzero(t.forces > 50)[0]:
            fr = frames[i]
            local = np.array([(fr.sum(axis=0) * c).sum(), (fr.sum(axis=1) * r).sum()]) / fr.sum()
            cop_lab = origin + R @ local
            p = t.p_frames[i][t.foot.mask]
            cop_field = (t.pos_frames[i][t.foot.mask] * p[:, None]).sum(axis=0) / p.sum()
            self.assertLess(np.linalg.norm(cop_lab - cop_field), 0.5 * t.pitch_cell)

    def test_noise_and_threshold(self):
        loaded = self.frames.reshape(len(self.frames), -1).max(axis=1) > 0
        self.assertTrue(((self.frames == 0) | (self.frames >= generate.THRESHOLD_KPA)).all())
        sd = np.array(self.truth["sensor"]["noise_sd_kpa"])
        peak = self.clean.reshape(len(self.clean), -1).max(axis=1)
        frac = self.truth["sensor"]["noise_fraction_of_frame_peak"]
        self.assertTrue(0.02 <= frac <= 0.07)
        np.testing.assert_allclose(sd[loaded], frac * peak[loaded])


if __name__ == "__main__":
    unittest.main()
