#!/usr/bin/env python3
"""OMPL's planners and coplan's planner on the five planning tasks of thesis
6.8, every planner with coplan's own validity and motion check (the `coplan`
module, crates/coplan-py).

    python benchmarks/ompl/run.py [--runs 10] [--time-limit 30] [--tasks transport ...]

How each task is posed in OMPL (decision record docs/decisions/0011-ompl-on-coplans-problem.md):

- a RealVectorStateSpace over the task's free coordinates (the pose DOF no
  value constraint fixes, then the formal time unless the task is
  time-independent) inside the planner's own sampling box, each coordinate
  scaled by coplan's metric weight, so that OMPL's Euclidean distance (its
  nearest neighbours, its range, BIT*'s cost) is coplan's metric;
- the validity checker is `task.is_valid`, the motion validator
  `task.motion_valid` (the straight motion walked in the planner's steps
  under the guard layer; the formal time may not decrease), both in the
  kinematic state coplan's own plan (seed 0) ended in;
- the goal: GOAL when the task has one; otherwise (the goal space "any pose
  at t = 1") `GOAL_SAMPLES` valid goal states drawn uniformly from the goal
  space, the checks of the drawing counted;
- "first solution": the optimisation objective (path length) is satisfied
  by any path, so BIT* and PRM stop at their first solution as RRTConnect
  does; then OMPL's PathSimplifier (reduceVertices, partialShortcutPath)
  shortens the path, as coplan post-processes its own; its checks count.

Per task and planner it prints the solved runs, the median validity checks,
guard-layer checks, wall-clock time and path length (coplan's
`path_length_m`: the metric length of the returned path) over the solved
runs, the validity checks of all runs per solved run, and that figure's
ratio to coplan's.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import coplan

ROOT = Path(__file__).resolve().parents[2]
TASKS = ["stange", "stange_tisch", "platte", "transport", "transport_aus_kiste"]
PLANNERS = ["RRTConnect", "RRTConnect (tuned range)", "BITstar", "PRM"]
# RRTConnect ranges tried for the tuned range, as multiples of OMPL's default
# (a fifth of the space's extent).
RANGE_FRACTIONS = [0.25, 0.5, 1.0, 2.0, 4.0]
GOAL_SAMPLES = 10
# Tries at drawing one valid goal state before the goal space counts as empty.
GOAL_TRIES = 200_000


@dataclass
class Run:
    """One planning run."""

    solved: bool
    validity_checks: int
    motion_checks: int
    time_s: float
    path_length_m: float = math.nan
    raw_path_length_m: float = math.nan
    note: str = ""


@dataclass
class Row:
    """The runs of one planner on one task."""

    task: str
    planner: str
    runs: list[Run] = field(default_factory=list)
    range_m: float | None = None

    def solved(self) -> list[Run]:
        return [r for r in self.runs if r.solved]

    def median(self, what: str) -> float:
        values = [getattr(r, what) for r in self.solved()]
        return statistics.median(values) if values else math.nan


class Posed:
    """A coplan task posed as an OMPL problem in planner state `k`."""

    def __init__(self, task: coplan.Task, k: int):
        self.task, self.k = task, k
        space = task.space
        self.names = space["names"]
        self.w = np.asarray(space["weights"], dtype=float)
        self.lower = np.asarray(space["lower"], dtype=float)
        self.upper = np.asarray(space["upper"], dtype=float)
        self.start = np.asarray(space["start"], dtype=float)
        self.goal = np.asarray(space["goal"], dtype=float)
        self.time_independent = space["time_independent"]
        n = self.n = len(self.w)
        self.space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i in range(n):
            bounds.setLow(i, self.w[i] * self.lower[i])
            bounds.setHigh(i, self.w[i] * self.upper[i])
        self.space.setBounds(bounds)
        self.si = ob.SpaceInformation(self.space)
        self.si.setStateValidityChecker(self.valid)
        self.validator = MotionValidator(self)
        self.si.setMotionValidator(self.validator)
        self.si.setup()
        self.extent = float(np.linalg.norm(self.w * (self.upper - self.lower)))

    def q(self, state) -> list[float]:
        """The coplan configuration of an OMPL state."""
        return [state[i] / self.w[i] for i in range(self.n)]

    def state(self, q):
        s = self.space.allocState()
        for i in range(self.n):
            s[i] = float(self.w[i] * q[i])
        return s

    def valid(self, state) -> bool:
        return self.task.is_valid(self.q(state), self.k)

    def goal_of(self, rng: np.random.Generator, samples: int):
        """GOAL, or `samples` valid goal states drawn from the goal space."""
        if not np.isnan(self.goal).any():
            g = ob.GoalState(self.si)
            g.setState(self.state(self.goal))
            return g
        goals = ob.GoalStates(self.si)
        open_ = np.isnan(self.goal)
        for _ in range(samples):
            for _ in range(GOAL_TRIES):
                q = np.where(open_, rng.uniform(self.lower, self.upper), self.goal)
                if self.task.is_valid(q.tolist(), self.k):
                    goals.addState(self.state(q))
                    break
        return goals if goals.hasStates() else None


class MotionValidator(ob.MotionValidator):
    """coplan's motion check (its step rule under the guard layer)."""

    def __init__(self, posed: Posed):
        super().__init__(posed.si)
        self.posed = posed

    def checkMotion(self, a, b, *rest):  # noqa: N802 (OMPL's name)
        p = self.posed
        return p.task.motion_valid(p.q(a), p.q(b), p.k)


