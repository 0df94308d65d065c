"""A Gymnasium-style interface over articover.Env, without depending on a Gym package.

    env = CoverageEnv("worlds/cupboard/cupboard.yaml", out_dir="results/rl")
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(action)

The action is the Env action dict ({"articulation": {...}, "viewpoint": (x, y, z, yaw,
pitch)}). The reward of a step is the new coverable texels it observed, as a fraction of the
coverable texels (of all ROI texels when the bound is unknown), minus `cost_weight` times the
step's Eq. 1 cost: the objective of the paper's utility in a scale that does not depend on the
world's texel count. `terminated`: the run's rules end it (coverage or budget reached, no
progress). `truncated`: max_steps reached. An action articover refuses (unknown object,
unreachable viewpoint) raises ValueError before anything moves.
"""


class CoverageEnv:
    metadata = {"render_modes": []}

    def __init__(self, world, cost_weight=0.0, out_dir=None, **env_kwargs):
        self.world = world
        self.cost_weight = float(cost_weight)
        self.out_dir = out_dir
        self.env_kwargs = dict(env_kwargs)
        self.env = None
        self._coverable = None

    def reset(self, seed=None, options=None):
        """Starts a new run (a new Env when the seed changes); returns (obs, info)."""
        seed = 1 if seed is None else int(seed)
        if self.env is None or self.env_kwargs.get("seed") != seed:
            if self.env is not None:
                self.env.close()
            self.env_kwargs["seed"] = seed
            from . import Env

            self.env = Env(self.world, out_dir=self.out_dir, **self.env_kwargs)
        obs = self.env.reset()
        self._coverable = obs["coverable_texels"] or obs["total_texels"] or 1
        return obs, {"objects": list(obs["objects"])}

    def step(self, action):
        res = self.env.step(action)
        gained = res["ig_achieved"]
        reward = gained / self._coverable - self.cost_weight * res["cost"]["total"]
        reason = res["stop_reason"]
        truncated = reason == "max steps" or reason == "wall-time limit"
        terminated = bool(reason) and not truncated
        info = {k: res[k] for k in ("cost", "events", "blocked", "moves", "ig_confirmed")}
        info["stop_reason"] = reason
        obs = {k: v for k, v in res.items() if k not in info}
        return obs, reward, terminated, truncated, info

    def close(self):
        if self.env is not None:
            self.env.close()
