"""articover: closed-loop next-best-view coverage of articulated scenes.

`Env` runs one closed-loop run step by step (the run `articover run` makes, with your
planner's actions); `protocol` lets a planner process answer articover's `exec:` protocol;
`gym` wraps `Env` in a Gymnasium-style interface. docs/python.md describes all of it.

The compiled part is loaded on first use of `Env` or `Grid`, so that `articover.protocol`
works from a source checkout without it.
"""

__all__ = ["Env", "Grid"]


def __getattr__(name):
    if name in __all__:
        from . import _articover

        return getattr(_articover, name)
    raise AttributeError("module 'articover' has no attribute %r" % name)