def make_planner(name: str, si, range_m: float | None):
    if name.startswith("RRTConnect"):
        planner = og.RRTConnect(si)
        if range_m is not None:
            planner.setRange(range_m)
        return planner
    return getattr(og, name)(si)


def ompl_run(posed: Posed, planner_name: str, range_m, seed: int, time_limit: float) -> Run:
    task = posed.task
    task.reset_counts()
    started = time.perf_counter()
    rng = np.random.default_rng(seed)
    # PRM adds all goal states but the first from its solution thread, which
    # deadlocks on the interpreter's lock with the thread that grows the
    # roadmap: it gets one goal state.
    goal = posed.goal_of(rng, 1 if planner_name == "PRM" else GOAL_SAMPLES)
    if goal is None:
        return Run(False, task.check_count, task.motion_check_count, 0.0, note="no goal state")
    pdef = ob.ProblemDefinition(posed.si)
    pdef.addStartState(posed.state(posed.start))
    pdef.setGoal(goal)
    objective = ob.PathLengthOptimizationObjective(posed.si)
    objective.setCostThreshold(ob.Cost(math.inf))
    pdef.setOptimizationObjective(objective)
    planner = make_planner(planner_name, posed.si, range_m)
    planner.setProblemDefinition(pdef)
    planner.setup()
    remaining = time_limit - (time.perf_counter() - started)
    planner.solve(max(remaining, 0.0))
    if not pdef.hasExactSolution():
        return Run(False, task.check_count, task.motion_check_count,
                   time.perf_counter() - started, note="no exact solution")
    path = pdef.getSolutionPath()
    raw = path_rows(posed, path)
    simplifier = og.PathSimplifier(posed.si)
    simplifier.reduceVertices(path)
    simplifier.partialShortcutPath(path)
    rows = path_rows(posed, path)
    elapsed = time.perf_counter() - started
    run = Run(True, task.check_count, task.motion_check_count, elapsed,
              task.path_length(rows), task.path_length(raw))
    if not posed.time_independent and np.any(np.diff(np.asarray(rows)[:, -1]) < -1e-12):
        run.solved, run.note = False, "formal time runs backwards"
    return run


def path_rows(posed: Posed, path) -> list[list[float]]:
    return [posed.q(path.getState(i)) for i in range(path.getStateCount())]


def coplan_run(task: coplan.Task, seed: int, time_limit: float) -> tuple[Run, int | None]:
    started = time.perf_counter()
    plan = task.plan(seed=seed, max_checks=1_000_000, budget_s=max(time_limit, 60.0),
                     trajectory=False)
    elapsed = time.perf_counter() - started
    run = Run(plan["solved"], plan["validity_checks"], plan["motion_checks"], elapsed,
              plan["path_length_m"] if plan["solved"] else math.nan)
    return run, plan.get("state")


def tuned_range(posed: Posed, runs: int, time_limit: float) -> float:
    """The RRTConnect range of RANGE_FRACTIONS with the fewest median
    validity checks over `runs` runs (seeds 1000…)."""
    best, best_checks = None, math.inf
    default = 0.2 * posed.extent
    for fraction in RANGE_FRACTIONS:
        r = fraction * default
        results = [ompl_run(posed, "RRTConnect", r, 1000 + s, time_limit) for s in range(runs)]
        solved = [x.validity_checks for x in results if x.solved]
        # Unsolved runs count as infinitely expensive.
        checks = statistics.median(solved + [math.inf] * (len(results) - len(solved)))
        print(f"    tuning range {r:.4f}: {len(solved)}/{runs} solved, median checks {checks}",
              file=sys.stderr, flush=True)
        if checks < best_checks:
            best, best_checks = r, checks
    return best if best is not None else default


