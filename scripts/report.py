#!/usr/bin/python3
"""Plots and the self-contained HTML report of `articover report` (docs/experiments.md).

Usage: report.py REPORT_DATA.json OUT_DIR
Called by `articover report` with /usr/bin/python3 (Debian's python3-matplotlib, python3-numpy);
reads report_data.json (written by experiments/src/report/report.cpp: groups with mean/sd, per-run
curves, heuristic-quality jobs) and writes into OUT_DIR:
  coverage_<world>.png/.svg    coverage vs step, vs cumulative cost, vs simulated time,
                               mean +- sd band per (planner, parameters) across seeds
  ablation_<param>.png/.svg    final coverage and cost vs a numeric swept parameter
  heuristic_scatter.png/.svg   estimated (Alg. 6) vs exhaustive (Alg. 4) utility per cell
  report.html                  tables, every plot (base64 data URIs), a snapshot strip
Exit code 3 when matplotlib or numpy is missing.
"""
import base64
import html
import json
import math
import os
import re
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # headless
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import numpy as np
except ImportError as e:  # pragma: no cover - environment
    print("report.py: %s (apt install python3-matplotlib python3-numpy)" % e, file=sys.stderr)
    sys.exit(3)

# Deterministic SVG output (no random ids, no date).
matplotlib.rcParams["svg.hashsalt"] = "articover"
matplotlib.rcParams["svg.fonttype"] = "none"


def safe(name):
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", name)


def save(fig, out_dir, stem, written):
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "%s.%s" % (stem, ext))
        fig.savefig(path, dpi=110, metadata={"Date": None} if ext == "svg" else None)
        written.append(path)
    plt.close(fig)


