#!/usr/bin/env python3
"""The equations of motion of the PUMA 560 in dhomega and in the plain Lagrangian a user
writes with SymPy or SymEngine, side by side in one run.

The user's route (what a paper's appendix or a course does): the full 4x4 transforms
T_0i = A_1 ... A_i, the centres of mass p_ci = T_0i [c_i; 1], their Jacobians by
differentiation in q, the angular Jacobians from the z axes, M = sum m J_v^T J_v +
J_w^T R I R^T J_w, C from the Christoffel symbols of M, G from the gradient of V, and
tau = M qdd + C qd + G, every entry expanded (no trigonometric simplification: that alone
takes SymPy hours). dhomega's closed form is the same model, expanded and reduced by
sin^2 + cos^2 = 1.

Workloads: the PUMA 560 with symbolic inertial parameters (m, c, I about the centre of mass:
10 per link, plus g), and with Robotics Toolbox's numbers; the 7-axis Franka Emika Panda (its
modified DH table, mechanisms/franka-panda.toml) with symbolic parameters (`--arms`). Each tool runs in its own child
process, timed around the derivation; the median of --repeats runs is reported. dhomega is
timed as a whole process (`derive --dynamics`, printing to /dev/null) and by `--stats`.

Usage: python dynamics.py [--repeats 3] [--tools symengine,sympy] [--timeout 600] [--arms puma,panda]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# The PUMA 560 of mechanisms/puma560.toml: alpha (quarter turns), a, d; and Robotics
# Toolbox's masses, centres of mass and inertias about them (Ixx, Iyy, Izz; no products).
DH = [(1, "0", "0"), (0, "0.4318", "0"), (-1, "0.0203", "0.15005"), (1, "0", "0.4318"), (-1, "0", "0"), (0, "0", "0")]
MASS = ["0", "17.4", "4.8", "0.82", "0.34", "0.09"]
COM = [("0", "0", "0"), ("-0.3638", "0.006", "0.2275"), ("-0.0203", "-0.0141", "0.070"),
       ("0", "0.019", "0"), ("0", "0", "0"), ("0", "0", "0.032")]
# The Panda's modified DH rows (alpha_{i-1} in quarter turns, a_{i-1}, d_i).
PANDA = [(0, "0", "0.333"), (-1, "0", "0"), (1, "0", "0.316"), (1, "0.0825", "0"), (-1, "-0.0825", "0.384"),
         (1, "0", "0"), (1, "0.088", "0")]
INERTIA = [("0", "0.35", "0"), ("0.13", "0.524", "0.539"), ("0.066", "0.086", "0.0125"),
           ("1.8e-3", "1.3e-3", "1.8e-3"), ("0.3e-3", "0.4e-3", "0.3e-3"), ("0.15e-3", "0.15e-3", "0.04e-3")]


def lagrangian(tool, numeric, arm="puma"):
    """The user's Lagrangian; returns (seconds, terms of tau)."""
    from fractions import Fraction
    if tool == "sympy":
        import sympy as lib
        from sympy import Matrix, eye
    else:
        import symengine as lib
        from symengine import Matrix, eye
    num = lambda s: lib.Rational(Fraction(s).numerator, Fraction(s).denominator)
    rows = DH if arm == "puma" else PANDA
    n = len(rows)
    q = lib.symbols(" ".join(f"q{i}" for i in range(1, n + 1)))
    qd = lib.symbols(" ".join(f"qd{i}" for i in range(1, n + 1)))
    qdd = lib.symbols(" ".join(f"qdd{i}" for i in range(1, n + 1)))
    g = num("9.81") if numeric else lib.Symbol("g")
    start = time.perf_counter()
    T = eye(4)
    frames = [T]
    for i, (k, a, d) in enumerate(rows):
        s, c = lib.sin(q[i]), lib.cos(q[i])
        sa, ca = (0, 1, 0, -1)[k % 4], (1, 0, -1, 0)[k % 4]
        a, d = num(a), num(d)
        if arm == "puma":
            A = Matrix([[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s], [0, sa, ca, d], [0, 0, 0, 1]])
        else:
            # Craig's A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d).
            A = Matrix([[c, -s, 0, a], [s * ca, c * ca, -sa, -sa * d], [s * sa, c * sa, ca, ca * d], [0, 0, 0, 1]])
        T = (T * A).applyfunc(lib.expand)
        frames.append(T)
    M = lib.zeros(n, n)
    V = 0
    for i in range(1, n + 1):
        if numeric:
            m = num(MASS[i - 1])
            c = [num(x) for x in COM[i - 1]]
            ixx, iyy, izz = (num(x) for x in INERTIA[i - 1])
            I = Matrix([[ixx, 0, 0], [0, iyy, 0], [0, 0, izz]])
        else:
            m = lib.Symbol(f"m{i}")
            c = [lib.Symbol(f"{x}c{i}") for x in "xyz"]
            names = ["xx", "yy", "zz", "xy", "xz", "yz"]
            Ii = {k: lib.Symbol(f"I{k}{i}") for k in names}
            I = Matrix([[Ii["xx"], Ii["xy"], Ii["xz"]], [Ii["xy"], Ii["yy"], Ii["yz"]], [Ii["xz"], Ii["yz"], Ii["zz"]]])
        Ti = frames[i]
        pc = [lib.expand(Ti[r, 0] * c[0] + Ti[r, 1] * c[1] + Ti[r, 2] * c[2] + Ti[r, 3]) for r in range(3)]
        Jv = Matrix([[lib.diff(pc[r], q[j]) if j < i else 0 for j in range(n)] for r in range(3)])
        Jw = Matrix([[frames[j][r, 2] if j < i else 0 for j in range(n)] for r in range(3)])
        R = Ti[:3, :3]
        Ib = (R * I * R.T).applyfunc(lib.expand)
        M = M + m * (Jv.T * Jv) + Jw.T * Ib * Jw
        V = V + m * g * pc[2]
    M = M.applyfunc(lib.expand)
    G = [lib.expand(lib.diff(V, q[k])) for k in range(n)]
    dM = [[[lib.diff(M[j, k], q[i]) for k in range(n)] for j in range(n)] for i in range(n)]
    Cqd = []
    for k in range(n):
        acc = 0
        for j in range(n):
            for i in range(n):
                acc += (dM[i][k][j] + dM[j][k][i] - dM[k][i][j]) * qd[i] * qd[j] / 2
        Cqd.append(lib.expand(acc))
    tau = [lib.expand(sum(M[k, j] * qdd[j] for j in range(n)) + Cqd[k] + G[k]) for k in range(n)]
    seconds = time.perf_counter() - start
    terms = sum(len(t.args) if t.is_Add else 1 for t in tau)
    return seconds, terms


