"""What Env computes equals what the CLI computes: the .npy maps of `articover costmap` and
`articover utility`, and the logs of `articover run` when Env executes the same planner's
proposals."""
import os
import unittest

import numpy as np

import articover
from common import CUPBOARD, OBS, cli, fresh_dir, read


class SameAsTheCli(unittest.TestCase):
    def test_costmap_and_path_cost_equal_articover_costmap(self):
        out = fresh_dir("eq_costmap")
        with articover.Env(CUPBOARD, bound=False) as env:
            obs = env.reset()
            x, y, _ = obs["base"]
            cli("costmap", CUPBOARD, "--from", "%r,%r" % (x, y), "--snap-start", "--out", out)
            np.testing.assert_array_equal(env.path_cost(), np.load(os.path.join(out, "path_cost.npy")))
            nav2 = env.costmap()
            cost = np.where(nav2 <= 252, np.minimum(nav2 / 252.0, 1.0), np.inf).astype(np.float32)
            np.testing.assert_array_equal(cost, np.load(os.path.join(out, "cost.npy")))

    def test_utility_map_equals_articover_utility_on_the_reachable_cells(self):
        out = fresh_dir("eq_utility")
        cli("utility", CUPBOARD, "--object", "sliding_door", "--panorama-width", "256", "--out", out)
        ref = np.load(os.path.join(out, "utility_estimated.npy"))
        with articover.Env(CUPBOARD, bound=False) as env:
            env.reset()
            um = env.utility_map({"sliding_door": 1.0})
        reachable = np.isfinite(um)
        self.assertGreater(reachable.sum(), 1000)
        np.testing.assert_array_equal(um[reachable], ref[reachable])

    def test_a_python_driven_run_logs_what_articover_run_logs(self):
        d = fresh_dir("eq_run")
        cli_out, py_out = os.path.join(d, "cli"), os.path.join(d, "py")
        cli("run", CUPBOARD, "--planner", "greedy-panorama", "--seed", "1", "--obs-width",
            str(OBS[0]), "--obs-height", str(OBS[1]), "--quiet", "--out", cli_out)
        with articover.Env(CUPBOARD, seed=1, out_dir=py_out, obs_size=OBS, stop="utility") as env:
            env.reset()
            steps = 0
            while not env.stop_reason():
                action = env.plan("greedy-panorama")
                if action is None:
                    break
                env.step(action)
                steps += 1
        self.assertGreaterEqual(steps, 1)
        self.assertEqual(read(os.path.join(py_out, "steps.csv")),
                         read(os.path.join(cli_out, "steps.csv")))
        import json
        a = json.load(open(os.path.join(cli_out, "manifest.json")))
        b = json.load(open(os.path.join(py_out, "manifest.json")))
        self.assertEqual(b["stop_reason"], a["stop_reason"])  # the planner's, passed on by close
        self.assertEqual(b["final"], a["final"])


if __name__ == "__main__":
    unittest.main()
