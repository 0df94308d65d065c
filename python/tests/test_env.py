"""articover.Env: the API surface, dtypes and shapes, error mapping, the files of a run."""
import json
import os
import unittest

import numpy as np

import articover
from common import CUPBOARD, OBS, fresh_dir

DOOR = "sliding_door"
# A view into the open cupboard from in front of it (the greedy planner's first viewpoint).
INSIDE = (0.375, -1.225, 1.2, 1.745, 0.524)


class EnvApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = fresh_dir("env_api")
        cls.env = articover.Env(CUPBOARD, seed=1, out_dir=cls.out, obs_size=OBS)
        cls.obs0 = cls.env.reset()

    @classmethod
    def tearDownClass(cls):
        cls.env.close()

    def test_reset_observation_has_the_documented_keys(self):
        o = self.obs0
        for k in ("step", "coverage", "coverage_of_coverable", "articulation", "objects", "base",
                  "camera_height_m", "sim_time_s", "observed_texels", "total_texels",
                  "coverable_texels"):
            self.assertIn(k, o)
        self.assertEqual(o["step"], 0)
        self.assertEqual(o["objects"], [DOOR])
        self.assertEqual(o["articulation"], {DOOR: 0.0})
        self.assertEqual(len(o["base"]), 3)
        self.assertEqual(o["total_texels"], 5250)
        self.assertIsNotNone(o["coverage_of_coverable"])  # the bound exists for the cupboard

    def test_grid_describes_the_arrays(self):
        g = self.env.grid
        self.assertGreater(g.width, 0)
        self.assertGreater(g.height, 0)
        self.assertAlmostEqual(g.resolution_m, 0.05)
        x0, y0 = g.origin_m
        self.assertEqual(g.cell_center(0, 0), (x0 + 0.5 * g.resolution_m, y0 + 0.5 * g.resolution_m))
        self.assertEqual(g.cell_of(*g.cell_center(3, 5)), (3, 5))
        with self.assertRaises(IndexError):
            g.cell_center(g.width, 0)

    def test_maps_are_owned_arrays_of_the_documented_types(self):
        g = self.env.grid
        cm = self.env.costmap()
        pc = self.env.path_cost()
        um = self.env.utility_map({DOOR: 1.0})
        for a, dtype in ((cm, np.uint8), (pc, np.float32), (um, np.float32)):
            self.assertEqual(a.dtype, dtype)
            self.assertEqual(a.shape, (g.height, g.width))
            self.assertTrue(a.flags.owndata)
        self.assertTrue(np.isinf(pc).any() and np.isfinite(pc).any())
        self.assertTrue((um == -np.inf).any() and np.isfinite(um).any())
        ix, iy = g.cell_of(*self.obs0["base"][:2])
        self.assertEqual(pc[iy, ix], 0.0)  # the robot's own cell
        cm[:] = 0  # writing into a result changes nothing in the next one
        self.assertFalse((self.env.costmap() == 0).all())

    def test_info_gain_is_batched_and_sees_inside_only_when_open(self):
        closed = self.env.info_gain([INSIDE, INSIDE])
        opened = self.env.info_gain([INSIDE], articulation={DOOR: 1.0})
        self.assertEqual(closed.dtype, np.int64)
        self.assertEqual(closed.shape, (2,))
        self.assertEqual(closed[0], closed[1])
        self.assertGreater(opened[0], 10 * max(1, closed[0]))

    def test_bad_input_raises_value_error_with_articovers_message(self):
        with self.assertRaisesRegex(ValueError, "no articulated object of that name"):
            self.env.info_gain([INSIDE], articulation={"nope": 1.0})
        with self.assertRaisesRegex(ValueError, r"not in \[0, 1\]"):
            self.env.costmap({DOOR: 2.0})
        with self.assertRaisesRegex(ValueError, "off the navigation grid"):
            self.env.step({"viewpoint": (100.0, 0.0, 1.2, 0.0, 0.0)})
        with self.assertRaisesRegex(ValueError, "outside the mast's range"):
            self.env.step({"viewpoint": (INSIDE[0], INSIDE[1], 3.0, INSIDE[3], INSIDE[4])})
        with self.assertRaisesRegex(ValueError, r"\(x, y, z, yaw, pitch\)"):
            self.env.step({"viewpoint": (0.0, 0.0)})
        with self.assertRaisesRegex(ValueError, "unknown key"):
            self.env.step({"viewpoint": INSIDE, "speed": 3})
        with self.assertRaisesRegex(ValueError, "known: utility"):
            articover.Env(CUPBOARD, stop="whenever")
        with self.assertRaisesRegex(ValueError, "nope.yaml"):
            articover.Env("nope.yaml")
        # A bare URDF of a box marks no ROI and has no joint to reveal one with.
        box = os.path.join(fresh_dir("env_no_roi"), "box.urdf")
        with open(box, "w", encoding="utf-8") as f:
            f.write('<?xml version="1.0"?>\n<robot name="box"><link name="box"><visual>'
                    '<geometry><box size="0.6 0.6 0.8"/></geometry></visual></link></robot>\n')
        with self.assertRaisesRegex(ValueError, "no ROI texel"):
            articover.Env(box)
        with self.assertRaisesRegex(ValueError, "no_such_key"):
            articover.Env(CUPBOARD, params={"no_such_key": 1})


