#!/usr/bin/env python3
"""CasADi + Ipopt peer of the Rust backends on the DNMPC per-UAV NLP (eq. 23 of Cui, Zeng & Li).

Builds each instance's NLP from its JSON file with CasADi's symbolic SX graph -- the objective
of planners/src/nlp/objective.rs and planners/src/cost/*, term by term -- and solves it with
Ipopt through `nlpsol` with exact first and second derivatives (CasADi's automatic
differentiation; Ipopt's default `hessian_approximation exact`). The problem:

    min over sigma_1..sigma_M in [a_min, a_max], omega in [omega_min, omega_max] of
        h * sum_{q<N} Lhat(tau_q) + delta * omega^beta

with forward-Euler prediction p_{q+1} = p_q + h v_q, v_{q+1} = v_q + h a_q from the current
state, stage q using segment floor(q M / N), and Lhat the sum of

    target       beta1 (|p - p_tgt|^2 + |v - v_tgt|^2)
    control      beta3 |a|^2
    formation    beta2 |p - p_j(tau_q) - theta_ij|^2          per formation neighbour
    velocity     E(v_m - v_max_m) + E(v_min_m - v_m)           per axis m
    collision    E(xi_pr - |p - p_j(tau_q)|)                   per neighbour
    obstacle     J_rep(u) J_vel, u = r - d                     per obstacle, only where d < r
  with E(g) = omega^(-alpha) max(0, g - W omega^gamma)^2 (ERRATA formulas 1-2),
       J_rep(u) = D - D eps / (u^3 + eps), J_vel = 1 + lambda max(0, -(v_xy - c_v) . n)
       (ERRATA formulas 3-5), d the horizontal distance to the axis moved at constant velocity
       to tau_q = q h, n the horizontal unit vector from the axis to the UAV.

Every solve starts from the same point as the Rust backends: the instance's warm start, else
the cold start (sigma = 0 clamped into the box, omega = omega_max).

Timing: `solve_time_s` is the wall time of the `solver(...)` call alone (Ipopt's run on the
already built graph, including CasADi's call overhead); building the SX graph and the
`nlpsol` object is excluded. Median over `--repeats` calls.

Same-problem check: the script evaluates its own objective at the start point and at every
point the Rust backends returned (from their runs.csv) and compares it with the Rust
objective there; the largest relative difference is written to the sidecar JSON and printed.
The Rust side re-evaluates this script's solutions with its own objective (`solvers compare`).

Output: a runs CSV with the columns of harness/src/solvers/record.rs, and FILE.json next to
it with the versions and the check.

Usage: casadi_dnmpc.py --instances SET --rust-runs RUNS.csv --out PEER.csv [--repeats K]
"""

import argparse
import csv
import json
import platform
import statistics
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

LABEL = "casadi_ipopt"
IPOPT_TOL = 1e-8  # the tolerance of the Rust Ipopt backend (IpoptSettings::default)
IPOPT_MAX_ITER = 500  # likewise


def relaxed(g, omega, pen):
    """E(g, omega) = omega^(-alpha) max(0, g - W omega^gamma)^2."""
    r = ca.fmax(0, g - pen["W"] * omega ** pen["gamma"])
    return omega ** (-pen["alpha"]) * r * r


def obstacle_term(p, v, center, cvel, radius, op):
    dx = p[0] - center[0]
    dy = p[1] - center[1]
    d2 = dx * dx + dy * dy
    d = ca.sqrt(ca.fmax(d2, 1e-300))
    u = radius - d
    jrep = op["D"] - op["D"] * op["epsilon"] / (u * u * u + op["epsilon"])
    approach = -((v[0] - cvel[0]) * dx + (v[1] - cvel[1]) * dy) / d
    jvel = 1 + op["lambda"] * ca.fmax(0, approach)
    return ca.if_else(d2 < radius * radius, jrep * jvel, 0)


def start_point(inst):
    pr = inst["params"]
    m = pr["horizon"]["segments"]
    if inst.get("warm_start") is not None:
        return np.array(inst["warm_start"], dtype=float)
    b = pr["bounds"]
    x = [min(max(0.0, b["a_min"][ax]), b["a_max"][ax]) for _ in range(m) for ax in range(3)]
    return np.array(x + [pr["penalty"]["omega_max"]], dtype=float)


