#!/usr/bin/env python3
"""Operation counts of the generated inverse dynamics beside SymPy's common-subexpression
elimination of the same closed-form tau.

dhomega's nested form (`dhomega ops FILE --dynamics`) is counted by dhomega itself; SymPy gets
dhomega's own expanded tau (`derive --dynamics --format json --no-compact`, every term read
exactly from the JSON), runs `sympy.cse` on the n entries together, and its operations are
counted the same way: a product of k factors is k - 1 multiplications, x**k is k - 1, a
coefficient other than +-1 one more; a sum of k terms is k - 1 additions (subtractions too).

Usage: python cse_ops.py [FILE ...] (default: the PUMA 560 with symbolic inertial parameters)
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import sympy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BIN = os.path.join(ROOT, "target", "release", "dhomega")


def symbolic_puma():
    text = open(os.path.join(ROOT, "mechanisms", "puma560.toml")).read()
    keep = [l for l in text.splitlines() if not l.startswith(("mass", "com", "inertia", "gravity"))]
    f = tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False)
    f.write("\n".join(keep) + "\n")
    f.close()
    return f.name


def factor(f, cache):
    key = (f["fn"], f.get("arg"), f.get("joint"))
    if key not in cache:
        fn = f["fn"]
        if fn in ("sin", "cos"):
            cache[key] = getattr(sympy, fn)(sympy.Symbol(f["arg"]))
        else:
            cache[key] = sympy.Symbol(f"{fn}_{f.get('arg', f.get('joint'))}")
    return cache[key] ** f["pow"]


def tau_of(path):
    out = subprocess.run([BIN, "derive", path, "--dynamics", "--no-drive-train", "--format", "json", "--no-compact"],
                         capture_output=True, text=True, check=True)
    doc = json.loads(out.stdout)
    section = next(s for s in doc["sections"] if s["key"] == "torque")
    cache = {}
    taus = []
    for entry in section["entries"]:
        terms = []
        for t in entry["value"]["terms"]:
            coef = sympy.Rational(t["coef"])
            terms.append(sympy.Mul(coef, *[factor(f, cache) for f in t["factors"]]))
        taus.append(sympy.Add(*terms))
    return taus


def count(expr, tally):
    """Multiplications and additions of one expression tree."""
    if expr.is_Add:
        tally[1] += len(expr.args) - 1
        for a in expr.args:
            count(a, tally)
    elif expr.is_Mul:
        args = expr.args
        coef = [a for a in args if a.is_Number]
        rest = [a for a in args if not a.is_Number]
        tally[0] += max(len(rest) - 1, 0) + (1 if coef and abs(coef[0]) != 1 else 0)
        for a in rest:
            count(a, tally)
    elif expr.is_Pow and expr.exp.is_Integer and expr.exp > 1:
        tally[0] += int(expr.exp) - 1
        count(expr.base, tally)
    elif expr.args:
        for a in expr.args:
            count(a, tally)


def main():
    paths = sys.argv[1:] or [symbolic_puma()]
    print("| mechanism | dhomega nested inverse_dynamics (mul / add) | SymPy cse of tau (mul / add) | cse time |")
    print("|---|---|---|---|")
    for path in paths:
        ops = json.loads(subprocess.run([BIN, "ops", path, "--dynamics", "--format", "json"],
                                        capture_output=True, text=True, check=True).stdout)
        mul = sum(l["nested"]["mul"] for l in ops["inverse_dynamics"])
        add = sum(l["nested"]["add"] for l in ops["inverse_dynamics"])
        taus = tau_of(path)
        start = time.perf_counter()
        replacements, reduced = sympy.cse(taus)
        seconds = time.perf_counter() - start
        tally = [0, 0]
        for _, e in replacements:
            count(e, tally)
        for e in reduced:
            count(e, tally)
        print(f"| {ops['mechanism']} | {mul} / {add} | {tally[0]} / {tally[1]} | {seconds:.1f} s |", flush=True)


if __name__ == "__main__":
    main()
