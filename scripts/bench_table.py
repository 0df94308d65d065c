#!/usr/bin/env python3
"""Turns articover_bench's Google Benchmark JSON into the paper's Table II layout (markdown).

Rows = stage/backend, columns = map type x grid size, cells = mean +- sd in ms (from the
_mean/_stddev aggregates of --benchmark_repetitions=N; a single run shows its time alone), with
the pass count of iterative backends in brackets. Standard library only.

  articover_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \\
      --articover_out=results/bench
  scripts/bench_table.py results/bench/bench.json > table.md
"""
import argparse
import json
import sys
from collections import OrderedDict

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def parse_name(run_name):
    # "sssp/gles-bf-flags/rooms/256/iterations:3/manual_time" -> ("sssp", "gles-bf-flags", "rooms", 256)
    parts = run_name.split("/")
    if len(parts) < 4:
        return None
    try:
        size = int(parts[3])
    except ValueError:
        return None
    return parts[0], parts[1], parts[2], size


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json_file")
    ap.add_argument("--no-passes", action="store_true", help="leave out the [passes] notes")
    args = ap.parse_args()
    with open(args.json_file) as f:
        data = json.load(f)

    # (stage, backend) -> (map, size) -> {"mean": ms, "sd": ms, "passes": n, "error": str}
    rows = OrderedDict()
    columns = set()
    for b in data.get("benchmarks", []):
        key = parse_name(b.get("run_name", b.get("name", "")))
        if key is None:
            continue
        stage, backend, map_name, size = key
        cell = rows.setdefault((stage, backend), {}).setdefault((map_name, size), {})
        columns.add((map_name, size))
        if b.get("error_occurred"):
            cell["error"] = b.get("error_message", "error")
            continue
        ms = b.get("real_time", 0.0) * TO_MS.get(b.get("time_unit", "ns"), 1e-6)
        agg = b.get("aggregate_name")
        if b.get("run_type") == "aggregate":
            if agg == "mean":
                cell["mean"] = ms
                if "passes" in b:
                    cell["passes"] = b["passes"]
                if "fixpoint_pass" in b:
                    cell["fixpoint"] = b["fixpoint_pass"]
            elif agg == "stddev":
                cell["sd"] = ms
        else:  # plain iterations (no repetitions): average them
            cell.setdefault("runs", []).append(ms)
            if "passes" in b:
                cell["passes"] = b["passes"]
            if "fixpoint_pass" in b:
                cell["fixpoint"] = b["fixpoint_pass"]

    maps = sorted({m for m, _ in columns}, key=lambda m: (m != "clutter", m))
    sizes = sorted({s for _, s in columns})
    cols = [(m, s) for m in maps for s in sizes if (m, s) in columns]

    def fmt(cell):
        if not cell:
            return "–"
        if "error" in cell:
            return "n/a"
        if "mean" in cell:
            mean, sd = cell["mean"], cell.get("sd")
        elif cell.get("runs"):
            r = cell["runs"]
            mean = sum(r) / len(r)
            sd = (sum((x - mean) ** 2 for x in r) / (len(r) - 1)) ** 0.5 if len(r) > 1 else None
        else:
            return "–"
        digits = 3 if mean < 10 else (1 if mean < 1000 else 0)
        s = f"{mean:.{digits}f}"
        if sd is not None:
            s += f" ± {sd:.{digits}f}"
        if not args.no_passes and cell.get("passes"):
            p = int(round(cell["passes"]))
            s += f" [{p}]"
        return s

    ctx = data.get("context", {})
    out = sys.stdout
    out.write(f"Renderer: {ctx.get('gl_renderer', '?')} ({ctx.get('gl_version', '?')}); "
              f"host: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz; "
              f"load average at start: {', '.join(f'{x:.1f}' for x in ctx.get('load_avg', []))}; "
              f"{ctx.get('date', '')}\n\n")
    out.write("| stage | backend | " + " | ".join(f"{m} {s}²" for m, s in cols) + " |\n")
    out.write("|---|---|" + "---|" * len(cols) + "\n")
    stage_names = {"costmap": "Alg. 1 distance transform", "sssp": "Alg. 2/3 shortest paths"}
    for (stage, backend), cells in rows.items():
        out.write(f"| {stage_names.get(stage, stage)} | {backend} | " +
                  " | ".join(fmt(cells.get(c)) for c in cols) + " |\n")
    out.write("\nTimes in ms, mean ± sd over repetitions; [n] = passes (JFA shader passes, "
              "Bellman-Ford passes incl. the trailing readback-delay passes); – = not run, "
              "n/a = backend unavailable here.\n")


if __name__ == "__main__":
    main()
