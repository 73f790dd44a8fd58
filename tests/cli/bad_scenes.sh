#!/usr/bin/env bash
# Bad scenes are refused as bad input (contract: interfaces.md, "Scene file (JSON)", "Commands"):
# exit status 2, exactly one line "luxgrid: error: <file>: <JSON pointer>: <reason>" on stderr,
# and nothing written to the output folder.
#
# usage: bash bad_scenes.sh <luxgrid-binary> <source-dir> <work-dir>
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

if [ $# -ne 3 ]; then
  echo "usage: bash $0 <luxgrid-binary> <source-dir> <work-dir>" >&2
  exit 2
fi
luxgrid=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
work=$3
mkdir -p "$work" || exit 1
work=$(cd "$work" && pwd)
cd "$work" || exit 1
rm -rf ./out_* ./lum ./*.json ./*.stderr ./*.stdout

# An isotropic source, 79.577 cd = 1000 lm.
source "$here/lib/photometry.sh"
write_isotropic_ies lum/iso.ies

# A valid scene; each case below replaces one of its lines.
ROOM='"room": {"length": 6.0, "width": 4.0, "height": 3.0},'
HEIGHTS='"workplane_height": 0.85,'
REFL='"reflectance": {"ceiling": 0.8, "walls": 0.5, "workplane": 0.2},'
SIZES='"texel_size": 0.1, "patch_size": 0.25, "maintenance_factor": 0.8,'
LUM0='{"photometry": "lum/iso.ies", "position": [1.5, 1.0, 2.6]},'
LUM1='{"photometry": "lum/iso.ies", "position": [4.5, 3.0, 2.6]}'

scene() {  # scene FILE: writes the scene from the current ROOM ... LUM1
  cat > "$1" <<JSON
{
  "format": "luxgrid-scene/1",
  $ROOM
  $HEIGHTS
  $REFL
  $SIZES
  "luminaires": [
    $LUM0
    $LUM1
  ]
}
JSON
}
reset() {
  ROOM='"room": {"length": 6.0, "width": 4.0, "height": 3.0},'
  HEIGHTS='"workplane_height": 0.85,'
  REFL='"reflectance": {"ceiling": 0.8, "walls": 0.5, "workplane": 0.2},'
  SIZES='"texel_size": 0.1, "patch_size": 0.25, "maintenance_factor": 0.8,'
  LUM0='{"photometry": "lum/iso.ies", "position": [1.5, 1.0, 2.6]},'
  LUM1='{"photometry": "lum/iso.ies", "position": [4.5, 3.0, 2.6]}'
}

failures=0
n=0
run_timeout=()
if command -v timeout > /dev/null; then run_timeout=(timeout 120); fi

# expect_refused NAME EXPECTED_PREFIX [ALSO_CONTAINS]: NAME.json must exist in $work; the
# command line gets the options in the array `extra` (empty unless a case sets it).
extra=()
expect_refused() {
  local name=$1 expected=$2 contains=${3:-}
  n=$((n + 1))
  local out="out_$n"
  "${run_timeout[@]}" "$luxgrid" compute "$name.json" -o "$work/$out" "${extra[@]}" > "$name.stdout" 2> "$name.stderr"
  local rc=$?
  local why=()
  [ "$rc" -eq 2 ] || why+=("exit status $rc, expected 2")
  local lines
  lines=$(awk 'END { print NR }' "$name.stderr")
  [ "$lines" -eq 1 ] || why+=("stderr has $lines lines, expected exactly 1")
  local first
  first=$(head -n 1 "$name.stderr")
  case "$first" in
    "luxgrid: error: $expected"*) ;;
    *) why+=("stderr does not start with 'luxgrid: error: $expected'") ;;
  esac
  if [ -n "$contains" ]; then
    case "$first" in
      *"$contains"*) ;;
      *) why+=("stderr does not contain '$contains'") ;;
    esac
  fi
  if [ -e "$out" ] && [ -n "$(ls -A "$out" 2> /dev/null)" ]; then why+=("$out is not empty: $(ls -A "$out" | head -5 | tr '\n' ' ')"); fi
  local stray
  stray=$(ls -A . | grep -E "^${out}[^0-9]" | head -5 | tr '\n' ' ')
  [ -z "$stray" ] || why+=("stray output next to $out: $stray")
  if [ ${#why[@]} -eq 0 ]; then
    echo "ok   $n $name: $first"
  else
    failures=$((failures + 1))
    echo "FAIL $n $name:"
    local w
    for w in "${why[@]}"; do echo "       $w"; done
    echo "       stderr:"
    sed 's/^/         | /' "$name.stderr"
  fi
}

reset; ROOM='"room": {"length": 6.0, "width": 4.0, "hieght": 3.0},'; scene unknown_key.json
expect_refused unknown_key "unknown_key.json: /room/hieght: " "unknown key"

reset; SIZES='"texel_size": "0.1", "patch_size": 0.25, "maintenance_factor": 0.8,'; scene wrong_type.json
expect_refused wrong_type "wrong_type.json: /texel_size: " "expected a number, got string"

reset; LUM1='{"photometry": "lum/iso.ies", "position": [4.5, "3.0", 2.6]}'; scene wrong_type_position.json
expect_refused wrong_type_position "wrong_type_position.json: /luminaires/1/position/1: " "expected a number"

reset; REFL='"reflectance": {"ceiling": 0.8, "walls": 1.0, "workplane": 0.2},'; scene reflectance_one.json
expect_refused reflectance_one "reflectance_one.json: /reflectance/walls: " "[0, 1)"

reset; REFL='"reflectance": {"ceiling": 0.8, "walls": 0.5},'; scene no_workplane_or_floor.json
expect_refused no_workplane_or_floor "no_workplane_or_floor.json: /reflectance: "

reset; REFL=''; scene missing_reflectance.json
expect_refused missing_reflectance "missing_reflectance.json: /reflectance: "

reset; LUM1='{"photometry": "lum/iso.ies", "position": [4.5, 3.0, 3.4]}'; scene luminaire_above_ceiling.json
expect_refused luminaire_above_ceiling "luminaire_above_ceiling.json: /luminaires/1/position: " "z = 3.4 > height 3.0"

reset; LUM1='{"photometry": "lum/iso.ies", "position": [4.5, 3.0, 2.6], "point_source": "yes"}'; scene point_source_not_bool.json
expect_refused point_source_not_bool "point_source_not_bool.json: /luminaires/1/point_source: " "must be true or false"

# Nearer than the documented minimum (0.5 mm) to a face: 0.3 mm below the ceiling, 0.4 mm from wall_x0.
reset; LUM1='{"photometry": "lum/iso.ies", "position": [4.5, 3.0, 2.9997]}'; scene luminaire_too_close_to_ceiling.json
expect_refused luminaire_too_close_to_ceiling "luminaire_too_close_to_ceiling.json: /luminaires/1/position: " "0.3 mm from the ceiling; a luminaire's photometric centre must be at least 0.5 mm from every face"
reset; LUM0='{"photometry": "lum/iso.ies", "position": [0.0004, 1.0, 2.6]},'; scene luminaire_too_close_to_wall.json
expect_refused luminaire_too_close_to_wall "luminaire_too_close_to_wall.json: /luminaires/0/position: " "0.4 mm from the wall_x0"
reset; LUM0='{"photometry": "lum/iso.ies", "position": [6.5, 1.0, 2.6]},'; scene luminaire_outside_x.json
expect_refused luminaire_outside_x "luminaire_outside_x.json: /luminaires/0/position: " "x = 6.5"

reset; LUM0='{"photometry": "lum/iso.ies", "position": [1.5, 1.0, 0.5]},'; scene luminaire_below_workplane.json
expect_refused luminaire_below_workplane "luminaire_below_workplane.json: /luminaires/0/position: " "working plane"

reset; SIZES='"texel_size": 0, "patch_size": 0.25, "maintenance_factor": 0.8,'; scene texel_zero.json
expect_refused texel_zero "texel_zero.json: /texel_size: "

reset; SIZES='"texel_size": -0.05, "patch_size": 0.25, "maintenance_factor": 0.8,'; scene texel_negative.json
expect_refused texel_negative "texel_negative.json: /texel_size: "

reset; SIZES='"texel_size": 1e-5, "patch_size": 0.25, "maintenance_factor": 0.8,'; scene texel_absurd.json
expect_refused texel_absurd "texel_absurd.json: /texel_size: " "use texel_size >= "

reset; HEIGHTS='"workplane_height": 2.0, "luminaire_plane_height": 1.5,'; scene workplane_above_luminaire_plane.json
expect_refused workplane_above_luminaire_plane "workplane_above_luminaire_plane.json: /luminaire_plane_height: " "/workplane_height"

reset; HEIGHTS='"workplane_height": 0.85, "luminaire_plane_height": 3.5,'; scene luminaire_plane_above_ceiling.json
expect_refused luminaire_plane_above_ceiling "luminaire_plane_above_ceiling.json: /luminaire_plane_height: "

reset; LUM0='{"photometry": "lum/x.ies", "position": [1.5, 1.0, 2.6]},'; scene missing_photometry.json
expect_refused missing_photometry "missing_photometry.json: /luminaires/0/photometry: " "cannot open 'lum/x.ies'"

reset; SIZES='"texel_size": 0.1, "patch_size": 5.0, "maintenance_factor": 0.8,'; scene patch_too_large.json
expect_refused patch_too_large "patch_too_large.json: /patch_size: "

reset; SIZES='"texel_size": 0.1, "patch_size": 0.001, "maintenance_factor": 0.8,'; scene patch_too_small.json
expect_refused patch_too_small "patch_too_small.json: /patch_size: "

reset; SIZES='"texel_size": 0.1, "patch_size": 0.25, "maintenance_factor": 0,'; scene maintenance_zero.json
expect_refused maintenance_zero "maintenance_zero.json: /maintenance_factor: "

reset; ROOM='"room": {"length": 6.0, "width": 4.0, "height": 3.0, "width": 5.0},'; scene duplicate_key.json
expect_refused duplicate_key "duplicate_key.json: /room/width: " "duplicate key"

# Invalid JSON: the missing ':' is on line 3 of the file.
printf '{\n  "format": "luxgrid-scene/1",\n  "room" {"length": 6.0, "width": 4.0, "height": 3.0}\n}\n' > invalid_json.json
expect_refused invalid_json "invalid_json.json:3: invalid JSON: "

printf '{"room": {"length": 6.0, "width": 4.0, "height": 3.0},\n "reflectance": {"ceiling": 0.8, "walls": 0.5, "workplane": 0.2},\n "luminaires": []}\n' > no_luminaires.json
expect_refused no_luminaires "no_luminaires.json: /luminaires: "

# Rooms of any shape and obstacles (contract: "Rooms of any shape, and obstacles").
L='"room": {"outline": [[0, 0], [8, 0], [8, 4], [4, 4], [4, 7], [0, 7]], "height": 3.0},'
reset; ROOM='"room": {"outline": [[0, 0], [8, 0], [0, 7], [8, 7]], "height": 3.0},'; scene outline_bow_tie.json
expect_refused outline_bow_tie "outline_bow_tie.json: /room/outline: " "not a simple polygon"
reset; ROOM='"room": {"outline": [[0, 0], [8, 0], [8, 0.004], [8, 7], [0, 7]], "height": 3.0},'; scene outline_short_edge.json
expect_refused outline_short_edge "outline_short_edge.json: /room/outline/1: " "at least 0.01 m"
reset; ROOM="$L"; LUM1='{"photometry": "lum/iso.ies", "position": [6.0, 6.0, 2.6]}'; scene luminaire_in_notch.json
expect_refused luminaire_in_notch "luminaire_in_notch.json: /luminaires/1/position: " "outside the room's outline"
reset; ROOM="$L"' "obstacles": [{"name": "d", "position": [6, 6, 0], "size": [1, 1, 0.7], "reflectance": 0.3}],'; scene obstacle_outside.json
expect_refused obstacle_outside "obstacle_outside.json: /obstacles/0/position: " "not inside the room"
reset; ROOM="$L"' "obstacles": [{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}, {"name": "b", "position": [2.5, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}],'; scene obstacles_overlap.json
expect_refused obstacles_overlap "obstacles_overlap.json: /obstacles/1: " "overlaps \"a\""
reset; ROOM="$ROOM"' "obstacles": [{"name": "d", "position": [1.5, 1.0, 2.2], "size": [1, 1, 0.7], "reflectance": 0.3}],'; scene luminaire_in_obstacle.json
expect_refused luminaire_in_obstacle "luminaire_in_obstacle.json: /luminaires/0/position: " "inside obstacle \"d\""
reset; ROOM="$ROOM"' "obstacles": [{"name": "d", "position": [3, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}], "indirect": "basic",'; scene basic_with_obstacle.json
expect_refused basic_with_obstacle "basic_with_obstacle.json: /indirect: " "empty rectangular room"
# --indirect basic on the command line is refused the same way, naming /indirect.
reset; ROOM="$L"; scene l_room.json
n=$((n + 1))
"${run_timeout[@]}" "$luxgrid" compute l_room.json --indirect basic -o "$work/out_$n" > l_room.stdout 2> l_room.stderr
rc=$?
if [ "$rc" -eq 2 ] && [ "$(awk 'END { print NR }' l_room.stderr)" -eq 1 ] && grep -q '^luxgrid: error: .*/indirect: --indirect basic' l_room.stderr && [ ! -e "out_$n" ]; then
  echo "ok   $n l_room --indirect basic: $(head -n 1 l_room.stderr)"
else
  failures=$((failures + 1)); echo "FAIL $n l_room --indirect basic (exit $rc):"; sed 's/^/         | /' l_room.stderr
fi

# Calculation areas and observers (contract: "Calculation areas, cylindrical illuminance and glare").
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [5, 3, 7, 5], "height": 0.75}],'; scene area_outside.json
expect_refused area_outside "area_outside.json: /areas/0/rect: " "outside the room"
reset; ROOM="$L"' "areas": [{"name": "a", "outline": [[3, 3], [6, 3], [6, 6], [3, 6]], "height": 0.75}],'; scene area_in_notch.json
expect_refused area_in_notch "area_in_notch.json: /areas/0/outline: " "outside the room"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 1, 2], "height": 0.75}],'; scene area_zero_size.json
expect_refused area_zero_size "area_zero_size.json: /areas/0/rect: " "zero size"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 2, 2], "border": 0.6}],'; scene area_border_leaves_nothing.json
expect_refused area_border_leaves_nothing "area_border_leaves_nothing.json: /areas/0/border: " "leaves no area"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 2, 2], "requirements": {"Em": 500, "Emin": 300}}],'; scene unknown_requirement.json
expect_refused unknown_requirement "unknown_requirement.json: /areas/0/requirements/Emin: " "unknown requirement"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 2, 2], "height": 3.5}],'; scene area_above_ceiling.json
expect_refused area_above_ceiling "area_above_ceiling.json: /areas/0/height: " "[0, room height 3.0)"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 2, 2], "surrounding": 0.5}],'; scene surrounding_without_task.json
expect_refused surrounding_without_task "surrounding_without_task.json: /areas/0/surrounding: " "task"
reset; ROOM="$ROOM"' "areas": [{"name": "a", "rect": [1, 1, 2, 2]}, {"name": "a", "rect": [3, 1, 4, 2]}],'; scene area_twice.json
expect_refused area_twice "area_twice.json: /areas/1/name: " "already the name of /areas/0"
reset; ROOM="$ROOM"' "observers": [{"name": "o", "position": [7, 2, 1.2], "view_azimuth_deg": 0}],'; scene observer_outside.json
expect_refused observer_outside "observer_outside.json: /observers/0/position: " "outside the room"
reset; ROOM="$ROOM"' "obstacles": [{"name": "d", "position": [3, 2, 0], "size": [1, 1, 2], "reflectance": 0.3}], "observers": [{"name": "o", "position": [3, 2, 1.2], "view_azimuth_deg": 0}],'; scene observer_in_obstacle.json
expect_refused observer_in_obstacle "observer_in_obstacle.json: /observers/0/position: " "inside obstacle \"d\""
reset; ROOM="$ROOM"' "observers": [{"name": "o", "position": [3, 2, 1.2], "view_azimuth_deg": "north"}],'; scene azimuth_word.json
expect_refused azimuth_word "azimuth_word.json: /observers/0/view_azimuth_deg: " 'must be a number (degrees, 0 = +x, 90 = +y) or "all"'
reset; ROOM="$ROOM"' "observers": [{"name": "o", "position": [3, 2, 1.2]}],'; scene azimuth_missing.json
expect_refused azimuth_missing "azimuth_missing.json: /observers/0/view_azimuth_deg: " "required key is missing"

