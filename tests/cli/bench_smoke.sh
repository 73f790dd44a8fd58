#!/usr/bin/env bash
# `luxgrid bench --repeat 1 --json` runs and prints the contract's keys. Not a timed test.
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$lg" bench "$src/bench/office8.json" --repeat 1 --warmup 0 --json --baseline scalar > "$work/bench.json"
python3 - "$work/bench.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
for k in ("device", "luminaires", "texels", "repeat", "total_ms", "min_ms", "max_ms", "stages", "evaluations_per_s",
          "scalar_reference_ms", "scalar_max_rel_diff"):
    assert k in b, k
assert b["luminaires"] == 8 and b["repeat"] == 1
# 6 x 4 x 3 m at 5 cm: 2 x 120x80 + 2 x 80x60 + 2 x 120x60 + workplane 120x80.
assert b["texels"] == 2 * 9600 + 2 * 4800 + 2 * 7200 + 9600, b["texels"]
assert b["scalar_max_rel_diff"] < 1e-4, b["scalar_max_rel_diff"]
PY
echo ok