def build(inst):
    """The objective as a CasADi function of x and the box bounds."""
    pr = inst["params"]
    hz, bd, w, pen, op = pr["horizon"], pr["bounds"], pr["weights"], pr["penalty"], pr["obstacle_penalty"]
    n, m = hz["stages"], hz["segments"]
    h = hz["horizon_s"] / n
    x = ca.SX.sym("x", 3 * m + 1)
    omega = x[3 * m]
    p = ca.DM(inst["state"]["p"])
    v = ca.DM(inst["state"]["v"])
    p_tgt = ca.DM(inst["target"]["p"])
    v_tgt = ca.DM(inst["target"]["v"])
    total = 0
    for q in range(n):
        k = q * m // n
        a = x[3 * k : 3 * k + 3]
        stage = w["beta1"] * (ca.sumsqr(p - p_tgt) + ca.sumsqr(v - v_tgt)) + w["beta3"] * ca.sumsqr(a)
        for ax in range(3):
            stage += relaxed(v[ax] - bd["v_max"][ax], omega, pen) + relaxed(bd["v_min"][ax] - v[ax], omega, pen)
        tau = q * h
        for o in inst.get("obstacles", []):
            c = [o["center"][0] + o["velocity"][0] * tau, o["center"][1] + o["velocity"][1] * tau]
            stage += obstacle_term(p, v, c, o["velocity"], o["radius"], op)
        for nb in inst.get("neighbours", []):
            pj = ca.DM(nb["positions"][q])
            if nb.get("theta") is not None:
                stage += w["beta2"] * ca.sumsqr(p - pj - ca.DM(nb["theta"]))
            stage += relaxed(pr["xi_pr"] - ca.norm_2(p - pj), omega, pen)
        total += h * stage
        p, v = p + h * v, v + h * a
    total += pen["delta"] * omega ** pen["beta"]
    lbx = [bd["a_min"][i % 3] for i in range(3 * m)] + [pen["omega_min"]]
    ubx = [bd["a_max"][i % 3] for i in range(3 * m)] + [pen["omega_max"]]
    return x, total, lbx, ubx


