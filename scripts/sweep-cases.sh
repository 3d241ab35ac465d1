#!/usr/bin/env bash
# Sweeps cases on one backend, one after another (never in parallel: the times are the point),
# into OUT/<backend>/<case>/sweep.csv, then prints the Markdown tables docs/ACCURACY.md quotes.
#   scripts/sweep-cases.sh BACKEND OUT CASE.toml...
set -euo pipefail
backend=$1 out=$2
shift 2
bin=${EXITANCE:-build/app/exitance}
mkdir -p "$out/$backend"
for c in "$@"; do
  name=$(basename "$c" .toml)
  "$bin" sweep "$c" --backend "$backend" --quiet --out "$out/$backend/$name" >"$out/$backend/$name.log" 2>&1 \
    || echo "$name: exit $?" >&2
done
python3 - "$out/$backend" "$@" <<'PY'
import csv, os, sys
root, cases = sys.argv[1], sys.argv[2:]
for c in cases:
    name = os.path.splitext(os.path.basename(c))[0]
    path = os.path.join(root, name, "sweep.csv")
    if not os.path.exists(path):
        print(f"\n{name}: no sweep.csv\n"); continue
    rows = list(csv.DictReader(open(path)))
    print(f"\n**{name}** ({rows[0]['backend']})\n")
    print("| setting | time s | shots | max rel error | mean rel error | front |")
    print("| --- | ---: | ---: | ---: | ---: | :---: |")
    for r in rows:
        mark = {"true": "●", "false": "", "reference": "ref"}[r["pareto"]]
        conv = "" if r["converged"] == "true" else " (max_shots)"
        print(f"| {r['setting']}{conv} | {float(r['time_s']):.3g} | {r['shots']} | "
              f"{float(r['max_rel_error']):.2e} | {float(r['mean_rel_error']):.2e} | {mark} |")
PY
