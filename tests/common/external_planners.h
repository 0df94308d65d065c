#pragma once
// Small external planners for the tests of the exec: protocol (docs/external-planners.md):
// Python 3 scripts using only the standard library, written into a test's folder and run with
// /usr/bin/python3. Each logs what it received next to itself (pid.json, hello.json,
// messages.jsonl, replies.json) so that a test can check both sides of the conversation.
#include <filesystem>
#include <fstream>
#include <string>

namespace articover::testing {

/// A planner script: the shared prelude (send / recv of JSON lines, logs, the hello answered
/// with `name`), then `body`, which iterates `plans()` (every plan message; end exits).
inline std::string PlannerScript(const std::string& name, const std::string& body) {
  return R"PY(import json, math, os, sys, time
HERE = os.path.dirname(os.path.abspath(__file__))

def send(m):
    sys.stdout.write(json.dumps(m) + "\n")
    sys.stdout.flush()

def recv():
    line = sys.stdin.readline()
    if not line:
        sys.exit(0)
    return json.loads(line)

def log(name, obj):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(obj, f)

def append(name, obj):
    with open(os.path.join(HERE, name), "a") as f:
        f.write(json.dumps(obj) + "\n")

log("pid.json", {"pid": os.getpid(), "argv": sys.argv,
                 "pythonpath": os.environ.get("PYTHONPATH", "")})
log("hello.json", recv())
send({"type": "hello", "name": ")PY" +
         name + R"PY("})

def plans():
    while True:
        m = recv()
        append("messages.jsonl", m)
        if m["type"] == "end":
            sys.exit(0)
        yield m

)PY" + body;
}

/// The planner's view into the open cupboard: from (0, -1) facing +y, 0.55 rad down.
inline const char* kDoorView = "[0.0, -1.0, 1.2, math.pi / 2, 0.55]";

/// At step 1: every query (the replies logged to replies.json), then open the sliding door and
/// look in; at any later step: stop.
inline std::string FixedDoorBody() {
  return std::string("VIEW = ") + kDoorView + R"PY(
for m in plans():
    if m["step"] == 1:
        r = {}
        def ask(key, q):
            send(q)
            r[key] = recv()
        ask("info_gain", {"type": "info_gain",
                          "poses": [VIEW, [0.0, -1.2, 1.2, math.pi / 2, 0.3]]})
        ask("info_gain_open", {"type": "info_gain", "articulation": {"sliding_door": 1.0},
                               "poses": [VIEW]})
        for q in ("path_cost", "costmap", "utility_map", "observed"):
            ask(q, {"type": q})
        ask("bad_object", {"type": "info_gain", "articulation": {"no_such_object": 1.0},
                           "poses": [VIEW]})
        ask("bad_pose", {"type": "info_gain", "poses": [[0.0, 0.0, 1.2]]})
        log("replies.json", r)
        send({"type": "action", "articulation": {"sliding_door": 1.0}, "viewpoint": VIEW})
    else:
        send({"type": "stop", "reason": "done after one step"})
)PY";
}

/// Opens the door at step 1 (no queries), then does `later` (Python statements) at step 2.
inline std::string DoorThenBody(const std::string& later) {
  return std::string("VIEW = ") + kDoorView + R"PY(
for m in plans():
    if m["step"] == 1:
        send({"type": "action", "articulation": {"sliding_door": 1.0}, "viewpoint": VIEW})
    else:
)PY" + later +
         "\n";
}

/// Writes `script` to dir/file; the exec: planner name that runs it.
inline std::string ExecPlanner(const std::filesystem::path& dir, const std::string& file,
                               const std::string& script) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / file) << script;
  return "exec:/usr/bin/python3 " + (dir / file).string();
}

}  // namespace articover::testing
