"""The swarmbench external-planner protocol, version 1, for Python planners (standard library only).

The harness starts the planner program and talks to it over newline-delimited JSON: one JSON
object per line on the planner's stdin (requests) and stdout (replies). stdout is reserved for
the protocol: log to stderr (the harness copies it to `logs/<label>_<run>/external.stderr.log` in
the results folder). The exchange:

    harness -> {"type": "hello", "protocol": 1, "scenario": {...}, "params": {...}, ...}
    planner <- {"type": "hello", "protocol": 1, "planner": {"name": ..., "version": ...}}
    harness -> {"type": "step", "step": k, "time_s": t, "uavs": [...], "obstacles": [...], "neighbours": [...]}
    planner <- {"type": "plan", "step": k, "uavs": [{"input": [ax, ay, az], "prediction": {...}, "status": "converged"}, ...]}
    ...                                 (one step/plan pair per control step)
    harness -> {"type": "bye", "reason": "finished"}   (then the planner exits)

At any point the planner may answer {"type": "error", "message": "..."} instead: the run then
fails with that message. `serve` below runs that loop for a planner object with three methods,
`hello(msg) -> dict`, `step(msg) -> list of per-UAV dicts` and `bye(msg)`; the message
formats are in sim/protocol/*.schema.json and docs/external-planners.md.
"""

import json
import math
import sys
import time
import traceback

PROTOCOL_VERSION = 1

# What `position_at` and friends work on: a vector is a list [x, y, z].


def send(msg):
    """Writes one message. allow_nan=False: JSON has no NaN or Infinity, the harness refuses them."""
    sys.stdout.write(json.dumps(msg, allow_nan=False, separators=(",", ":")) + "\n")
    sys.stdout.flush()


def position_at(p, v, h, s):
    """A broadcast trajectory's position `s` seconds after its start, exactly as the harness's
    Trajectory::position_at: linear between the nodes p[q] (at q*h), extrapolated with the
    last node's velocity beyond the horizon. `p`, `v`: N + 1 nodes."""
    n = len(p) - 1
    x = max(s / h, 0.0)
    q = math.floor(x)
    if q >= n:
        dt = s - n * h
        return [p[n][k] + v[n][k] * dt for k in range(3)]
    f = x - q
    return [p[q][k] * (1.0 - f) + p[q + 1][k] * f for k in range(3)]


def serve(planner):
    """Answers the harness's messages until `bye` or the end of stdin.

    Each `step` is timed here (time.perf_counter around planner.step) unless the planner's
    per-UAV dicts carry their own "solve_time_s"; the harness separately times the whole round
    trip, so the difference is the protocol's overhead. An exception in a handler is reported
    as an `error` message (its traceback goes to stderr) and the program exits with status 1.
    """
    while True:
        line = sys.stdin.readline()
        if not line:
            return  # the harness went away: exit quietly
        msg = None
        try:
            msg = json.loads(line)
            kind = msg.get("type")
            if kind == "hello":
                reply = planner.hello(msg)
                reply.setdefault("protocol", PROTOCOL_VERSION)
                send(dict(reply, type="hello"))
            elif kind == "step":
                start = time.perf_counter()
                uavs = planner.step(msg)
                elapsed = time.perf_counter() - start
                reply = {"type": "plan", "step": msg["step"], "uavs": uavs}
                if not any("solve_time_s" in u for u in uavs):
                    reply["solve_time_s"] = elapsed
                send(reply)
            elif kind == "bye":
                planner.bye(msg)
                return
            else:
                raise ValueError(f"unknown message type {kind!r}")
        except Exception as e:  # noqa: BLE001 - every failure is reported to the harness
            traceback.print_exc(file=sys.stderr)
            where = f" at step {msg.get('step')}" if isinstance(msg, dict) and "step" in msg else ""
            send({"type": "error", "message": f"{type(e).__name__}{where}: {e}"})
            sys.exit(1)
