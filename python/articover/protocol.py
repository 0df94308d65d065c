"""The planner side of articover's external-planner protocol `articover-planner/1`.

articover starts the planner process (`--planner exec:COMMAND`) and speaks JSON lines over
its stdin and stdout (docs/external-planners.md). `serve(planner)` answers them: for every
`plan` message it calls `planner.plan(env, obs)`, where `env` is a `RemoteEnv` whose
queries (costmap, path costs, utility maps, information gain) are answered by articover
itself, and sends the returned action, or "stop" for None. Only the standard library and
numpy (for the array queries) are used: this module works without the compiled part.
"""
import json
import sys

PROTOCOL = "articover-planner/1"


class ProtocolError(RuntimeError):
    """articover sent something this client does not understand, or answered an error."""


class RemoteGrid:
    """The navigation grid of the run (the same fields as articover.Grid)."""

    def __init__(self, g):
        self.origin_m = tuple(g["origin_m"])
        self.resolution_m = float(g["resolution_m"])
        self.width = int(g["width"])
        self.height = int(g["height"])

    def cell_center(self, ix, iy):
        if not (0 <= ix < self.width and 0 <= iy < self.height):
            raise IndexError("cell outside the grid")
        return (self.origin_m[0] + (ix + 0.5) * self.resolution_m,
                self.origin_m[1] + (iy + 0.5) * self.resolution_m)

    def cell_of(self, x, y):
        import math
        return (math.floor((x - self.origin_m[0]) / self.resolution_m),
                math.floor((y - self.origin_m[1]) / self.resolution_m))


class Connection:
    """JSON lines over two text streams (stdin/stdout of the planner process by default)."""

    def __init__(self, rfile=None, wfile=None):
        self.rfile = rfile or sys.stdin
        self.wfile = wfile or sys.stdout

    def send(self, message):
        self.wfile.write(json.dumps(message) + "\n")
        self.wfile.flush()

    def receive(self):
        line = self.rfile.readline()
        if not line:
            raise EOFError("articover closed the connection")
        return json.loads(line)

    def ask(self, message):
        self.send(message)
        reply = self.receive()
        if reply.get("type") == "error":
            raise ProtocolError(reply.get("message", "error"))
        if reply.get("type") != message["type"]:
            raise ProtocolError("asked %s, articover answered %r" % (message["type"], reply))
        return reply


class RemoteEnv:
    """The queries of articover.Env, answered by the articover process running the loop."""

    def __init__(self, connection, hello):
        self._c = connection
        self.hello = hello
        self.world = hello.get("world")
        self.seed = hello.get("seed")
        self.objects = [o["name"] for o in hello.get("objects", [])]
        self.grid = RemoteGrid(hello["grid"])
        self.camera = hello.get("camera", {})

    def _query(self, kind, articulation=None, **extra):
        message = {"type": kind}
        if articulation:
            message["articulation"] = dict(articulation)
        message.update(extra)
        return self._c.ask(message)

    def _array(self, kind, articulation=None):
        import numpy
        return numpy.load(self._query(kind, articulation)["npy"])

    def costmap(self, articulation=None):
        return self._array("costmap", articulation)

    def path_cost(self, articulation=None):
        return self._array("path_cost", articulation)

    def utility_map(self, articulation=None):
        return self._array("utility_map", articulation)

    def info_gain(self, poses, articulation=None):
        poses = [[float(v) for v in p] for p in poses]
        return self._query("info_gain", articulation, poses=poses)["gains"]

    def observed(self):
        import numpy
        return [numpy.load(p) for p in self._query("observed")["npy"]]


def observation_of(message):
    """The `plan` message as the observation dict of articover.Env.observe()."""
    state = message["state"]
    return {
        "step": message["step"],
        "coverage": message.get("coverage"),
        "coverage_of_coverable": message.get("coverage_of_coverable"),
        "observed_texels": message.get("observed_texels"),
        "total_texels": message.get("total_texels"),
        "articulation": dict(state["articulation"]),
        "base": tuple(state["base"]),
        "camera_height_m": state.get("camera_height_m"),
        "sim_time_s": state.get("sim_time_s"),
    }


def action_message(action):
    """A planner's action (dict, or None to stop) as the protocol's answer."""
    if action is None:
        return {"type": "stop", "reason": "the planner stopped"}
    if isinstance(action, str):
        return {"type": "stop", "reason": action}
    message = {"type": "action", "viewpoint": [float(v) for v in action["viewpoint"]]}
    message["articulation"] = {k: float(v) for k, v in (action.get("articulation") or {}).items()}
    return message


def serve(planner, name=None, connection=None):
    """Answers articover until it ends the run. `planner.plan(env, obs)` returns an action
    dict ({"articulation": {object: p}, "viewpoint": (x, y, z, yaw, pitch)}), None to stop,
    or a string (a stop reason). `planner.end(status, reason)` is called when present."""
    if connection is None:
        # The protocol owns stdout: a planner's print() goes to stderr (planner.err) instead.
        connection = Connection(sys.stdin, sys.stdout)
        sys.stdout = sys.stderr
    c = connection
    hello = c.receive()
    if hello.get("type") != "hello" or hello.get("protocol") != PROTOCOL:
        raise ProtocolError("expected a %s hello, got %r" % (PROTOCOL, hello))
    env = RemoteEnv(c, hello)
    if hasattr(planner, "start"):
        planner.start(env)
    c.send({"type": "hello", "name": name or getattr(planner, "name", type(planner).__name__)})
    while True:
        try:
            message = c.receive()
        except EOFError:
            return
        kind = message.get("type")
        if kind == "end":
            if hasattr(planner, "end"):
                planner.end(message.get("status"), message.get("reason"))
            return
        if kind != "plan":
            raise ProtocolError("expected plan or end, got %r" % (message,))
        c.send(action_message(planner.plan(env, observation_of(message))))
