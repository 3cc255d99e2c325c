"""Perturb every inertial number (mass, com, inertia, gravity) of a mechanism file in its
15th significant digit, printing 17 significant digits: CAD-precision data."""
import re, sys
text = open(sys.argv[1]).read()
out = []
def perturb(m):
    s = m.group(0)
    v = float(s)
    if v == 0.0:
        return s
    v2 = v * (1 + 3.7e-15)
    return repr(float(f"{v2:.17g}"))
for line in text.splitlines(True):
    key = line.split("=")[0].strip() if "=" in line else ""
    if key in ("mass", "com", "inertia", "gravity") and not line.lstrip().startswith("#"):
        head, _, tail = line.partition("=")
        tail = re.sub(r"(?<![\w.])-?\d+\.\d+(?:[eE][-+]?\d+)?", perturb, tail)
        line = head + "=" + tail
    out.append(line)
sys.stdout.write("".join(out))
