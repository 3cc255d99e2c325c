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
timed as a whole process (`derive --dynamics`, its output written to /dev/null; the median of at
least 21 runs) and by `--stats`, and as a whole process with `--no-compact` (every entry fully
expanded, as the other tools give it).

Tools: sympy and symengine (the Lagrangian above); sympy-ne and symengine-ne (the recursive
Newton-Euler algorithm on their matrices, tau expanded, M, C qd and G read off it); skidy (its
closed-form inverse dynamics from body-fixed screws, unsimplified and unexpanded, as it comes).
On the PUMA every tool's tau is also evaluated at one configuration (with Robotics Toolbox's
numbers for any symbol) and compared with `dhomega eval`: the script exits with 1 if one differs.

Usage: python dynamics.py [--repeats 3] [--tools symengine,sympy,sympy-ne,symengine-ne,skidy] [--timeout 600] [--arms puma,panda]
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
    q, qd, qdd = symbols(lib, n)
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
        m, c, I = link_data(lib, num, numeric, i)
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
    return seconds, terms, check(lib, tau, q, qd, qdd, numeric, arm)


# The configuration at which every tool's tau is compared with `dhomega eval` (PUMA only: the
# script holds no inertial numbers for the Panda).
Q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
QD = [0.3, -0.2, 0.5, 0.1, -0.4, 0.2]
QDD = [0.5, -0.5, 0.25, 0.1, 0.2, -0.3]


def check(lib, tau, q, qd, qdd, numeric, arm):
    """tau at Q, QD, QDD with Robotics Toolbox's numbers substituted for any symbol."""
    if arm != "puma":
        return None
    values = {}
    for i in range(6):
        values[q[i]] = Q[i]
        values[qd[i]] = QD[i]
        values[qdd[i]] = QDD[i]
    if not numeric:
        values[lib.Symbol("g")] = 9.81
        for i in range(1, 7):
            values[lib.Symbol(f"m{i}")] = float(MASS[i - 1])
            for x, v in zip("xyz", COM[i - 1]):
                values[lib.Symbol(f"{x}c{i}")] = float(v)
            for k, v in zip(["xx", "yy", "zz"], INERTIA[i - 1]):
                values[lib.Symbol(f"I{k}{i}")] = float(v)
            for k in ["xy", "xz", "yz"]:
                values[lib.Symbol(f"I{k}{i}")] = 0.0
    return [float(lib.sympify(t).subs(values)) for t in tau]


def symbols(lib, n):
    q = lib.symbols(" ".join(f"q{i}" for i in range(1, n + 1)))
    qd = lib.symbols(" ".join(f"qd{i}" for i in range(1, n + 1)))
    qdd = lib.symbols(" ".join(f"qdd{i}" for i in range(1, n + 1)))
    return q, qd, qdd


def link_data(lib, num, numeric, i):
    """m, c and I about c of link i (1-based), numbers or the symbols check() knows."""
    from_lib = lib.Matrix
    if numeric:
        m = num(MASS[i - 1])
        c = [num(x) for x in COM[i - 1]]
        ixx, iyy, izz = (num(x) for x in INERTIA[i - 1])
        return m, c, from_lib([[ixx, 0, 0], [0, iyy, 0], [0, 0, izz]])
    m = lib.Symbol(f"m{i}")
    c = [lib.Symbol(f"{x}c{i}") for x in "xyz"]
    k = {k: lib.Symbol(f"I{k}{i}") for k in ["xx", "yy", "zz", "xy", "xz", "yz"]}
    return m, c, from_lib([[k["xx"], k["xy"], k["xz"]], [k["xy"], k["yy"], k["yz"]], [k["xz"], k["yz"], k["zz"]]])


def split(lib, tau, qd, qdd):
    """M, C qd and G read off the expanded tau (it is linear in qdd, quadratic in qd)."""
    n = len(tau)
    zero = {x: 0 for x in list(qd) + list(qdd)}
    G = [lib.expand(lib.sympify(t).subs(zero)) for t in tau]
    M = [[lib.expand(lib.diff(t, qdd[j])) for j in range(n)] for t in tau]
    Cqd = [lib.expand(lib.sympify(t).subs({x: 0 for x in qdd}) - G[k]) for k, t in enumerate(tau)]
    return M, Cqd, G


