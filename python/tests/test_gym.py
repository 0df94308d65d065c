"""articover.gym.CoverageEnv: the Gymnasium-style contract over Env."""
import unittest

from articover.gym import CoverageEnv
from common import CUPBOARD, OBS

INSIDE = (0.375, -1.225, 1.2, 1.745, 0.524)


class GymWrapper(unittest.TestCase):
    def test_reward_is_new_coverable_fraction_minus_weighted_cost(self):
        env = CoverageEnv(CUPBOARD, cost_weight=0.1, obs_size=OBS, max_steps=2)
        obs, info = env.reset(seed=1)
        self.assertEqual(info["objects"], ["sliding_door"])
        coverable = obs["coverable_texels"]
        o, r, terminated, truncated, info = env.step(
            {"articulation": {"sliding_door": 1.0}, "viewpoint": INSIDE})
        expect = o["ig_achieved"] / coverable - 0.1 * info["cost"]["total"]
        self.assertAlmostEqual(r, expect)
        self.assertGreater(r, 0.5)
        self.assertFalse(terminated or truncated)
        o, r, terminated, truncated, info = env.step({"viewpoint": INSIDE})
        self.assertTrue(truncated)  # max_steps
        self.assertFalse(terminated)
        self.assertEqual(info["stop_reason"], "max steps")
        # reset starts the same run again: the door is closed, nothing is observed
        obs, _ = env.reset(seed=1)
        self.assertEqual(obs["step"], 0)
        self.assertEqual(obs["articulation"]["sliding_door"], 0.0)
        env.close()


if __name__ == "__main__":
    unittest.main()
