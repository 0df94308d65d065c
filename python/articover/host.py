"""`python -m articover.host MODULE:CLASS`: the process behind `--planner python:MODULE:CLASS`.

It imports MODULE (the current directory is on the path), makes CLASS() and answers
articover's protocol with it (articover.protocol.serve): CLASS.plan(env, obs) is called each
step with a RemoteEnv whose queries articover answers.
"""
import importlib
import os
import sys

from . import protocol


def main(argv):
    if len(argv) != 1 or ":" not in argv[0]:
        sys.stderr.write("usage: python -m articover.host MODULE:CLASS\n")
        return 2
    module_name, class_name = argv[0].rsplit(":", 1)
    sys.path.insert(0, os.getcwd())
    module = importlib.import_module(module_name)
    cls = getattr(module, class_name, None)
    if cls is None:
        sys.stderr.write("articover.host: %s has no %s\n" % (module_name, class_name))
        return 2
    planner = cls()
    name = getattr(planner, "name", None) or class_name
    protocol.serve(planner, name=name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
