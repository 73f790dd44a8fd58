#!/usr/bin/env bash
# `luxgrid view --screenshot` under Xvfb: the PNG is 640 x 480 and its floor is brighter under
# the luminaires than in the corners, as the computed illuminance says it must be; the same for
# the L-shaped office with desks (a room of any shape with obstacles). Also: bad
# --size is bad usage (exit 2), no DISPLAY is a runtime failure (exit 1) with a clear message.
# Usage: bash viewer_screenshot.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
luxgrid=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }

# Without DISPLAY no window can open: a runtime failure (exit 1) with a clear message. A build
# without the viewer has the subcommand too, and says it has no viewer (also exit 1).
set +e
env -u DISPLAY -u WAYLAND_DISPLAY "$luxgrid" view "$src/examples/office.json" --screenshot "$work/x.png" >out.txt 2>err.txt
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "no DISPLAY: exit $rc, expected 1 ($(cat err.txt))"
if grep -q "luxgrid: error: this build has no viewer (configure with -DLUXGRID_BUILD_VIEWER=ON)" err.txt; then
  echo "SKIPPED: this build has no viewer (LUXGRID_BUILD_VIEWER=OFF); its error message is right, the screenshot was not checked"
  exit 77  # ctest SKIP_RETURN_CODE
fi
grep -q "luxgrid: error: cannot open a window (no DISPLAY?)" err.txt || fail "no DISPLAY: message was: $(cat err.txt)"

set +e
"$luxgrid" view "$src/examples/office.json" --size 640by480 >out.txt 2>err.txt
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "--size 640by480: exit $rc, expected 2"
grep -q "luxgrid: error: --size" err.txt || fail "--size 640by480: message was: $(cat err.txt)"

if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIPPED: xvfb-run is not installed (scripts/setup installs xvfb); the screenshot was not checked"
  exit 77  # ctest SKIP_RETURN_CODE
fi

# xvfb-run's default screen is 640x480 at depth 8, too shallow for an RGB OpenGL visual.
xvfb-run -a -s "-screen 0 1280x1024x24" \
  "$luxgrid" view "$src/examples/office.json" --screenshot "$work/shot.png" --size 640x480 \
  --screenshot-probes "$work/probes.json" >out.txt 2>err.txt || fail "screenshot run failed: $(cat err.txt)"
cat out.txt
[ -s shot.png ] || fail "no shot.png"
xvfb-run -a -s "-screen 0 1280x1024x24" \
  "$luxgrid" view "$src/examples/l-office.json" --screenshot "$work/l-shot.png" --size 640x480 \
  --screenshot-probes "$work/l-probes.json" >l-out.txt 2>l-err.txt || fail "L-office screenshot failed: $(cat l-err.txt)"
[ -s l-shot.png ] || fail "no l-shot.png"

python3 - "$work/shot.png" "$work/probes.json" "$work/l-shot.png" "$work/l-probes.json" <<'PY'
import json, struct, sys, zlib

def read_png(path):
    """8-bit RGB or RGBA, non-interlaced PNG -> (width, height, channels, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, f"unsupported PNG {header}"
    ch = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * ch
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - ch] if x >= ch else 0
            b = prev[x]
            c = prev[x - ch] if x >= ch else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, ch, rows

def check(png, probes_path):
  w, h, ch, rows = read_png(png)
  assert (w, h) == (640, 480), f"screenshot is {w}x{h}, expected 640x480"

  def luminance(px, py, r=2):
      """Mean relative luminance (sRGB codes, Rec. 709 weights) of a (2r+1)^2 window."""
      total, n = 0.0, 0
      for y in range(int(py) - r, int(py) + r + 1):
          for x in range(int(px) - r, int(px) + r + 1):
              p = rows[y][x * ch:x * ch + 3]
              total += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
              n += 1
      return total / n

  probes = json.load(open(probes_path))
  assert (probes["width"], probes["height"]) == (640, 480)
  seen = {p["name"]: p for p in probes["probes"] if p["visible"] and p["lux"] is not None}
  below = [p for n, p in seen.items() if n.startswith("floor_below_luminaire_")]
  corners = [p for n, p in seen.items() if n.startswith("floor_corner_")]
  assert below and corners, f"probes not in view: {probes}"
  for p in below + corners:
      p["luminance"] = luminance(*p["pixel"])
      print(f'{p["name"]:26s} pixel ({p["pixel"][0]:6.1f}, {p["pixel"][1]:6.1f})  {p["lux"]:7.1f} lx  luminance {p["luminance"]:6.1f}')
  darkest_corner = max(corners, key=lambda p: p["luminance"])
  for p in below:
      # The map's luminance rises with illuminance, so more lux must look brighter.
      if p["lux"] > darkest_corner["lux"] * 1.2:
          assert p["luminance"] > darkest_corner["luminance"] + 5, \
              f'{p["name"]} ({p["lux"]:.0f} lx) is not brighter than {darkest_corner["name"]} ({darkest_corner["lux"]:.0f} lx)'
  assert max(p["luminance"] for p in below) > max(p["luminance"] for p in corners) + 5
  # The panel (right of the 3D view) holds the legend: its colour bar spans dark violet to yellow.
  vx, vy, vw, vh = probes["view"]
  assert vw < w, "no panel beside the 3D view"
  panel = [rows[y][x * ch:x * ch + 3] for y in range(0, 120) for x in range(vw, w)]
  assert any(p[0] < 90 and p[1] < 20 and p[2] > 60 for p in panel), "no dark violet (legend low end) in the panel"
  assert any(p[0] > 230 and p[1] > 210 and p[2] < 70 for p in panel), "no yellow (legend high end) in the panel"
  print("ok: 640x480, floor below the luminaires brighter than the corners, legend present (" + png + ")")

for k in range(1, len(sys.argv), 2):
    check(sys.argv[k], sys.argv[k + 1])
PY

# A drag in the 600 m2 open-plan office (hierarchical radiosity, 48 downlights): the viewer's
# scripted drag moves luminaire 0 three times around the room, recomputing and redrawing each
# time. Its timings are a benchmark (docs/viewer.md), not a check; what is checked is that every
# update of the drag came back.
xvfb-run -a -s "-screen 0 1280x1024x24" \
  "$luxgrid" view "$src/bench/open-plan.json" --benchmark-drag 3 --size 640x480 >drag.txt 2>drag-err.txt ||
  fail "drag in the open-plan office failed: $(cat drag-err.txt)"
cat drag.txt
grep -q "open-plan-30x20, 48 luminaires, 134400 texels (texel 0.125 m), 3 updates of luminaire 0" drag.txt ||
  fail "the drag did not report its 3 updates"
grep -q "median ms: update" drag.txt || fail "the drag reported no update times"
