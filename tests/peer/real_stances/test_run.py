"""Unit tests of run.py's pure functions: labels, agreement, ranges, the seed 000 metric, the goal
checks and the table formatting. No CLI needed.

    python -m unittest discover -s tests/peer/real_stances
"""

import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import run  # noqa: E402


class SideFromNotes(unittest.TestCase):
    def test_reads_the_side_and_keeps_the_note(self):
        notes = [
            "drive: pressure",
            "the trial does not say which foot: left foot, from the insole's outline (set the subject's side to override)",
        ]
        side, note = run.side_from_notes(notes)
        self.assertEqual(side, "left")
        self.assertEqual(note, notes[1])

    def test_no_side_note(self):
        self.assertEqual(run.side_from_notes(["registration: footprint"]), (None, None))
        self.assertEqual(run.side_from_notes(None), (None, None))

    def test_does_not_take_leftover_for_left(self):
        self.assertEqual(run.side_from_notes(["leftover foothold"]), (None, None))


class DiagnosisLabel(unittest.TestCase):
    def test_effects_in_order(self):
        self.assertEqual(run.diagnosis_label(["sensor-blur", "damping"], False), "sensor-blur + damping")
        self.assertNotEqual(
            run.diagnosis_label(["sensor-blur", "damping"], False),
            run.diagnosis_label(["damping", "sensor-blur"], False),
        )

    def test_effects_win_over_unexplained(self):
        self.assertEqual(run.diagnosis_label(["toe-flexion"], True), "toe-flexion")

    def test_no_effect(self):
        self.assertEqual(run.diagnosis_label([], True), "unexplained")
        self.assertEqual(run.diagnosis_label([], False), "nothing")


class Agreement(unittest.TestCase):
    def test_most_common(self):
        a = run.agreement(["unexplained", "sensor-blur", "unexplained", "unexplained"])
        self.assertEqual((a["label"], a["count"], a["n"]), ("unexplained", 3, 4))
        self.assertEqual(a["tied"], ["unexplained"])

    def test_tie_goes_to_first_seen(self):
        a = run.agreement(["damping", "sensor-blur", "sensor-blur", "damping"])
        self.assertEqual(a["label"], "damping")
        self.assertEqual(a["count"], 2)
        self.assertEqual(a["tied"], ["damping", "sensor-blur"])

    def test_empty(self):
        self.assertEqual(run.agreement([]), {"label": None, "count": 0, "n": 0, "tied": []})


class Ranges(unittest.TestCase):
    def test_range_skips_none(self):
        self.assertEqual(run.value_range([3.0, None, 1.5, 2.0]), (1.5, 3.0))
        self.assertIsNone(run.value_range([None, None]))
        self.assertIsNone(run.value_range([]))

    def test_median(self):
        self.assertEqual(run.median_or_none([4.0, None, 1.0, 2.0]), 2.0)
        self.assertIsNone(run.median_or_none([None]))


class Seed000Metric(unittest.TestCase):
    def test_mean_absolute_over_cells_with_an_error(self):
        cells = [
            {"area": "foot", "instant": "IC", "peak_error_pct": -10.0},
            {"area": "foot", "instant": "LR", "peak_error_pct": 20.0},
            {"area": {"subarea": "forefoot"}, "instant": "IC", "peak_error_pct": None},
            {"area": {"subarea": "forefoot"}, "instant": "LR", "peak_error_pct": 0.0},
        ]
        mean, n = run.seed000_metric(cells)
        self.assertEqual(n, 3)
        self.assertAlmostEqual(mean, 10.0)

    def test_no_cell(self):
        self.assertEqual(run.seed000_metric([]), (None, 0))
        self.assertEqual(run.seed000_metric([{"peak_error_pct": None}]), (None, 0))