def newton_euler(tool, numeric, arm="puma"):
    """The recursive Newton-Euler algorithm as a user writes it on SymPy (or SymEngine)
    matrices, in each link's frame (Craig's 6.45-6.53), then tau expanded and M, C qd and G
    read off it; returns (seconds, terms of tau, tau at the check point)."""
    from fractions import Fraction
    if tool == "sympy-ne":
        import sympy as lib
    else:
        import symengine as lib
    Matrix = lib.Matrix
    num = lambda s: lib.Rational(Fraction(s).numerator, Fraction(s).denominator)
    rows = DH if arm == "puma" else PANDA
    n = len(rows)
    q, qd, qdd = symbols(lib, n)
    g = num("9.81") if numeric else lib.Symbol("g")
    cross = lambda a, b: Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    z = Matrix([0, 0, 1])
    start = time.perf_counter()
    R, P = [], []  # R_i: frame i in frame i-1; P_i: origin O_i in frame i-1
    for i, (k, a, d) in enumerate(rows):
        s, c = lib.sin(q[i]), lib.cos(q[i])
        sa, ca = (0, 1, 0, -1)[k % 4], (1, 0, -1, 0)[k % 4]
        a, d = num(a), num(d)
        if arm == "puma":
            R.append(Matrix([[c, -s * ca, s * sa], [s, c * ca, -c * sa], [0, sa, ca]]))
            P.append(Matrix([a * c, a * s, d]))
        else:
            R.append(Matrix([[c, -s, 0], [s * ca, c * ca, -sa], [s * sa, c * sa, ca]]))
            P.append(Matrix([a, -sa * d, ca * d]))
    w, wd, acc = Matrix([0, 0, 0]), Matrix([0, 0, 0]), Matrix([0, 0, g])
    F, N, C = [], [], []
    for i in range(n):
        Rt = R[i].T
        m, c, I = link_data(lib, num, numeric, i + 1)
        c = Matrix(c)
        if arm == "puma":
            # Joint i turns about z_{i-1}; O_i is fixed in link i.
            w_new = Rt * (w + z * qd[i])
            wd_new = Rt * (wd + z * qdd[i] + cross(w, z * qd[i]))
            p = Rt * P[i]
            acc = Rt * acc + cross(wd_new, p) + cross(w_new, cross(w_new, p))
        else:
            # Craig: O_i is fixed in link i-1, joint i turns about z_i.
            acc = Rt * (acc + cross(wd, P[i]) + cross(w, cross(w, P[i])))
            w_new = Rt * w + z * qd[i]
            wd_new = Rt * wd + z * qdd[i] + cross(Rt * w, z * qd[i])
        w, wd = w_new, wd_new
        ac = acc + cross(wd, c) + cross(w, cross(w, c))
        F.append(m * ac)
        N.append(I * wd + cross(w, I * w))
        C.append(c)
    f, nm = Matrix([0, 0, 0]), Matrix([0, 0, 0])
    tau = [0] * n
    for i in reversed(range(n)):
        if i + 1 < n:
            fr = R[i + 1] * f
            nr = R[i + 1] * nm + cross(P[i + 1], fr)
        else:
            fr, nr = Matrix([0, 0, 0]), Matrix([0, 0, 0])
        f = F[i] + fr
        nm = N[i] + cross(C[i], F[i]) + nr
        if arm == "puma":
            u = R[i].T * z
            tau[i] = (u.T * (nm + cross(R[i].T * P[i], f)))[0]
        else:
            tau[i] = nm[2]
    tau = [lib.expand(t) for t in tau]
    split(lib, tau, qd, qdd)
    seconds = time.perf_counter() - start
    terms = sum(len(t.args) if t.is_Add else 1 for t in tau)
    return seconds, terms, check(lib, tau, q, qd, qdd, numeric, arm)