# Budgets, checked before anything is allocated. 1024 areas of 5 x 3 points and 200 "all"
# observers: 1024 * 45 + 200 * 24 = 50 880 points, within the 200 000; 5000 such areas are not.
areas_json() {  # areas_json N: N areas over the whole room
  python3 -c "import json,sys; print(json.dumps([{'name': 'a%d' % i, 'rect': [0, 0, 6, 4]} for i in range(int(sys.argv[1]))]))" "$1"
}
observers_json() {  # observers_json N: N observers scanning every azimuth
  python3 -c "import json,sys; print(json.dumps([{'name': 'o%d' % i, 'position': [3, 2, 1.2], 'view_azimuth_deg': 'all'} for i in range(int(sys.argv[1]))]))" "$1"
}
sensors_json() {  # sensors_json N
  python3 -c "import json,sys; print(json.dumps([{'name': 's%d' % i, 'position': [3, 2, 1.0]} for i in range(int(sys.argv[1]))]))" "$1"
}
reset; ROOM="$ROOM"' "areas": '"$(areas_json 1025)"','; scene too_many_areas.json
expect_refused too_many_areas "too_many_areas.json: /areas: " "1025 areas (limit 1024)"
# 1000 areas of 9 x 5 points over the room (135 with their Ez and Eh points) and 4000 observers
# of 24 azimuths: 135 000 + 96 000 = 231 000 points, over the 200 000.
reset; ROOM="$ROOM"' "areas": '"$(areas_json 1000)"', "observers": '"$(observers_json 4000)"','; scene too_many_points.json
expect_refused too_many_points "too_many_points.json: /areas: " "ask for 231000 evaluation points (limit 200000)"
# In radiosity mode the gather holds a value per point and patch: 90 000 sensors and the
# patches of the 6 x 4 x 3 m room at 0.25 m need more than 1 GiB.
reset; SIZES='"texel_size": 0.1, "patch_size": 0.25, "maintenance_factor": 0.8, "indirect": "radiosity",'
ROOM="$ROOM"' "sensors": '"$(sensors_json 90000)"','; scene gather_budget.json
expect_refused gather_budget "" "GiB (limit 1 GiB) in radiosity mode"

