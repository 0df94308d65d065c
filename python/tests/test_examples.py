"""The examples of docs/python.md cover the shipped cupboard, three ways: through the Python
API, as an `exec:` planner and as a `python:` planner; and a sweep runs the external planner
beside a built-in one and reports both."""
import json
import os
import sys
import unittest

from common import CUPBOARD, EXAMPLES, OBS, cli, fresh_dir

sys.path.insert(0, EXAMPLES)
import nearest_object_env  # noqa: E402

PLANNER = os.path.join(EXAMPLES, "nearest_object_planner.py")


def final_of(out):
    m = json.load(open(os.path.join(out, "manifest.json")))
    return m, m["final"]["coverage"]


class Examples(unittest.TestCase):
    def test_the_api_example_covers_the_cupboard(self):
        out = fresh_dir("example_env")
        final = nearest_object_env.main(CUPBOARD, out)
        self.assertGreaterEqual(final["coverage_of_coverable"], 0.9)
        m, cov = final_of(out)
        self.assertEqual(m["planner"]["name"], "nearest-object")
        self.assertGreaterEqual(cov, 0.9)

    def run_cli_planner(self, name, planner, cwd=None):
        out = fresh_dir(name)
        p = cli("run", CUPBOARD, "--planner", planner, "--obs-width", str(OBS[0]),
                "--obs-height", str(OBS[1]), "--max-steps", "8", "--quiet", "--out", out,
                cwd=cwd)
        m, cov = final_of(out)
        self.assertEqual(m["status"], "finished", p.stdout + p.stderr)
        self.assertGreaterEqual(cov, 0.9, p.stdout)
        return m

    def test_the_exec_example_covers_the_cupboard(self):
        m = self.run_cli_planner("example_exec", "exec:%s %s" % (sys.executable, PLANNER))
        self.assertEqual(m["planner"]["reported_name"], "nearest-object")

    def test_the_python_example_covers_the_cupboard(self):
        m = self.run_cli_planner("example_python", "python:nearest_object_planner:NearestObject",
                                 cwd=EXAMPLES)
        self.assertEqual(m["planner"]["reported_name"], "nearest-object")

    def test_a_sweep_reports_the_external_planner_beside_a_built_in_one(self):
        d = fresh_dir("example_sweep")
        spec = os.path.join(d, "spec.yaml")
        with open(spec, "w") as f:
            f.write("name: external\n"
                    "worlds: [%s]\n"
                    "planners: [static, \"exec:%s %s\"]\n"
                    "seeds: {first: 1, count: 1}\n"
                    "limits: {max_steps: 3}\n" % (CUPBOARD, sys.executable, PLANNER))
        out = os.path.join(d, "out")
        cli("sweep", spec, "--jobs", "2", "--out", out)
        report = os.path.join(d, "report")
        cli("report", out, "--out", report, "--no-plots")
        summary = open(os.path.join(report, "summary.csv")).read()
        self.assertIn("static", summary)
        self.assertIn("nearest-object", summary)


if __name__ == "__main__":
    unittest.main()
