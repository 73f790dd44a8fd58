#!/usr/bin/env bash
# The radiosity mode's exchange from the CLI (docs/formats.md): a 20 x 12 m office at 0.25 m
# patches (10 752 patches, over the dense exchange's 8192) takes the hierarchical exchange by
# default and says so in summary.json's `radiosity` (exchange, patches, links, tolerance,
# residual); `--exchange dense` on the 6 x 4 m room reports the dense one with tolerance 0; and
# `bench --json` carries the same block. Energy: in this closed room with every reflectance
# 0.5 the indirect flux on the enclosure's faces is rho / (1 - rho) = 1 times the direct flux,
# whatever the distribution (an exact identity of a uniform enclosure), checked to 0.5 %.
# Usage: hierarchical.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
lg=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
source "$here/lib/photometry.sh"
write_isotropic_ies lum/iso.ies

room() {  # room FILE LENGTH WIDTH
  cat > "$1" <<JSON
{
  "format": "luxgrid-scene/1",
  "room": {"length": $2, "width": $3, "height": 3.0},
  "workplane_height": 0.75,
  "reflectance": {"ceiling": 0.5, "walls": 0.5, "floor": 0.5, "workplane": 0.5},
  "texel_size": 0.25, "patch_size": 0.25, "indirect": "radiosity",
  "luminaires": [{"photometry": "lum/iso.ies", "position": [5.0, 3.0, 2.9]},
                 {"photometry": "lum/iso.ies", "position": [3.0, 2.0, 2.9]}]
}
JSON
}
room big.json 20.0 12.0
room small.json 6.0 4.0
"$lg" compute big.json -o big -q > /dev/null
"$lg" compute small.json -o small -q --exchange dense > /dev/null
"$lg" bench big.json --json --repeat 2 --warmup 0 > bench.json

python3 - <<'PY'
import json, sys
fails = []
def check(ok, what):
    if not ok: fails.append(what)
big = json.load(open("big/summary.json"))
r = big["radiosity"]
check(r["exchange"] == "hierarchical", "big: exchange %r" % r["exchange"])
check(r["patches"] > 8192, "big: %d patches" % r["patches"])
check(r["links"] > r["patches"], "big: %s links" % r.get("links"))
check(r["tolerance"] == 0.01, "big: tolerance %r" % r["tolerance"])
check(r["residual"] < 1e-6, "big: residual %r" % r["residual"])
# Uniform closed enclosure, rho = 0.5: indirect flux = direct flux over the room's faces.
direct = indirect = 0.0
for name, f in big["faces"].items():
    if name == "workplane": continue
    direct += f["direct_flux_lm"]
    indirect += f["mean_lux"] * f["area_m2"] - f["direct_flux_lm"]
check(abs(indirect / direct - 1.0) < 5e-3, "big: indirect / direct flux %.5f, expected 1" % (indirect / direct))
small = json.load(open("small/summary.json"))["radiosity"]
check(small["exchange"] == "dense" and small["tolerance"] == 0 and "links" not in small, "small: %r" % small)
b = json.load(open("bench.json"))
check(b.get("radiosity", {}).get("exchange") == "hierarchical", "bench: %r" % b.get("radiosity"))
check(b["radiosity"]["links"] == r["links"], "bench: links %r vs compute %r" % (b["radiosity"]["links"], r["links"]))
for f in fails: print("FAIL", f)
print("indirect / direct flux %.5f, %d patches, %d links" % (indirect / direct, r["patches"], r["links"]))
sys.exit(1 if fails else 0)
PY
