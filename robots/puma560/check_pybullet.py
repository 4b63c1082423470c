#!/usr/bin/env python3
"""Loads puma560.urdf in pybullet and compares its forward kinematics with
coplan-robot's at the joint vectors of the `fk_table` example.

    pip install pybullet
    python3 robots/puma560/check_pybullet.py            # runs the cargo example
    python3 robots/puma560/check_pybullet.py table.txt  # or reads its output

Exits non-zero when a link frame differs by more than 1e-6 m or 1e-6 rad:
pybullet reports link states in single precision (about 1e-8 m), so a
tighter bound would test pybullet's rounding, not the model.
Not part of the default test run (it needs pybullet).
"""

import math
import os
import subprocess
import sys

import pybullet as p

HERE = os.path.dirname(os.path.abspath(__file__))
URDF = os.path.join(HERE, "puma560.urdf")
TOL = 1e-6


def coplan_table(argv):
    if len(argv) > 1:
        with open(argv[1], encoding="utf-8") as f:
            return f.read()
    root = os.path.abspath(os.path.join(HERE, "..", ".."))
    return subprocess.run(
        ["cargo", "run", "-q", "-p", "coplan-robot", "--example", "fk_table", "--", URDF],
        cwd=root, check=True, capture_output=True, text=True,
    ).stdout


def quat_angle(a, b):
    """Rotation angle of a^-1 b for quaternions (x, y, z, w), well conditioned
    near zero."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    # conj(a) * b
    w = aw * bw + ax * bx + ay * by + az * bz
    x = aw * bx - ax * bw - ay * bz + az * by
    y = aw * by + ax * bz - ay * bw - az * bx
    z = aw * bz - ax * by + ay * bx - az * bw
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def main(argv):
    rows = [line.split() for line in coplan_table(argv).splitlines() if line.strip()]
    client = p.connect(p.DIRECT)
    robot = p.loadURDF(URDF, useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)
    joints = {}
    links = {p.getBodyInfo(robot)[0].decode(): -1}
    for j in range(p.getNumJoints(robot)):
        info = p.getJointInfo(robot, j)
        joints[info[1].decode()] = j
        links[info[12].decode()] = j
    names = [f"joint_{i}" for i in range(1, 7)]
    worst_p = worst_r = 0.0
    count = 0
    for row in rows:
        q = [float(v) for v in row[:6]]
        link = row[6]
        pos = [float(v) for v in row[7:10]]
        quat = [float(v) for v in row[10:14]]
        for name, value in zip(names, q):
            p.resetJointState(robot, joints[name], value)
        index = links[link]
        if index == -1:
            bpos, bquat = p.getBasePositionAndOrientation(robot)
        else:
            state = p.getLinkState(robot, index, computeForwardKinematics=True)
            bpos, bquat = state[4], state[5]
        dp = math.dist(pos, bpos)
        dr = quat_angle(quat, bquat)
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
        count += 1
        if dp > TOL or dr > TOL:
            print(f"MISMATCH q={q} link={link}: coplan {pos} {quat}, pybullet {bpos} {bquat}")
    p.disconnect(client)
    print(f"pybullet {p.getAPIVersion()}: {count} link frames at {count // 8} joint vectors, "
          f"max position difference {worst_p:.3e} m, max rotation difference {worst_r:.3e} rad")
    return 0 if worst_p <= TOL and worst_r <= TOL else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