def skidy_dynamics(numeric, arm="puma"):
    """skidy's closed-form inverse dynamics (body-fixed screws, SymPy), unsimplified as the
    issue measured it; returns (seconds, terms of tau unexpanded, tau at the check point). With
    symbolic parameters skidy also derives the regressor, which is part of its run."""
    import sympy
    from skidy import SymbolicKinDyn, mass_matrix_mixed_data, transformation_matrix, SO3Exp
    # Floats, as a user writes them: with exact numbers skidy also derives a regressor by
    # substitution, which it skips for floating-point parameters.
    num = lambda s: sympy.Float(s) if "." in s else sympy.Integer(int(s))
    rows = DH if arm == "puma" else PANDA
    n = len(rows)
    q, qd, qdd = (sympy.Matrix(v) for v in symbols(sympy, n))
    g = num("9.81") if numeric else sympy.Symbol("g")
    B, X, Mb = [], [], []
    for i, (k, a, d) in enumerate(rows):
        sa, ca = (0, 1, 0, -1)[k % 4], (1, 0, -1, 0)[k % 4]
        a, d = num(a), num(d)
        if arm == "puma":
            # Body i's frame is DH frame i; its joint turns about z_{i-1}, which in frame i
            # is [0, sa, ca] through O_{i-1} = -[a, d sa, d ca].
            rot = sympy.Matrix([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
            B.append(transformation_matrix(rot, [a, 0, d]))
            e = sympy.Matrix([0, sa, ca])
            y = -sympy.Matrix([a, d * sa, d * ca])
            X.append(sympy.Matrix([e, y.cross(e)]))
        else:
            rot = sympy.Matrix([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
            B.append(transformation_matrix(rot, [a, -sa * d, ca * d]))
            X.append(sympy.Matrix([0, 0, 1, 0, 0, 0]))
        m, c, I = link_data(sympy, num, numeric, i + 1)
        Mb.append(mass_matrix_mixed_data(m, I, sympy.Matrix(c), frame="com"))
    skd = SymbolicKinDyn(gravity_vector=sympy.Matrix([0, 0, -g]), ee=transformation_matrix(),
                         body_ref_config=B, joint_screw_coord=X, config_representation="body_fixed", Mb=Mb)
    start = time.perf_counter()
    tau = skd.closed_form_inv_dyn_body_fixed(q, qd, qdd, simplify=False, cse=False, parallel=False)
    seconds = time.perf_counter() - start
    tau = list(tau)
    terms = sum(len(t.args) if t.is_Add else 1 for t in tau)
    return seconds, terms, check(sympy, tau, q, qd, qdd, numeric, arm)


def run(tool, numeric, arm):
    if tool in ("sympy", "symengine"):
        return lagrangian(tool, numeric, arm)
    if tool in ("sympy-ne", "symengine-ne"):
        return newton_euler(tool, numeric, arm)
    if tool == "skidy":
        return skidy_dynamics(numeric, arm)
    raise SystemExit(f"unknown tool {tool}")


def reference(binary):
    """dhomega's tau for the PUMA 560 at the check point."""
    # The rigid bodies, as the other tools derive them (the shipped file's drive train aside).
    args = [binary, "eval", "puma560", "--dynamics", "--no-drive-train", "--format", "json"]
    args += ["--theta", ",".join(map(str, Q)), "--rate", ",".join(map(str, QD)), "--accel", ",".join(map(str, QDD))]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)["tau"]


def child(tool, numeric, timeout, arm="puma"):
    code = (
        "import json, sys; sys.path.insert(0, %r); import dynamics; "
        "print(json.dumps(dynamics.run(%r, %r, %r)))" % (HERE, tool, numeric, arm)
    )
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        sys.stderr.write(out.stderr)
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def dhomega(binary, numeric, repeats, arm="puma", extra=()):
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
        # The whole process, its output written to /dev/null: reading it through a pipe
        # would time this script's decoding of a few megabytes too.
        start = time.perf_counter()
        out = subprocess.run([binary, "derive", path, "--dynamics", "--no-drive-train", "--stats", *extra],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=True)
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
    print("| workload | dhomega (whole process) | dhomega (--stats) | dhomega --no-compact (whole process) | " + " | ".join(args.tools.split(",")) + " |")
    print("|---|---|---|---|" + "---|" * len(args.tools.split(",")))
    workloads = []
    for arm in args.arms.split(","):
        # The 7-axis arm is the symbolic workload only.
        workloads += [(arm, False), (arm, True)] if arm == "puma" else [(arm, False)]
    wrong = []
    for arm, numeric in workloads:
        whole, derived = dhomega(args.dhomega, numeric, max(args.repeats, 21), arm)
        # Every entry fully expanded, as the other tools give it (no angle sums).
        expanded, _ = dhomega(args.dhomega, numeric, max(args.repeats, 21), arm, ["--no-compact"])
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
                agrees = ""
                if runs[0][2] is not None:
                    want = reference(args.dhomega)
                    err = max(abs(a - b) for a, b in zip(runs[0][2], want))
                    agrees = ", τ agrees with dhomega eval" if err < 1e-9 * (1 + max(map(abs, want))) else ""
                    if not agrees:
                        wrong.append(f"{tool} on {arm}: τ differs from dhomega eval by {err:.3g}")
                form = "unexpanded" if tool == "skidy" else "unreduced"
                cells.append(f"{t:.2f} s ({t / whole:.0f}×, {t / expanded:.0f}× --no-compact; τ {runs[0][1]} terms {form}{agrees})")
        arm_name = "PUMA 560" if arm == "puma" else "Panda (7 axes)"
        name = f"{arm_name}, numeric parameters" if numeric else f"{arm_name}, symbolic (10 per link + g)"
        print(f"| {name} | {whole * 1000:.1f} ms | {derived * 1000:.1f} ms | {expanded * 1000:.1f} ms | " + " | ".join(cells) + " |", flush=True)
    for w in wrong:
        print(w, file=sys.stderr)
    sys.exit(1 if wrong else 0)


if __name__ == "__main__":
    main()