class EnvRun(unittest.TestCase):
    def test_steps_observe_and_the_logs_are_those_of_articover_run(self):
        out = fresh_dir("env_run")
        with articover.Env(CUPBOARD, seed=1, out_dir=out, obs_size=OBS, planner="mine") as env:
            env.reset()
            res = env.step({"articulation": {DOOR: 1.0}, "viewpoint": INSIDE})
            self.assertEqual(res["step"], 1)
            self.assertGreater(res["ig_achieved"], 4000)
            self.assertGreater(res["ig_confirmed"], 4000)
            self.assertGreater(res["achieved"]["articulation"][DOOR], 0.95)
            self.assertEqual(res["moves"][0]["object"], DOOR)
            self.assertGreater(res["cost"]["articulation"], 0.0)
            self.assertAlmostEqual(res["cost"]["total"], sum(
                res["cost"][k] for k in ("travel", "articulation", "inflation")))
            # What the simulation executed, priced by Eq. 1: the first step's is the sum so far.
            self.assertGreater(res["cost_spent"], 0.0)
            self.assertEqual(res["cumulative_spent_cost"], res["cost_spent"])
            spent = res["cost_spent"]
            self.assertFalse(res["done"])
            obs = env.observe()
            self.assertEqual(obs["step"], 1)
            self.assertAlmostEqual(obs["coverage"], res["coverage"])
            self.assertAlmostEqual(obs["articulation"][DOOR], res["achieved"]["articulation"][DOOR])
            # A proposal of a built-in planner is an action like any other.
            a = env.plan("static")
            self.assertTrue(a is None or set(a) >= {"articulation", "viewpoint"})
        m = json.load(open(os.path.join(out, "manifest.json")))
        self.assertEqual(m["status"], "finished")
        self.assertEqual(m["planner"]["name"], "mine")
        self.assertEqual(m["steps_completed"], 2)
        rows = open(os.path.join(out, "steps.csv")).read().splitlines()
        self.assertEqual(len(rows), 3)
        # The step's spent cost is the log's, recomputed from its drive and achieved opening.
        world = m["world"]["effective"]
        line = json.loads(open(os.path.join(out, "steps.jsonl")).read().splitlines()[1])
        self.assertEqual(line["step"], 1)
        ex = line["execution"]
        self.assertEqual(ex["cost_spent"], spent)
        driven = ex["path_driven_m"] + sum(mv["approach_driven_m"] for mv in ex["moves"])
        art = 0.0
        for mv in ex["moves"]:
            c = world["objects"][mv["object"]]["cost"]
            dp = abs(mv["p_achieved"] - mv["p_before"])
            art += c["fixed"] + c["per_unit"] * dp if dp > 1e-9 else 0.0
        self.assertAlmostEqual(spent, world["costs"]["travel_cost_per_m"] * driven + art, places=9)
        self.assertTrue(os.path.exists(os.path.join(out, "FINISHED")))
        with self.assertRaisesRegex(ValueError, "closed"):
            env.step({"viewpoint": INSIDE})

    def test_the_rules_end_the_run(self):
        with articover.Env(CUPBOARD, obs_size=OBS, max_steps=1, bound=False) as env:
            obs = env.reset()
            self.assertIsNone(obs["coverage_of_coverable"])
            res = env.step({"viewpoint": INSIDE})
            self.assertTrue(res["done"])
            self.assertEqual(res["stop_reason"], "max steps")


if __name__ == "__main__":
    unittest.main()
