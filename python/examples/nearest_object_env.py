#!/usr/bin/env python3
"""The nearest-object planner driven through the Python API instead of `exec:`.

    PYTHONPATH=build/python python3 python/examples/nearest_object_env.py \
        worlds/cupboard/cupboard.yaml results/nearest_env

Writes steps.csv, steps.jsonl and manifest.json as `articover run` does, so
`articover report results/nearest_env` works on it.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import articover  # noqa: E402
from nearest_object_planner import NearestObject  # noqa: E402


def main(world, out_dir, seed=1, max_steps=10):
    planner = NearestObject()
    with articover.Env(world, seed=seed, out_dir=out_dir, planner=planner.name,
                       max_steps=max_steps) as env:
        obs = env.reset()
        planner.start(env)
        while not env.stop_reason():
            action = planner.plan(env, obs)
            if action is None:
                env.close("the planner stopped")
                break
            res = env.step(action)
            print("step %d: +%d texels, coverage %.3f" % (res["step"], res["ig_achieved"],
                                                          res["coverage"]))
            obs = env.observe()
        final = env.observe()
    print("coverage %.3f (%s of coverable)" % (final["coverage"], final["coverage_of_coverable"]))
    return final


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: nearest_object_env.py WORLD OUT_DIR [SEED]")
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 1)