class GoalChecks(unittest.TestCase):
    def test_agreement_all_but_one(self):
        self.assertEqual(run.check_agreement(run.agreement(["a", "a", "a", "b"]))["status"], "met")
        self.assertEqual(run.check_agreement(run.agreement(["a", "a", "b", "c"]))["status"], "NOT met")
        self.assertEqual(run.check_agreement(run.agreement(["a", "b"]))["status"], "met")
        self.assertEqual(run.check_agreement(run.agreement(["a", "b", "c"]))["status"], "NOT met")
        self.assertEqual(run.check_agreement(run.agreement([]))["status"], "n/a")

    def test_agreement_measured_names_count_and_label(self):
        c = run.check_agreement(run.agreement(["x", "y", "x"]))
        self.assertIn("2 of 3", c["measured"])
        self.assertIn("x", c["measured"])

    def test_at_most(self):
        self.assertEqual(run.check_at_most([1.0, 2.0], 2.0)["status"], "met")
        self.assertEqual(run.check_at_most([1.0, 2.01], 2.0)["status"], "NOT met")
        c = run.check_at_most([1.5, 3.25, 0.5], 2.0, 2, "x")
        self.assertEqual(c["measured"], "max 3.25x; 2 of 3 stances within")

    def test_at_most_with_missing_values(self):
        self.assertEqual(run.check_at_most([1.0, None], 2.0)["status"], "n/a")
        self.assertEqual(run.check_at_most([3.0, None], 2.0)["status"], "NOT met")
        self.assertEqual(run.check_at_most([None, None], 2.0)["status"], "n/a")
        self.assertEqual(run.check_at_most([], 2.0, none_reason="no stance")["measured"], "n/a: no stance")

    def test_feet_k(self):
        self.assertEqual(run.check_feet_k(13.0, 10.0)["status"], "met")
        self.assertEqual(run.check_feet_k(10.0, 13.0)["status"], "met")
        self.assertEqual(run.check_feet_k(13.1, 10.0)["status"], "NOT met")
        self.assertEqual(run.check_feet_k(10.0, 13.1)["status"], "NOT met")
        c = run.check_feet_k(16.0, 4.0)
        self.assertAlmostEqual(c["ratio"], 4.0)
        self.assertAlmostEqual(c["spread"], 3.0)
        self.assertEqual(run.check_feet_k(None, 4.0)["status"], "n/a")

    def test_goal_rows_keep_the_goal_wording(self):
        stance = {
            "rmse_over_floor": 1.5,
            "seed000_final_pct": 9.0,
            "seed000_default_pct": 7.0,
            "diagnose_wall_s": 4.0,
        }
        files = [{"name": "A", "diagnosed": [stance, dict(stance)], "agreement": run.agreement(["x", "x"])}]
        feet = run.check_feet_k(1.0, 1.0)
        rows = run.goal_rows(files, feet)
        goals = {r[0] for r in rows}
        self.assertEqual(
            goals,
            {run.GOAL_AGREEMENT, run.GOAL_RMSE_FLOOR, run.GOAL_SEED000, run.GOAL_FEET_K, run.GOAL_TIME},
        )
        status = {(r[0], r[1]): r[3] for r in rows}
        self.assertEqual(status[(run.GOAL_SEED000, "A, diagnosis's final model")], "NOT met")
        self.assertEqual(status[(run.GOAL_SEED000, "A, compare's default model (k = 20 MPa/m)")], "met")
        self.assertEqual(status[(run.GOAL_RMSE_FLOOR, "A")], "met")
        self.assertEqual(status[(run.GOAL_TIME, "A")], "met")


class StartValue(unittest.TestCase):
    def test_k_left_at_the_start_value(self):
        self.assertTrue(run.at_start_value(19.99999999999998))
        self.assertFalse(run.at_start_value(19.67))
        self.assertFalse(run.at_start_value(None))


class Formatting(unittest.TestCase):
    def test_fmt(self):
        self.assertEqual(run.fmt(None), "n/a")
        self.assertEqual(run.fmt(1.23456, 2), "1.23")
        self.assertEqual(run.fmt(3), "3")
        self.assertEqual(run.fmt(True), "yes")
        self.assertEqual(run.fmt_range((1.0, 2.5), 1), "1.0 - 2.5")
        self.assertEqual(run.fmt_range(None), "n/a")

    def test_markdown_table(self):
        t = run.markdown_table(["a", "b"], [(1, "x|y"), (None, 2.5)])
        self.assertEqual(t.splitlines(), ["| a | b |", "|---|---|", "| 1 | x\\|y |", "| None | 2.5 |"])

    def test_markdown_table_rejects_a_short_row(self):
        with self.assertRaises(ValueError):
            run.markdown_table(["a", "b"], [(1,)])

    def test_unexplained_cell(self):
        self.assertEqual(run.unexplained_cell(None), "no")
        u = {"region": "hindfoot", "stance_percent": [80.0, 90.0], "ratio_to_floor": 15.16}
        self.assertEqual(run.unexplained_cell(u), "hindfoot, 80-90 %, 15.2x floor")
        self.assertEqual(run.unexplained_cell({"region": None}), "n/a, n/a, n/ax floor")


class FinalModelFlags(unittest.TestCase):
    def plain(self):
        return {
            "effects": {"sensor_blur": None, "toe_flexion": None},
            "friction": {"kind": "none"},
            "law": {"kind": "linear", "stiffness_pa_per_m": 15938688.5, "dissipation_s_per_m": 0.0},
            "regional_stiffness": False,
        }

    def test_plain_linear_law(self):
        self.assertEqual(
            run.final_model_flags(self.plain()),
            ["--stiffness", "15938688.5", "--dissipation", "0.0"],
        )

    def test_named_effect_cannot_be_given_to_compare(self):
        m = self.plain()
        m["effects"]["sensor_blur"] = {"sigma_cells": 1.9}
        self.assertIsNone(run.final_model_flags(m))
        m = self.plain()
        m["regional_stiffness"] = True
        self.assertIsNone(run.final_model_flags(m))
        m = self.plain()
        m["law"]["kind"] = "neptune"
        self.assertIsNone(run.final_model_flags(m))

    def test_a_personal_relief_cannot_be_given_to_compare(self):
        m = self.plain()
        m["relief"] = {"origin_m": [0.0, -0.05], "pitch_m": 0.005, "cols": 2, "rows": 1, "heights_m": [0.0, 0.001]}
        self.assertIsNone(run.final_model_flags(m))


class ReliefCell(unittest.TestCase):
    def test_no_relief(self):
        self.assertEqual(run.relief_cell(None), "none")
        self.assertEqual(run.relief_cell({"heights_m": []}), "none")

    def test_raster_and_largest_height(self):
        relief = {"cols": 3, "rows": 2, "heights_m": [0.0, -0.0025, 0.001, 0.0, 0.0, 0.0]}
        self.assertEqual(run.relief_cell(relief), "3 x 2 nodes, max 2.5 mm")


if __name__ == "__main__":
    unittest.main()
