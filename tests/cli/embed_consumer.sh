#!/usr/bin/env bash
# ctest: luxgrid as an installed package (scripts/check-embed on this build folder).
# Arguments: <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
cli=$1 src=$2 work=$3
mkdir -p "$work"
export TMPDIR="$work"
exec bash "$src/scripts/check-embed" "$(dirname "$cli")"
