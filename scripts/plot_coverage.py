#!/usr/bin/python3
"""Coverage over steps and over simulated time from one or more `articover run` directories.

Usage: plot_coverage.py RUN_DIR [RUN_DIR ...] [--out coverage.png]
Reads RUN_DIR/steps.csv (columns in docs/closed_loop.md) and RUN_DIR/manifest.json (labels).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402


def load(run_dir):
    with open(os.path.join(run_dir, "steps.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    label = os.path.basename(os.path.normpath(run_dir))
    try:
        with open(os.path.join(run_dir, "manifest.json")) as f:
            m = json.load(f)
        label = "%s / %s (seed %s, %s)" % (m["world"]["name"], m["planner"]["name"], m["seed"],
                                           m["status"])
    except (OSError, ValueError, KeyError):
        pass
    steps = [int(r["step"]) for r in rows]
    cov = [float(r["coverage"]) for r in rows]
    sim_t = [float(r["sim_time_s"]) for r in rows]
    return label, steps, cov, sim_t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="coverage.png")
    args = ap.parse_args()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for run in args.runs:
        label, steps, cov, sim_t = load(run)
        if not steps:
            print("plot_coverage: %s has no rows" % run, file=sys.stderr)
            continue
        a.plot(steps, cov, marker="o", label=label)
        b.plot(sim_t, cov, marker="o", drawstyle="steps-post", label=label)
    a.set_xlabel("step (0 = initial view)")
    b.set_xlabel("simulated time [s]")
    for ax in (a, b):
        ax.set_ylabel("coverage (fraction of ROI texels)")
        ax.set_ylim(0.0, 1.02)
        ax.grid(True, alpha=0.3)
    a.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print("plot_coverage: wrote %s" % args.out)


if __name__ == "__main__":
    main()
