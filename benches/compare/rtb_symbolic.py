#!/usr/bin/env python3
"""Robotics Toolbox for Python's symbolic mode on the PUMA 560: `Puma560(symbolic=True)`
(symbolic joint variables, the toolbox's own numeric masses and inertias) and `rne` with SymPy
symbols for q, qd, qdd, then every entry of tau expanded, as dhomega's closed form is.

Compare with `dhomega derive puma560 --dynamics` (the same model, its drive train included:
the toolbox's rne adds its motor inertia Jm G^2 on the diagonal, and its friction when numeric).

Usage: python rtb_symbolic.py   (pip install roboticstoolbox-python sympy)
"""
import time

import roboticstoolbox as rtb
import sympy

start = time.perf_counter()
p560 = rtb.models.DH.Puma560(symbolic=True)
q = sympy.symbols("q1:7")
qd = sympy.symbols("qd1:7")
qdd = sympy.symbols("qdd1:7")
tau = p560.rne(q, qd, qdd, gravity=[0, 0, 9.81])
built = time.perf_counter() - start
tau = [sympy.expand(t) for t in tau]
total = time.perf_counter() - start
terms = sum(len(t.args) if t.is_Add else 1 for t in tau)
print(f"rne {built:.1f} s, expanded {total:.1f} s, tau {terms} terms unreduced", flush=True)
