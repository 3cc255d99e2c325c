#!/usr/bin/env python3
"""dhomega's PUMA 560 dynamics against Robotics Toolbox for Python's, at random configurations.

The toolbox's Puma560, motor inertia, viscous and Coulomb friction included, is the model
mechanisms/puma560.toml ships (its [link.motor] tables are the toolbox's Jm, G, B and Tc; the
toolbox's base offset d1 = 0.672 moves no joint torque). For each configuration this compares
`dhomega eval puma560 --dynamics` (τ and M from the nested programs) with the toolbox's rne and
inertia; a third of the joints are at rest, where Coulomb friction is 0 in both.

Usage: python rtb_check.py [--samples 20] [--dhomega PATH]
Needs: pip install roboticstoolbox-python
"""
import argparse
import os
import subprocess
import sys

import numpy as np
import roboticstoolbox as rtb

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def numbers(line):
    return [float(x.replace("\u2212", "-")) for x in line.split("[", 1)[1].rstrip("];").split(", ")]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--samples", type=int, default=20)
    p.add_argument("--dhomega", default=os.path.join(ROOT, "target", "release", "dhomega"))
    args = p.parse_args()
    robot = rtb.models.DH.Puma560()
    rng = np.random.default_rng(2001)
    worst_tau = worst_m = 0.0
    for _ in range(args.samples):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 6), rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
        qd[rng.integers(0, 6, 2)] = 0.0
        fmt = lambda v: ",".join(repr(float(x)) for x in v)
        out = subprocess.run(
            [args.dhomega, "eval", "puma560", "--dynamics", "--theta", fmt(q), "--rate", fmt(qd), "--accel", fmt(qdd)],
            capture_output=True, text=True, check=True,
        ).stdout.splitlines()
        tau = np.array(numbers(out[0]))
        rows = [line for line in out if line.startswith("M") or line.startswith(" ")]
        m = np.array([numbers(line) if line.startswith("M") else numbers("[" + line.strip()) for line in rows])
        worst_tau = max(worst_tau, np.max(np.abs(tau - robot.rne(q, qd, qdd))))
        worst_m = max(worst_m, np.max(np.abs(m - robot.inertia(q))))
    print(f"{args.samples} configurations: max |τ_dhomega − τ_toolbox| = {worst_tau:.2e} N m, max |M_dhomega − M_toolbox| = {worst_m:.2e} kg m²")
    sys.exit(0 if worst_tau < 1e-9 and worst_m < 1e-9 else 1)


if __name__ == "__main__":
    main()