def child(tool, numeric, timeout, arm="puma"):
    code = (
        "import json, sys; sys.path.insert(0, %r); import dynamics; "
        "print(json.dumps(dynamics.lagrangian(%r, %r, %r)))" % (HERE, tool, numeric, arm)
    )
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        sys.stderr.write(out.stderr)
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def dhomega(binary, numeric, repeats, arm="puma"):
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        shipped = "puma560.toml" if arm == "puma" else "franka-panda.toml"
        text = open(os.path.join(ROOT, "mechanisms", shipped)).read()
        if not numeric:
            # Strip the inertial data: dhomega then gives every link m, c and I as symbols.
            keep = [l for l in text.splitlines() if not l.startswith(("mass", "com", "inertia", "gravity"))]
            text = "\n".join(keep) + "\n"
        f.write(text)
        path = f.name
    whole, stats = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        out = subprocess.run([binary, "derive", path, "--dynamics", "--stats"], capture_output=True, text=True)
        whole.append(time.perf_counter() - start)
        line = out.stderr.strip()
        stats.append(float(line.split("derived in ")[1].split()[0]))
    os.unlink(path)
    return statistics.median(whole), statistics.median(stats)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--tools", default="symengine,sympy")
    p.add_argument("--timeout", type=float, default=600)
    p.add_argument("--arms", default="puma")
    p.add_argument("--dhomega", default=os.path.join(ROOT, "target", "release", "dhomega"))
    args = p.parse_args()
    print("| workload | dhomega (whole process) | dhomega (--stats) | " + " | ".join(args.tools.split(",")) + " |")
    print("|---|---|---|" + "---|" * len(args.tools.split(",")))
    workloads = []
    for arm in args.arms.split(","):
        # The 7-axis arm is the symbolic workload only.
        workloads += [(arm, False), (arm, True)] if arm == "puma" else [(arm, False)]
    for arm, numeric in workloads:
        whole, derived = dhomega(args.dhomega, numeric, max(args.repeats, 5), arm)
        cells = []
        for tool in args.tools.split(","):
            runs = []
            for _ in range(args.repeats):
                r = child(tool, numeric, args.timeout, arm)
                if r is None:
                    runs = None
                    break
                runs.append(r)
            if runs is None:
                cells.append(f"over {args.timeout:.0f} s")
            else:
                t = statistics.median(r[0] for r in runs)
                cells.append(f"{t:.2f} s ({t / whole:.0f}×, τ {runs[0][1]} terms unreduced)")
        arm_name = "PUMA 560" if arm == "puma" else "Panda (7 axes)"
        name = f"{arm_name}, numeric parameters" if numeric else f"{arm_name}, symbolic (10 per link + g)"
        print(f"| {name} | {whole * 1000:.1f} ms | {derived * 1000:.1f} ms | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