def bench_task(name: str, args) -> list[Row]:
    task = coplan.Task.load(str(ROOT / "tasks" / f"{name}.coplan"))
    rows = [Row(name, "coplan")]
    state = None
    for seed in range(args.runs):
        run, k = coplan_run(task, seed, args.time_limit)
        rows[0].runs.append(run)
        if seed == 0:
            state = k
    if state is None:
        print(f"{name}: coplan found no path at seed 0; no kinematic state to pose OMPL in",
              file=sys.stderr)
        return rows
    posed = Posed(task, state)
    print(f"{name}: {posed.n} free coordinates {posed.names}, state {state} "
          f"({task.kinematic_states[state]})", file=sys.stderr, flush=True)
    for planner in args.planners:
        range_m = None
        if planner == "RRTConnect (tuned range)":
            range_m = tuned_range(posed, args.tune_runs, args.time_limit)
        row = Row(name, planner, range_m=range_m)
        for seed in range(args.runs):
            row.runs.append(ompl_run(posed, planner, range_m, seed, args.time_limit))
            last = row.runs[-1]
            print(f"  {planner} seed {seed}: solved={last.solved} checks={last.validity_checks} "
                  f"t={last.time_s:.1f}s {last.note}", file=sys.stderr, flush=True)
        rows.append(row)
    return rows


def fmt(v: float, digits: int = 0) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if math.isinf(v):
        return "∞"
    return f"{v:,.{digits}f}".replace(",", " ")


def unsolved_checks(row: Row) -> float:
    values = [r.validity_checks for r in row.runs if not r.solved]
    return statistics.median(values) if values else math.nan


def per_solution(row: Row) -> float:
    """Validity checks of all runs per solved run: what a solution costs
    when a failed run is restarted."""
    solved = len(row.solved())
    return sum(r.validity_checks for r in row.runs) / solved if solved else math.inf


def table(rows: list[Row]) -> str:
    out = ["| task | planner | solved | median validity checks | median guard-layer checks "
           "| median time s | median path length m | validity checks of unsolved runs, median "
           "| validity checks per solution | ÷ coplan's |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    coplan_checks = {r.task: per_solution(r) for r in rows if r.planner == "coplan"}
    for r in rows:
        label = r.planner if r.range_m is None else f"{r.planner}, range {r.range_m:.3f}"
        cost = per_solution(r)
        ratio = cost / coplan_checks.get(r.task, math.nan)
        out.append(f"| {r.task} | {label} | {len(r.solved())}/{len(r.runs)} "
                   f"| {fmt(r.median('validity_checks'))} | {fmt(r.median('motion_checks'))} "
                   f"| {fmt(r.median('time_s'), 2)} | {fmt(r.median('path_length_m'), 3)} "
                   f"| {fmt(unsolved_checks(r))} | {fmt(cost)} | {fmt(ratio, 1)} |")
    return "\n".join(out)


def rows_from_json(path: Path) -> list[Row]:
    rows = []
    for r in json.loads(path.read_text()):
        runs = [Run(**x) for x in r.pop("runs")]
        rows.append(Row(runs=runs, **r))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="runs per task and planner (seeds 0…)")
    parser.add_argument("--time-limit", type=float, default=30.0, help="seconds per OMPL run")
    parser.add_argument("--tune-runs", type=int, default=3, help="runs per range when tuning")
    parser.add_argument("--tasks", nargs="+", default=TASKS, choices=TASKS)
    parser.add_argument("--planners", nargs="+", default=PLANNERS, choices=PLANNERS)
    parser.add_argument("--json", type=Path, help="also write every run to this file")
    parser.add_argument("--ompl-seed", type=int, default=1,
                        help="seed of OMPL's random numbers (its planners draw theirs from it)")
    parser.add_argument("--table-from", type=Path, metavar="JSON",
                        help="only print the table of the runs a --json run wrote")
    args = parser.parse_args()
    if args.table_from:
        print(table(rows_from_json(args.table_from)), flush=True)
        os._exit(0)
    ou.setLogLevel(ou.LOG_WARN)
    ou.RNG.setSeed(args.ompl_seed)
    rows: list[Row] = []
    for name in args.tasks:
        rows.extend(bench_task(name, args))
        print(table(rows), file=sys.stderr, flush=True)
    print(table(rows), flush=True)
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in rows], indent=1))
    sys.stdout.flush()
    sys.stderr.flush()
    # OMPL's nanobind module reports the objects Python still holds at exit.
    os._exit(0)


if __name__ == "__main__":
    sys.exit(main())