def step_values(xs, ys, grid):
    """The step function y(x) (y_i holds from x_i on) at every grid point; final value after."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    idx = np.searchsorted(xs, grid, side="right") - 1
    out = np.where(idx >= 0, ys[np.clip(idx, 0, len(ys) - 1)], ys[0] if len(ys) else 0.0)
    return out


def group_label(run):
    p = run["params_text"]
    return run["planner"] if p == "default" else "%s (%s)" % (run["planner"], p)


def coverage_plots(data, out_dir, written):
    runs = data["runs"]
    figures = []
    worlds = sorted({r["world"] for r in runs})
    for world in worlds:
        wr = [r for r in runs if r["world"] == world]
        groups = {}
        for r in wr:
            groups.setdefault(r["group"], []).append(r)
        identical = {g["folders"][0] for g in data["groups"] if g.get("identical")}
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
        axis_defs = [("step", "step (0 = initial view)"),
                     ("cost", "cumulative cost (Eq. 1, utility units)"),
                     ("sim_time", "simulated time [s]")]
        for ax, (key, xlabel) in zip(axes, axis_defs):
            xmax = max((max(r[key]) for r in wr if r[key]), default=1.0)
            if key == "step":
                grid = np.arange(0, int(xmax) + 1, dtype=float)
            else:
                grid = np.linspace(0.0, xmax if xmax > 0 else 1.0, 300)
            for i, (g, members) in enumerate(sorted(groups.items())):
                ys = np.array([step_values(r[key], r["coverage"], grid) for r in members])
                mean = ys.mean(axis=0)
                sd = ys.std(axis=0, ddof=1) if len(members) > 1 else np.zeros_like(mean)
                color = "C%d" % (i % 10)
                label = "%s, n=%d%s" % (group_label(members[0]), len(members),
                                        ", identical" if members[0]["folder"] in identical else "")
                if key == "step":
                    ax.plot(grid, mean, marker="o", color=color, label=label)
                else:
                    ax.step(grid, mean, where="post", color=color, label=label)
                ax.fill_between(grid, np.clip(mean - sd, 0, 1), np.clip(mean + sd, 0, 1),
                                color=color, alpha=0.18, step=None if key == "step" else "post")
                # Coverage of the coverable texels, dashed, where every run of the group has it.
                if all(r.get("coverage_of_coverable") for r in members):
                    cc = np.array([step_values(r[key], r["coverage_of_coverable"], grid)
                                   for r in members]).mean(axis=0)
                    ax.plot(grid, cc, linestyle="--", color=color,
                            label=label + ": of coverable",
                            drawstyle="default" if key == "step" else "steps-post")
            ax.set_xlabel(xlabel)
            if key == "step":
                ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
            ax.set_ylabel("coverage (fraction of ROI texels; dashed: of coverable)")
            ax.set_ylim(0.0, 1.02)
            ax.grid(True, alpha=0.3)
        axes[0].legend(loc="lower right", fontsize=7)
        fig.suptitle("%s: coverage, mean ± sd across seeds" % world)
        fig.tight_layout()
        stem = "coverage_%s" % safe(world)
        save(fig, out_dir, stem, written)
        figures.append((stem, "Coverage on %s" % world))
    return figures


def is_number(text):
    try:
        return math.isfinite(float(text))
    except (TypeError, ValueError):
        return False


def ablation_plots(data, out_dir, written):
    figures = []
    runs = data["runs"]
    groups = data["groups"]
    for key in data["varying"]:
        values = [r["params"].get(key) for r in runs]
        if not values or not all(is_number(v) for v in values):
            continue
        # One curve per (world, planner, the other varying parameters).
        curves = {}
        for g in groups:
            members = [r for r in runs if r["folder"] in g["folders"]]
            if not members:
                continue
            r0 = members[0]
            others = " ".join("%s=%s" % (k, r0["params"].get(k, "-"))
                              for k in data["varying"] if k != key)
            name = "%s / %s%s" % (g["world"], g["planner"], (" (%s)" % others) if others else "")
            curves.setdefault(name, []).append((float(r0["params"][key]), g))
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
        for i, (name, pts) in enumerate(sorted(curves.items())):
            pts.sort(key=lambda p: p[0])
            x = [p[0] for p in pts]
            color = "C%d" % (i % 10)

            def ms(g, m):
                v = g[m]
                return (v["mean"] if v["mean"] is not None else float("nan"),
                        v["sd"] if v["sd"] is not None else 0.0)

            cov = [ms(p[1], "final_coverage") for p in pts]
            cost = [ms(p[1], "total_cost") for p in pts]
            art = [ms(p[1], "articulation_cost") for p in pts]
            a.errorbar(x, [c[0] for c in cov], yerr=[c[1] for c in cov], marker="o", capsize=3,
                       color=color, label=name)
            b.errorbar(x, [c[0] for c in cost], yerr=[c[1] for c in cost], marker="o", capsize=3,
                       color=color, label=name + ": total")
            b.plot(x, [c[0] for c in art], marker="x", linestyle="--", color=color,
                   label=name + ": articulation")
        a.set_ylabel("final coverage")
        a.set_ylim(0.0, 1.02)
        b.set_ylabel("cumulative cost (utility units)")
        for ax in (a, b):
            ax.set_xlabel(key)
            ax.grid(True, alpha=0.3)
        a.legend(fontsize=7)
        b.legend(fontsize=6)
        fig.suptitle("ablation: %s (mean ± sd across seeds)" % key)
        fig.tight_layout()
        stem = "ablation_%s" % safe(key)
        save(fig, out_dir, stem, written)
        figures.append((stem, "Ablation over %s" % key))
    return figures


def heuristic_plot(data, out_dir, written):
    jobs = data["utility"]
    if not jobs:
        return []
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    worlds = sorted({j["world"] for j in jobs})
    sp, pe = [], []
    for j in jobs:
        c = j["comparison"]
        if isinstance(c.get("spearman"), (int, float)):
            sp.append(c["spearman"])
        if isinstance(c.get("pearson"), (int, float)):
            pe.append(c["pearson"])
        try:
            est = np.load(os.path.join(j["folder"], "utility_estimated.npy"))
            tru = np.load(os.path.join(j["folder"], "utility_exhaustive.npy"))
        except (OSError, ValueError):
            continue
        m = np.isfinite(est) & np.isfinite(tru)
        color = "C%d" % (worlds.index(j["world"]) % 10)
        ax.scatter(tru[m], est[m], s=4, alpha=0.35, color=color)
    for i, w in enumerate(worlds):
        ax.scatter([], [], s=12, color="C%d" % (i % 10), label=w)
    lims = ax.get_xlim()
    ax.plot(lims, lims, color="grey", linewidth=0.8, linestyle=":")
    ax.set_xlabel("exhaustive utility (Alg. 4, ground truth)")
    ax.set_ylabel("estimated utility (Alg. 6)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, markerscale=2)
    title = "estimated vs exhaustive, %d objects" % len(jobs)
    if sp:
        title += "\nSpearman %.3f ± %.3f, Pearson %.3f ± %.3f (per object)" % (
            np.mean(sp), np.std(sp, ddof=1) if len(sp) > 1 else 0.0,
            np.mean(pe) if pe else float("nan"),
            np.std(pe, ddof=1) if len(pe) > 1 else 0.0)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    save(fig, out_dir, "heuristic_scatter", written)
    return [("heuristic_scatter", "Heuristic quality")]


def data_uri(path):
    with open(path, "rb") as f:
        return "data:image/png;base64," + base64.b64encode(f.read()).decode("ascii")


def html_table(header, rows):
    out = ["<table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(h) for h in header)]
    for r in rows:
        out.append("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(str(c)) for c in r))
    out.append("</table>")
    return "\n".join(out)


def write_html(data, out_dir, figures):
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>articover report</title>",
             "<style>body{font-family:sans-serif;margin:2em;max-width:1500px}"
             "table{border-collapse:collapse;font-size:13px}"
             "td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}"
             "th{background:#eee}td:nth-child(-n+3){text-align:left}"
             "img.plot{max-width:100%;border:1px solid #ddd;margin:6px 0}"
             ".strip img{height:150px;margin:2px;border:1px solid #ccc}</style></head><body>",
             "<h1>articover report</h1>"]
    parts.append("<p>%d finished runs in %d groups (mean ± sd across seeds)%s.</p>" % (
        len(data["runs"]), len(data["groups"]),
        (", %d heuristic-quality jobs" % len(data["utility"])) if data["utility"] else ""))
    same = [g for g in data["groups"] if g.get("identical")]
    if same:
        parts.append("<p>Identical across seeds (byte-identical steps.csv, no sd shown): %s</p>"
                     % html.escape("; ".join(
                         "%s / %s%s, %d seeds" % (g["world"], g["planner"],
                                                 "" if g["params"] == "default"
                                                 else " (%s)" % g["params"], g["runs"])
                         for g in same)))
    if data["common"]:
        parts.append("<p>Parameters common to all runs: %s</p>" % html.escape(
            ", ".join("%s=%s" % kv for kv in sorted(data["common"].items()))))
    if data["table"]:
        parts.append("<h2>Summary</h2>")
        parts.append(html_table(data["table_header"], data["table"]))
    if data.get("reach_table"):
        parts.append("<h2>Cost and simulated time to the coverable texels</h2>")
        parts.append("<p>%s</p>" % html.escape(data.get("reach_note", "")))
        parts.append(html_table(data["reach_table_header"], data["reach_table"]))
    if data["utility_table"]:
        parts.append("<h2>Heuristic quality</h2>")
        parts.append(html_table(["world", "object", "cells", "Spearman", "Pearson",
                                 "IG Spearman", "top-10 overlap", "regret (rel.)"],
                                data["utility_table"]))
    for stem, title in figures:
        parts.append("<h2>%s</h2>" % html.escape(title))
        parts.append("<img class='plot' alt='%s' src='%s'>" % (
            html.escape(stem), data_uri(os.path.join(out_dir, stem + ".png"))))
    snap = data.get("snapshots") or {}
    if snap.get("files"):
        parts.append("<h2>Snapshots of %s</h2><div class='strip'>" % html.escape(snap["folder"]))
        for f in snap["files"]:
            if os.path.exists(f):
                parts.append("<img title='%s' src='%s'>" % (html.escape(os.path.basename(f)),
                                                             data_uri(f)))
        parts.append("</div>")
    md = data["summary_md"]
    notes = md[md.find("Definitions"):] if "Definitions" in md else ""
    parts.append("<h2>Definitions and notes</h2><pre style='white-space:pre-wrap'>%s</pre>"
                 % html.escape(notes))
    parts.append("</body></html>\n")
    path = os.path.join(out_dir, "report.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts))
    return path


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1], encoding="utf-8") as f:
        data = json.load(f)
    out_dir = sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    written = []
    figures = []
    if data["runs"]:
        figures += coverage_plots(data, out_dir, written)
        figures += ablation_plots(data, out_dir, written)
    figures += heuristic_plot(data, out_dir, written)
    written.append(write_html(data, out_dir, figures))
    print("report.py: wrote %d files in %s" % (len(written), out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