STATUS = {
    "Solve_Succeeded": "converged",
    "Solved_To_Acceptable_Level": "converged",
    "Maximum_Iterations_Exceeded": "max_iterations",
    "Maximum_CpuTime_Exceeded": "max_iterations",
    "Invalid_Number_Detected": "non_finite",
    "Search_Direction_Becomes_Too_Small": "stalled",
    "Restoration_Failed": "stalled",
    "Error_In_Step_Computation": "stalled",
    "Infeasible_Problem_Detected": "stalled",
}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instances", required=True, type=Path, help="instance set folder (index.csv)")
    ap.add_argument("--rust-runs", type=Path, help="runs.csv of `swarmbench solvers run` on the same set: solve its instances and check the objective at its points (default: every instance, no check)")
    ap.add_argument("--check-only", action="store_true", help="with --rust-runs: only the objective check, added to the existing FILE.json")
    ap.add_argument("--out", required=True, type=Path, help="runs CSV to write (FILE.json beside it)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--limit", type=int, help="only the first N instances of every (category, M) group, as `solvers run --limit N`")
    args = ap.parse_args()
    if args.repeats < 1:
        sys.exit("casadi_dnmpc.py: --repeats: expected at least 1")

    if args.check_only and args.rust_runs is None:
        sys.exit("casadi_dnmpc.py: --check-only needs --rust-runs")
    index = read_csv(args.instances / "index.csv")
    rust = {}
    if args.rust_runs is not None:
        for r in read_csv(args.rust_runs):
            rust.setdefault(r["instance"], []).append(r)
        if not set(rust) <= {e["instance"] for e in index}:
            sys.exit(f"casadi_dnmpc.py: {args.rust_runs}: instances not in {args.instances}")
    # The instances the Rust run solved, or all of them.
    wanted = [e for e in index if e["instance"] in rust] if rust else index
    if args.limit is not None:
        seen = {}
        keep = []
        for e in wanted:
            g = (e["category"], e["segments"])
            seen[g] = seen.get(g, 0) + 1
            if seen[g] <= args.limit:
                keep.append(e)
        wanted = keep

    opts = {
        "print_time": False,
        "ipopt": {"print_level": 0, "sb": "yes", "tol": IPOPT_TOL, "max_iter": IPOPT_MAX_ITER},
    }
    rows, check = [], {"points": 0, "max_rel_diff": 0.0, "worst": None}
    t0 = time.perf_counter()
    for k, e in enumerate(wanted):
        inst = json.loads((args.instances / f"{e['instance']}.json").read_text())
        x, f, lbx, ubx = build(inst)
        fun = ca.Function("f", [x], [f])
        x0 = start_point(inst)
        # Same problem: our objective at the start and at every Rust solution vs Rust's.
        for r in rust.get(e["instance"], []):
            points = [(x0, float(r["objective_start"]), "start")]
            if r["x"].strip():
                points.append((np.array([float(t) for t in r["x"].split()]), float(r["objective"]), r["backend"]))
            for pt, ref, what in points:
                ours = float(fun(pt))
                if not np.isfinite(ref):
                    continue
                diff = abs(ours - ref) / max(abs(ref), np.finfo(float).eps)
                check["points"] += 1
                if diff > check["max_rel_diff"]:
                    check["max_rel_diff"] = diff
                    check["worst"] = {"instance": e["instance"], "point": what, "casadi": ours, "rust": ref}
        if args.check_only:
            continue
        solver = ca.nlpsol("s", "ipopt", {"x": x, "f": f}, opts)
        times, first = [], None
        for _ in range(args.repeats):
            t = time.perf_counter()
            sol = solver(x0=x0, lbx=lbx, ubx=ubx)
            times.append(time.perf_counter() - t)
            if first is None:
                first = (sol, solver.stats())
        sol, st = first
        status = STATUS.get(st.get("return_status", ""), "failed")
        xs = np.array(sol["x"]).ravel()
        rows.append(
            {
                "instance": e["instance"],
                "backend": LABEL,
                "status": status,
                "objective": repr(float(sol["f"])),
                "objective_start": repr(float(fun(x0))),
                "iterations": int(st.get("iter_count", -1)),
                "evaluations": int(st.get("n_call_nlp_f", -1)),
                "solve_time_s": repr(statistics.median(times)),
                "repeats": args.repeats,
                "x": " ".join(repr(float(v)) for v in xs),
            }
        )
        if (k + 1) % 50 == 0:
            print(f"casadi_dnmpc: {k + 1}/{len(wanted)} instances", file=sys.stderr)

    meta_file = args.out.with_suffix(".json")
    if args.check_only:
        meta = json.loads(meta_file.read_text())
        meta["objective_check"] = check
        meta_file.write_text(json.dumps(meta, indent=2) + "\n")
        print(f"casadi_dnmpc: objective vs Rust at {check['points']} points: max relative difference {check['max_rel_diff']:.3e}")
        return
    args.out.parent.mkdir(parents=True, exist_ok=True)
    cols = ["instance", "backend", "status", "objective", "objective_start", "iterations", "evaluations", "solve_time_s", "repeats", "x"]
    with open(args.out, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=cols, lineterminator="\n")
        wr.writeheader()
        wr.writerows(rows)
    meta = {
        "peer": LABEL,
        "script": "benches/peers/casadi_dnmpc.py",
        "casadi": ca.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "solver": "Ipopt bundled with casadi (nlpsol plugin), exact Hessian",
        "ipopt_options": opts["ipopt"],
        "timing": "wall time of the solver(...) call alone; SX graph and nlpsol construction excluded; median of repeats",
        "repeats": args.repeats,
        "instances": len(rows),
        "objective_check": check if rust else "not run (no --rust-runs)",
        "wall_time_s": time.perf_counter() - t0,
    }
    meta_file.write_text(json.dumps(meta, indent=2) + "\n")
    print(
        f"casadi_dnmpc: {len(rows)} instances; objective vs Rust at {check['points']} points: "
        f"max relative difference {check['max_rel_diff']:.3e}; wrote {args.out}"
    )


if __name__ == "__main__":
    main()
