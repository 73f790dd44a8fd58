#!/usr/bin/env bash
# ctest: the host's layers include only what docs/architecture.md allows. Every #include of a
# project header ("host/<layer>/...", "viewer/...", "app/...") is checked against the layer
# order  cl | scene  ->  direct  ->  indirect  ->  engine,  with output beside them:
#   photometry/  : photometry/ and the public headers only (no OpenCL, no host/)
#   host/cl      : cl
#   host/scene   : scene (no OpenCL)
#   host/direct  : cl, scene, direct
#   host/indirect: cl, scene, direct, indirect
#   host/engine  : cl, scene, direct, indirect, engine
#   host/output  : output (public headers for the rest)
#   app/, viewer/: public headers, their own folder (and viewer/ for app/)
# Arguments: <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
src=$2
cd "$src"
status=0
allowed() {  # layer -> allowed include prefixes (regex alternation)
  case $1 in
    photometry) echo 'photometry/' ;;
    host/cl) echo 'host/cl/' ;;
    host/scene) echo 'host/scene/' ;;
    host/direct) echo 'host/(cl|scene|direct)/' ;;
    host/indirect) echo 'host/(cl|scene|direct|indirect)/' ;;
    host/engine) echo 'host/(cl|scene|direct|indirect|engine)/' ;;
    host/output) echo 'host/output/' ;;
    app) echo '(app|viewer)/' ;;
    viewer) echo 'viewer/' ;;
  esac
}
checked=0
for layer in photometry host/cl host/scene host/direct host/indirect host/engine host/output app viewer; do
  [ -d "$layer" ] || continue
  ok=$(allowed "$layer")
  while IFS= read -r line; do
    file=${line%%:*}
    inc=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<< "${line#*:}")
    checked=$((checked + 1))
    case $inc in
      luxgrid_types.h|lg_*.h) [[ $layer == host/* ]] && continue ;;  # the shared device structs
    esac
    if ! grep -Eq "^(luxgrid/|$ok)" <<< "$inc"; then
      echo "FAIL: $file includes \"$inc\", which its layer ($layer) may not use (docs/architecture.md)"
      status=1
    fi
  done < <(grep -rHE '^#include "' "$layer" --include='*.cpp' --include='*.hpp' || true)
done
# The OpenCL headers stay out of scene/, output/ and photometry/.
if grep -rlE '#include <CL/|host/cl/opencl.hpp' host/scene host/output photometry 2>/dev/null; then
  echo "FAIL: an OpenCL header is included outside the device layers"
  status=1
fi
[ "$checked" -gt 20 ] || { echo "FAIL: only $checked includes found; is the source tree there?"; exit 1; }
[ "$status" = 0 ] && echo "layers: $checked project includes follow the layer order"
exit "$status"
