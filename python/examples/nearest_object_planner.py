#!/usr/bin/env python3
"""An external planner in about 100 lines: open the nearest unopened object, then look.

Each step it asks articover for the Alg. 6 utility map of every unopened object opened,
takes the object whose best cell is nearest by path cost, scores a few camera poses at the
best cells of that map with Alg. 4 (info_gain) and answers the best one. When everything is
open it looks with the best scored pose in the current configuration, and stops when no pose
gains anything. The same class runs three ways (docs/python.md):

    articover run WORLD --planner "exec:python3 python/examples/nearest_object_planner.py"
    articover run WORLD --planner python:nearest_object_planner:NearestObject   (from here)
    python3 python/examples/nearest_object_env.py WORLD                         (articover.Env)
"""
import math
import os
import sys

import numpy as np

OPEN = 1.0            # the opening asked for
TOP_CELLS = 6         # best utility cells whose poses are scored
YAWS = 12             # camera yaws per cell
PITCHES = (0.2, 0.5, 0.8)  # radians, positive looks down


class NearestObject:
    name = "nearest-object"

    def __init__(self):
        self.tried = set()  # objects asked to open once (physics may stop them short)

    def start(self, env):
        self.tried = set()

    def plan(self, env, obs):
        closed = [o for o in obs["articulation"]
                  if o not in self.tried and obs["articulation"][o] < OPEN - 0.05]
        best = None
        for obj in closed:
            cand = self.best_view(env, obs, {obj: OPEN})
            if cand is not None and (best is None or cand["path"] < best["path"]):
                best = dict(cand, obj=obj)
        if best is not None:
            self.tried.add(best["obj"])
            return {"articulation": {best["obj"]: OPEN}, "viewpoint": best["pose"]}
        look = self.best_view(env, obs, {})
        return None if look is None else {"articulation": {}, "viewpoint": look["pose"]}

    def best_view(self, env, obs, articulation):
        """The best Alg. 4-scored pose among the best cells of the utility map of the
        configuration, with the path cost of its cell; None when nothing is gained."""
        utility = np.asarray(env.utility_map(articulation))
        path = np.asarray(env.path_cost(articulation))
        finite = np.isfinite(utility) & np.isfinite(path)
        if not finite.any():
            return None
        order = np.argsort(np.where(finite, -utility, np.inf), axis=None)[:TOP_CELLS]
        z = obs["camera_height_m"]
        poses, cells = [], []
        for flat in order:
            iy, ix = divmod(int(flat), env.grid.width)
            if not finite[iy, ix]:
                continue
            x, y = env.grid.cell_center(ix, iy)
            for k in range(YAWS):
                for pitch in PITCHES:
                    poses.append((x, y, z, 2.0 * math.pi * k / YAWS, pitch))
                    cells.append((iy, ix))
        if not poses:
            return None
        gains = list(env.info_gain(poses, articulation))
        i = max(range(len(poses)), key=lambda j: gains[j])
        if gains[i] <= 0:
            return None
        return {"pose": poses[i], "gain": int(gains[i]), "path": float(path[cells[i]])}


if __name__ == "__main__":
    # Run as an `exec:` planner: the protocol client of the package on PYTHONPATH, else of
    # this source checkout (python/articover needs no compiled part for the protocol).
    sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    from articover import protocol

    protocol.serve(NearestObject())
