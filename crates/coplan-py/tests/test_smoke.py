"""Smoke test of the `coplan` module on TRANSPORT (tasks/transport.coplan):
the space, the validity and motion checks on poses whose answer the cell
decides, and a plan whose trajectory starts at START and ends at GOAL."""

from pathlib import Path

import numpy as np
import pytest

import coplan

ROOT = Path(__file__).resolve().parents[3]
TRANSPORT = ROOT / "tasks" / "transport.coplan"
# The task's START and GOAL (mm, deg in the task; m, rad here).
START = np.array([0.094, -0.112, 1.027, 0.0, 0.0, 0.0])
GOAL = np.array([0.094, 0.900, 1.027, 0.0, 0.0, 0.0])
# The block's centre inside the cube `Würfel` that stands on the table.
INSIDE_CUBE = [0.094, 0.150, 0.0]


@pytest.fixture(scope="module")
def task():
    return coplan.Task.load(str(TRANSPORT))


def free_state(task):
    """The first planner state in which START is free."""
    start = task.space["start"]
    return next(k for k in range(len(task.kinematic_states)) if task.is_valid(start, k))


def test_space_is_the_free_dof_of_the_value_constraints(task):
    space = task.space
    assert space["names"] == ["TX", "TY", "RZ"]
    assert space["time_independent"]
    assert space["fixed"] == pytest.approx({"TZ": 1.027, "RX": 0.0, "RY": 0.0})
    np.testing.assert_allclose(space["start"], START[[0, 1, 5]], atol=1e-12)
    np.testing.assert_allclose(space["goal"], GOAL[[0, 1, 5]], atol=1e-12)
    assert np.all(space["lower"] <= space["start"]) and np.all(space["start"] <= space["upper"])
    assert task.guard_distance == pytest.approx(0.010)
    assert len(task.kinematic_states) == 64


def test_checks_answer_as_the_cell_says_and_are_counted(task):
    task.reset_counts()
    k = free_state(task)
    assert task.check_count == k + 1
    assert task.why_invalid(task.space["start"], k) is None
    assert task.why_invalid(INSIDE_CUBE, k)
    # Inside the cube the block is free in no kinematic state.
    states = len(task.kinematic_states)
    assert not any(task.is_valid(INSIDE_CUBE, j) for j in range(states))
    assert task.check_count == k + 1 + states
    start = task.space["start"]
    # 5 mm along x: one guard-layer step; straight to GOAL: through the cube.
    assert task.motion_valid(start, start + [0.005, 0.0, 0.0], k)
    assert not task.motion_valid(start, task.space["goal"], k)
    assert task.motion_check_count > 0
    task.reset_counts()
    assert task.check_count == 0 and task.motion_check_count == 0
    with pytest.raises(ValueError):
        task.is_valid([0.0, 0.0], k)
    with pytest.raises(IndexError):
        task.is_valid(start, 64)


def test_plan_gives_a_trajectory_from_start_to_goal(task):
    plan = task.plan(seed=0)
    assert plan["solved"], plan
    assert plan["validity_checks"] > 0
    path = plan["path"]
    assert path.shape[1] == 3
    np.testing.assert_allclose(path[0], task.space["start"], atol=1e-9)
    np.testing.assert_allclose(path[-1], task.space["goal"], atol=1e-9)
    assert plan["path_length_m"] == pytest.approx(task.path_length(path.tolist()), rel=1e-9)

    trajectory = plan["trajectory"]
    time, positions = trajectory["time"], trajectory["positions"]
    assert positions.shape == (len(time), 12)  # samples × (6 + 6 joints)
    assert trajectory["velocities"].shape == positions.shape
    assert len(time) > 10 and time[0] == 0.0 and np.all(np.diff(time) > 0)
    for arm, joints in enumerate((positions[:, :6], positions[:, 6:])):
        # Both arms hold the block at START first and at GOAL last (the
        # time scaling keeps the ends; 0.1 mm is verify's chain tolerance).
        np.testing.assert_allclose(task.object_pose(joints[0], 0.0, arm), START, atol=1e-4)
        np.testing.assert_allclose(task.object_pose(joints[-1], 1.0, arm), GOAL, atol=1e-4)


def test_a_broken_task_raises_with_its_diagnostics(tmp_path):
    broken = tmp_path / "broken.coplan"
    broken.write_text("TASK: T\nGRAPH:\n  X : -> \n")
    with pytest.raises(coplan.TaskError, match="broken.coplan"):
        coplan.Task.load(str(broken))
