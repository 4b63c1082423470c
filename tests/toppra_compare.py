#!/usr/bin/env python3
"""Compare coplan-time's fastest duration with the toppra package's.

Not part of the default test run. Usage:

    cargo run --release -p coplan-time --example export_path > /tmp/paths.json
    python3 tests/toppra_compare.py /tmp/paths.json [--tolerance 0.02]

The input is a JSON array (or a single object) of
``{"problem": ScalingProblem, "grid_s": [...], "coplan": {"fastest_duration_s": ...}}``
(see docs/output-formats.md, "Scaling problem exchange"). For each problem the
script builds toppra's SplineInterpolator (not-a-knot cubic splines, as
coplan) over the joints of both arms, the same joint velocity and
acceleration limits, the same grid, runs TOPP-RA (interpolation scheme,
constant-acceleration parametrizer) and prints both durations. Task
constraints (SPEED, ACCELERATION, DURATION) are not modelled here: problems
with them are compared on joint limits only and marked. Exit status 1 when a
duration differs by more than the tolerance (default 2 %).
"""

import argparse
import json
import math
import sys
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint


def toppra_duration(entry):
    problem = entry["problem"]
    ss = np.array([p["s"] for p in problem["path"]])
    way = np.array([p["q1_rad"] + p["q2_rad"] for p in problem["path"]])
    joints = problem["limits"][0]["joints"] + problem["limits"][1]["joints"]
    vlim = np.array([[-j["velocity_rad_s"], j["velocity_rad_s"]] for j in joints])
    alim = np.array([[-j["acceleration_rad_s2"], j["acceleration_rad_s2"]] for j in joints])
    grid = entry.get("grid_s")
    if grid is None:
        n = len(ss) - 1
        per = max(1, math.ceil(max(1, problem["options"]["min_grid_segments"]) / n))
        grid = [a + (b - a) * k / per for a, b in zip(ss[:-1], ss[1:]) for k in range(per)] + [1.0]
    path = ta.SplineInterpolator(ss, way)
    pc_vel = constraint.JointVelocityConstraint(vlim)
    pc_acc = constraint.JointAccelerationConstraint(
        alim, discretization_scheme=constraint.DiscretizationType.Interpolation
    )
    instance = algo.TOPPRA(
        [pc_vel, pc_acc], path, gridpoints=np.array(grid), parametrizer="ParametrizeConstAccel"
    )
    started = time.perf_counter()
    traj = instance.compute_trajectory(0, 0)
    elapsed_ms = (time.perf_counter() - started) * 1e3
    if traj is None:
        return None, elapsed_ms
    return float(traj.duration), elapsed_ms


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--tolerance", type=float, default=0.02)
    args = parser.parse_args()
    with open(args.file) as f:
        data = json.load(f)
    if isinstance(data, dict):
        data = [data]
    ta.setup_logging("WARNING")
    failed = False
    print(f"{'problem':<28} {'samples':>7} {'grid':>6} {'coplan [s]':>11} {'toppra [s]':>11} {'diff':>8}  {'coplan ms':>9} {'toppra ms':>9}")
    for entry in data:
        problem = entry["problem"]
        ours = entry["coplan"]["fastest_duration_s"]
        theirs, ms = toppra_duration(entry)
        note = ""
        c = problem.get("constraints", {})
        if any(c.get(k) for k in ("max_speed_m_s", "min_speed_m_s", "max_acceleration_m_s2", "dof_speed", "dof_acceleration")):
            note = " (task constraints not compared)"
        if theirs is None:
            print(f"{problem['name']:<28} toppra found no parameterisation")
            failed = True
            continue
        diff = (ours - theirs) / theirs
        ok = abs(diff) <= args.tolerance
        failed |= not ok
        grid = len(entry.get("grid_s") or [])
        print(
            f"{problem['name']:<28} {len(problem['path']):>7} {grid:>6} {ours:>11.5f} {theirs:>11.5f} {diff:>+8.3%}"
            f"  {entry['coplan'].get('scaling_ms', float('nan')):>9.2f} {ms:>9.2f}"
            f"{'' if ok else '  FAIL'}{note}"
        )
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
