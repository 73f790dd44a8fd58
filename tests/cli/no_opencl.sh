#!/usr/bin/env bash
# Without any OpenCL platform (an empty ICD vendor folder for ocl-icd), `devices` and `compute`
# fail with one clear line and exit 1 (a runtime failure), and compute writes nothing.
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/icd"
for cmd in "devices" "compute $src/examples/office.json -o $work/out -q"; do
  set +e
  # shellcheck disable=SC2086
  OCL_ICD_VENDORS="$work/icd" "$lg" $cmd > /dev/null 2> "$work/err.txt"
  rc=$?
  set -e
  test "$rc" -eq 1 || { echo "$cmd: expected exit 1, got $rc"; cat "$work/err.txt"; exit 1; }
  test "$(wc -l < "$work/err.txt")" -eq 1 || { cat "$work/err.txt"; exit 1; }
  grep -q "^luxgrid: error: no OpenCL" "$work/err.txt"
  grep -q "scripts/setup" "$work/err.txt"
done
test ! -e "$work/out"
echo ok
