#!/usr/bin/env bash
# ctest: every installed public header compiles on its own, with -Wall -Wextra -Wpedantic
# -Werror, in C++17, with nothing but the install prefix on the include path; and no OpenCL,
# JSON, GL or OpenImageIO header is reachable from any of them (the spec, "The library").
# Arguments: <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
cli=$1 work=$3
build=$(dirname "$cli")
rm -rf "$work" && mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; exit 1; }
include="$prefix/include"

compilers=("${CXX:-g++}")
if command -v clang++ > /dev/null && [ "${compilers[0]}" != clang++ ]; then compilers+=(clang++); fi
flags=(-std=c++17 -Wall -Wextra -Wpedantic -Werror -I"$include")
# Paths that must never show up in the include tree of a public header.
forbidden='CL/|nlohmann|GL/|GLFW|epoxy|OpenImageIO|glm/|imgui'

status=0
count=0
for header in "$include"/luxgrid/*.hpp; do
  name=luxgrid/$(basename "$header")
  tu="$work/$(basename "$header" .hpp).cpp"
  # Included twice: the second one checks the include guard.
  printf '#include <%s>\n#include <%s>\nint main() { return 0; }\n' "$name" "$name" > "$tu"
  for cxx in "${compilers[@]}"; do
    if ! "$cxx" "${flags[@]}" -fsyntax-only "$tu" 2> "$work/err.txt"; then
      echo "FAIL: <$name> does not compile on its own with $cxx ${flags[*]}"
      cat "$work/err.txt"
      status=1
    fi
  done
  # -H lists every header the preprocessor opens, one per line, indented with dots.
  "${compilers[0]}" "${flags[@]}" -E -H "$tu" -o /dev/null 2> "$work/tree.txt"
  if grep -E "$forbidden" "$work/tree.txt" > "$work/leaks.txt"; then
    echo "FAIL: <$name> reaches a private dependency's header:"
    cat "$work/leaks.txt"
    status=1
  fi
  if grep '^\.' "$work/tree.txt" | grep -v -e "$include/" -e '^\.* /usr/' > "$work/odd.txt"; then
    echo "FAIL: <$name> includes a header from outside the prefix and the system folders:"
    cat "$work/odd.txt"
    status=1
  fi
  count=$((count + 1))
done
[ "$count" -gt 0 ] || { echo "FAIL: no public header installed under $include/luxgrid"; exit 1; }

# The compute core's installed link interface names only OpenCL and Threads: an embedder who
# wants numbers needs no image, CLI or GUI library. luxgrid::io alone brings OpenImageIO.
targets=$(find "$prefix" -name luxgridTargets.cmake | head -n 1)
core_links=$(awk '/set_target_properties\(luxgrid::luxgrid /{f=1} f&&/INTERFACE_LINK_LIBRARIES/{print; exit}' "$targets")
[ -n "$core_links" ] || { echo "FAIL: no INTERFACE_LINK_LIBRARIES for luxgrid::luxgrid in $targets"; status=1; }
if grep -Eiq 'OIIO|OpenImageIO|CLI11|glfw|epoxy|imgui|glm' <<< "$core_links"; then
  echo "FAIL: luxgrid::luxgrid's link interface names an image, CLI or GUI library: $core_links"
  status=1
fi
pc_core=$(find "$prefix" -name luxgrid.pc | head -n 1)
if grep -Eiq 'OpenImageIO|OIIO' "$pc_core"; then
  echo "FAIL: luxgrid.pc names OpenImageIO (it belongs to luxgrid-io.pc)"
  status=1
fi
[ "$status" = 0 ] && echo "public_headers: $count headers ok (${compilers[*]})"
exit "$status"
