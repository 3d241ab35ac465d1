#!/usr/bin/env python3
"""Condenses sweeps written by scripts/sweep-cases.sh into the table docs/ACCURACY.md quotes:
per case and backend, time and max relative error at draft, normal and high, and which
single knob from normal bought the most accuracy per second.

    scripts/sweep-summary.py OUT [BACKEND ...]
"""
import csv, os, sys

root = sys.argv[1]
backends = sys.argv[2:] or ["cpu", "gl"]
rows = {}
for b in backends:
    d = os.path.join(root, b)
    if not os.path.isdir(d):
        continue
    for case in sorted(os.listdir(d)):
        path = os.path.join(d, case, "sweep.csv")
        if os.path.exists(path):
            rows[(case, b)] = {r["setting"]: r for r in csv.DictReader(open(path))}

print("| case | backend | draft s / error | normal s / error | high s / error | knob that pays most from normal |")
print("| --- | --- | --- | --- | --- | --- |")
for (case, b), r in sorted(rows.items()):
    def cell(name):
        x = r.get(name)
        return f"{float(x['time_s']):.3g} / {float(x['max_rel_error']):.2g}" if x else "—"
    n = r["normal"]
    tn, en = float(n["time_s"]), float(n["max_rel_error"])
    high = r.get("high")
    best = ("no single knob; only all of them (high)"
            if high and float(high["max_rel_error"]) < en * 0.95
            else "none: every setting gives the same answer")
    gain = 0.0
    for name, x in r.items():
        if not name.startswith("normal+"):
            continue
        t, e = float(x["time_s"]), float(x["max_rel_error"])
        if e < en * 0.95:
            g = (en - e) / en / max(t / tn, 1e-9)  # fraction of the error removed per time ratio
            if g > gain:
                best, gain = f"{name[7:]}: {e:.2g} in {t / tn:.2g}x the time", g
    print(f"| {case} | {b} | {cell('draft')} | {cell('normal')} | {cell('high')} | {best} |")