# The radiosity exchange: its tolerance, and the budgets of the dense and the hierarchical
# exchange (docs/formats.md), each refused before anything is allocated.
reset; SIZES='"texel_size": 0.1, "patch_size": 0.25, "radiosity_tolerance": 0, "maintenance_factor": 0.8,'; scene tolerance_zero.json
expect_refused tolerance_zero "tolerance_zero.json: /radiosity_tolerance: " "must be in [0.001, 0.2]"
reset; SIZES='"texel_size": 0.1, "patch_size": 0.25, "radiosity_tolerance": 0.5, "maintenance_factor": 0.8,'; scene tolerance_large.json
expect_refused tolerance_large "tolerance_large.json: /radiosity_tolerance: " "got 0.5"
reset; SIZES='"texel_size": 0.1, "patch_size": 0.25, "radiosity_tolerance": "1 %", "maintenance_factor": 0.8,'; scene tolerance_string.json
expect_refused tolerance_string "tolerance_string.json: /radiosity_tolerance: " "expected a number"
# 30 x 20 m at 0.25 m: 24 400 patches (wall rows cut at the two band planes), over the dense exchange's 8192 when it is asked for.
reset; ROOM='"room": {"length": 30.0, "width": 20.0, "height": 3.0},'
SIZES='"texel_size": 0.25, "patch_size": 0.25, "maintenance_factor": 0.8, "indirect": "radiosity",'; scene dense_budget.json
extra=(--exchange dense)
expect_refused dense_budget "dense_budget: /patch_size: 0.25 m gives 24400 patches" "the dense exchange handles at most 8192"
extra=()
# 60 x 40 m at 5 cm: 2.16 million patches, over the hierarchical exchange's 2 million.
reset; ROOM='"room": {"length": 60.0, "width": 40.0, "height": 3.0},'
SIZES='"texel_size": 0.05, "patch_size": 0.05, "maintenance_factor": 0.8, "indirect": "radiosity",'; scene hierarchy_budget.json
expect_refused hierarchy_budget "hierarchy_budget: /patch_size: 0.05 m gives 2160000 patches" "hierarchical exchange handles at most 2000000; use patch_size >= "

echo "$n cases, $failures failed"
[ "$failures" -eq 0 ]
