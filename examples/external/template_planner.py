#!/usr/bin/env python3
"""A template for a swarmbench planner in Python: copy it (with swarmbench_protocol.py) and
replace `plan_uav` with your method. Standard library only.

It handles every message of the protocol (version 1):
  hello -> read the scenario constants and your parameters, answer with your name and version
           (and, optionally, your problem size for the complexity columns);
  step  -> answer one plan per UAV: the input to hold for the control period, the predicted
           trajectory on the stage grid, a status, optionally iterations, objective and your own
           solve time;
  bye   -> clean up; the program should then exit (it is killed after 2 s).
Anything you raise is sent to the harness as an `error` message, and the run fails with it.

As written it is a plain PD tracker that flies every UAV straight to its target, ignoring
obstacles and neighbours: a working planner, not a good one.

Run it from an experiment file:

    [[planner]]
    kind = "external"
    label = "template_py"
    [planner.params]
    command = ["python3", "../examples/external/template_planner.py"]
    [planner.params.params]
    gain = 1.0
"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarmbench_protocol import position_at, serve  # noqa: E402,F401 - position_at: for neighbours


class Template:
    def hello(self, msg):
        """msg["scenario"]: name, n_uavs, horizon {horizon_s, stages, stage_s, control_period_s,
        segments}, termination, bounds {v_min, v_max, a_min, a_max}, weights {beta1..3},
        penalty, obstacle_penalty, xi_pr, vehicle, uavs [{start, target}: {p, v}], formation
        [{i, j, theta}], obstacles [{center, radius, motion}], communication_radius_m.
        msg["params"]: the experiment entry's [planner.params.params] table. msg["label"]: the
        run's planner label."""
        sc = msg["scenario"]
        self.gain = float(msg["params"].get("gain", 1.0))
        unknown = set(msg["params"]) - {"gain"}
        if unknown:
            raise ValueError(f"unknown parameter(s): {sorted(unknown)}")
        self.targets = [u["target"] for u in sc["uavs"]]
        self.bounds = sc["bounds"]
        self.stages = sc["horizon"]["stages"]
        self.h = sc["horizon"]["stage_s"]
        self.dt = sc["horizon"]["control_period_s"]
        print(f"template planner: {sc['n_uavs']} UAVs on {sc['name']}", file=sys.stderr)
        return {
            "planner": {"name": "template", "version": "1"},
            # Optional: the problem size reported in the decision_vars/constraints/complexity columns.
            "complexity": {"decision_vars": 0, "constraints": 0, "complexity": 0.0, "expression": "PD law"},
        }

    def step(self, msg):
        """msg: step, time_s, uavs [{p, v}] (measured), obstacles [{center, velocity, radius}]
        (now; predict at constant velocity), neighbours[i] = [{id, age_s, p, v, a}]: the
        broadcast trajectories UAV i received, re-indexed so that p[q] is at time_s + q*stage_s
        (position_at(nb["p"], nb["v"], stage_s, s) interpolates)."""
        plans = []
        for i, state in enumerate(msg["uavs"]):
            start = time.perf_counter()
            accel = self.plan_uav(state, self.targets[i])
            plans.append({
                "input": accel,
                # N stage inputs; without "p" and "v" the harness rolls them out from the
                # measured state with forward Euler. Give "p" and "v" (N + 1 each) to report
                # another prediction.
                "prediction": {"a": [accel] * self.stages},
                "status": "converged",  # or max_iterations, stalled, stagnated, failed, no_path
                "iterations": 0,
                # "objective": 1.23,    # optional, your solver's objective
                "solve_time_s": time.perf_counter() - start,
            })
        return plans

    def plan_uav(self, state, target):
        """PD on the target error, clipped to the acceleration box and so that the velocity
        after one control period stays in the velocity box."""
        b, dt = self.bounds, self.dt
        a = [self.gain * (target["p"][k] - state["p"][k]) + 2.0 * (target["v"][k] - state["v"][k]) for k in range(3)]
        out = []
        for k in range(3):
            lo = max(b["a_min"][k], (b["v_min"][k] - state["v"][k]) / dt)
            hi = min(b["a_max"][k], (b["v_max"][k] - state["v"][k]) / dt)
            out.append(min(max(a[k], lo), hi) if lo <= hi else (b["a_min"][k] if state["v"][k] > 0 else b["a_max"][k]))
        return out

    def bye(self, msg):
        """msg["reason"]: "finished" after the last step, "aborted" if the harness stops early."""
        print(f"template planner: bye ({msg['reason']})", file=sys.stderr)


if __name__ == "__main__":
    serve(Template())
