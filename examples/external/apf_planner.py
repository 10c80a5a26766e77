#!/usr/bin/env python3
"""The artificial potential field planner in Python: the same law as the Rust `apf` planner
(planners/src/apf/), operation for operation, so that its closed-loop flight matches the Rust
one to 1e-9 (a test in sim/tests/it/external.rs checks it).

Each UAV accelerates along a PD attraction to its target (norm capped) plus repulsions from
obstacles (horizontal) and from neighbours (3-D, at their broadcast positions), clipped to the
acceleration box and so that the next velocity stays in the velocity box. Its prediction is the
forward-Euler roll-out of the same law over the horizon's N stages, with obstacles moving at
constant velocity and neighbours along their broadcast trajectories.

Parameters (experiment file, `[planner.params.params]`): the gains of the Rust `apf` planner,
same names and defaults.
"""

import ctypes
import ctypes.util
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarmbench_protocol import position_at, serve  # noqa: E402



def _c_hypot():
    """The C library's hypot, which Rust's f64::hypot calls. CPython's math.hypot has its own
    algorithm and differs from it in the last bit on a few inputs (7e-15 over 600 plans); with
    the C one the Python and Rust laws are bit-identical. Falls back to math.hypot where there
    is no C math library to load."""
    try:
        libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
        f = libm.hypot
        f.restype = ctypes.c_double
        f.argtypes = [ctypes.c_double, ctypes.c_double]
        return f
    except (OSError, AttributeError):
        return math.hypot


hypot = _c_hypot()

DEFAULTS = {
    "k_p": 1.0,
    "k_v": 2.0,
    "max_attraction": 0.5,
    "obstacle_gain": 0.2,
    "obstacle_influence_m": 0.3,
    "neighbour_gain": 0.3,
    "neighbour_influence_m": 0.5,
    "min_clearance_m": 1e-3,
}


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def attraction(p, v, tp, tv, g):
    a = [(tp[k] - p[k]) * g["k_p"] + (tv[k] - v[k]) * g["k_v"] for k in range(3)]
    n = norm(a)
    if n > g["max_attraction"]:
        s = g["max_attraction"] / n
        return [x * s for x in a]
    return a


def push(clearance, gain, influence, min_clearance):
    """k·(1/ρ − 1/ρ₀) at clearance ρ (floored at min_clearance), 0 beyond ρ₀."""
    if clearance >= influence:
        return 0.0
    return gain * (1.0 / max(clearance, min_clearance) - 1.0 / influence)


def obstacle_repulsion(p, obstacles, g):
    a = [0.0, 0.0, 0.0]
    for center, radius in obstacles:
        dx, dy = p[0] - center[0], p[1] - center[1]
        d = hypot(dx, dy)
        m = push(d - radius, g["obstacle_gain"], g["obstacle_influence_m"], g["min_clearance_m"])
        if m > 0.0:
            n = (dx / d, dy / d, 0.0) if d > 1e-12 else (1.0, 0.0, 0.0)
            a = [a[k] + n[k] * m for k in range(3)]
    return a


def neighbour_repulsion(p, neighbours, xi_pr, g):
    a = [0.0, 0.0, 0.0]
    for pj in neighbours:
        rel = [p[k] - pj[k] for k in range(3)]
        d = norm(rel)
        m = push(d - xi_pr, g["neighbour_gain"], g["neighbour_influence_m"], g["min_clearance_m"])
        if m > 0.0:
            n = [x / d for x in rel] if d > 1e-12 else [1.0, 0.0, 0.0]
            a = [a[k] + n[k] * m for k in range(3)]
    return a


def clip(a, v, b, dt):
    out = [min(max(a[k], b["a_min"][k]), b["a_max"][k]) for k in range(3)]
    if math.isnan(dt) or dt <= 0.0:
        return out
    for k in range(3):
        lo = max(b["a_min"][k], (b["v_min"][k] - v[k]) / dt)
        hi = min(b["a_max"][k], (b["v_max"][k] - v[k]) / dt)
        if lo <= hi:
            out[k] = min(max(out[k], lo), hi)
        elif v[k] > b["v_max"][k]:
            out[k] = b["a_min"][k]
        else:
            out[k] = b["a_max"][k]
    return out


def command(p, v, target, obstacles, neighbours, bounds, xi_pr, dt, g):
    att = attraction(p, v, target["p"], target["v"], g)
    obs = obstacle_repulsion(p, obstacles, g)
    nbr = neighbour_repulsion(p, neighbours, xi_pr, g)
    raw = [att[k] + obs[k] + nbr[k] for k in range(3)]
    if not all(math.isfinite(x) for x in raw):
        raw = [0.0, 0.0, 0.0]
    if not all(math.isfinite(x) for x in v):
        v = [0.0, 0.0, 0.0]
    return clip(raw, v, bounds, dt)


class Apf:
    def hello(self, msg):
        sc = msg["scenario"]
        unknown = set(msg["params"]) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"unknown parameter(s) {sorted(unknown)}; known: {sorted(DEFAULTS)}")
        self.g = dict(DEFAULTS, **msg["params"])
        self.bounds = sc["bounds"]
        self.xi_pr = sc["xi_pr"]
        self.targets = [u["target"] for u in sc["uavs"]]
        hz = sc["horizon"]
        self.stages = hz["stages"]
        self.h = hz["horizon_s"] / hz["stages"]
        self.dt = hz["control_period_s"]
        n_nbr = max(sc["n_uavs"] - 1, 0)
        return {
            "planner": {"name": "apf (python)", "version": "1"},
            "complexity": {
                "decision_vars": 3,
                "constraints": 0,
                "complexity": float(len(sc["obstacles"]) + n_nbr + 1),
                "expression": "N_obs + N_nbr + 1 (one evaluation of the law per stage; no optimisation)",
            },
        }

    def step(self, msg):
        obstacles = msg["obstacles"]
        out = []
        for i, s in enumerate(msg["uavs"]):
            start = time.perf_counter()
            nbrs = msg["neighbours"][i]
            now = [(o["center"], o["radius"]) for o in obstacles]
            nb_now = [position_at(nb["p"], nb["v"], self.h, 0.0) for nb in nbrs]
            target = self.targets[i]
            u = command(s["p"], s["v"], target, now, nb_now, self.bounds, self.xi_pr, self.dt, self.g)
            p, v, a = self.rollout(s, target, obstacles, nbrs)
            out.append({
                "input": u,
                "prediction": {"p": p, "v": v, "a": a},
                "status": "converged",
                "iterations": 0,
                "solve_time_s": time.perf_counter() - start,
            })
        return out

    def rollout(self, s, target, obstacles, nbrs):
        """Forward Euler over N stages of h; at stage q obstacles are where constant velocity
        puts them at τ_q and neighbours where their broadcasts say; the law uses dt = h."""
        h = self.h
        p, v = list(s["p"]), list(s["v"])
        ps, vs, accs = [p], [v], []
        for q in range(self.stages):
            tau = q * h
            obst = [([o["center"][0] + o["velocity"][0] * tau, o["center"][1] + o["velocity"][1] * tau], o["radius"]) for o in obstacles]
            nb = [position_at(n["p"], n["v"], h, tau) for n in nbrs]
            aq = command(p, v, target, obst, nb, self.bounds, self.xi_pr, h, self.g)
            p = [p[k] + v[k] * h for k in range(3)]
            v = [v[k] + aq[k] * h for k in range(3)]
            ps.append(p)
            vs.append(v)
            accs.append(aq)
        return ps, vs, accs

    def bye(self, msg):
        pass


if __name__ == "__main__":
    serve(Apf())
