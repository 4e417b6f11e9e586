#!/usr/bin/env bash
# setik distances end to end: synthetic inputs written by test_distances_cli (a gtest), the
# JSON checked with jq, bad inputs exit 2 with exactly one line on stderr.
# Args: source_dir binary_dir setik_cli
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/support/cli_script.sh"
bin=$2
SETIK_DISTANCES_FIXTURE_DIR="$work" "$bin/tests/test_distances_cli" --gtest_filter=DistancesCli.WriteFixture >/dev/null
urdf="$src/robots/j2s7s300.urdf"
q=$(jq -r .q "$work/expected.json")
args=(--depth "$work/depth.png" --camera-info "$work/camera_info.yaml" --extrinsics "$work/extrinsics.yaml"
      --urdf "$urdf" --q "$q")

"$cli" distances "${args[@]}" --overlay "$work/overlay.png" > "$work/out.json"
fail() { echo "FAIL: $*"; cat "$work/out.json"; exit 1; }
jq -e '.control_points | length == 3' "$work/out.json" >/dev/null || fail "3 control points"
jq -e '[.control_points[].name] == ["j2s7s300_joint_4","j2s7s300_joint_6","j2s7s300_joint_7"]' "$work/out.json" >/dev/null \
  || fail "names"
jq -e '.timing_ms | (.filter|type) == "number" and (.distances|type) == "number" and (.total|type) == "number"' \
  "$work/out.json" >/dev/null || fail "timing_ms"
jq -e '.control_points[] | (.found|type) == "boolean" and
       (if .found then (.distance_m|type) == "number" and (.closest_point_camera_m|length) == 3 and
                       (.closest_point_base_m|length) == 3 and (.pixel|length) == 2
        else .distance_m == null and .closest_point_camera_m == null and .closest_point_base_m == null and .pixel == null end)' \
  "$work/out.json" >/dev/null || fail "fields"
# The hand's distance to the sphere agrees with the analytic one within the stated bound.
jq -e --slurpfile e "$work/expected.json" \
  '.control_points[2] as $h | $e[0] as $x | $h.found and ($h.distance_m >= $x.distance_m - 0.0015) and
   ($h.distance_m <= $x.distance_m + $x.bound_m)' "$work/out.json" >/dev/null || fail "hand distance vs analytic"
[[ -s "$work/overlay.png" ]] || fail "overlay written"
# rho smaller than the gap: nothing found, nulls.
"$cli" distances "${args[@]}" --rho 0.05 > "$work/out.json"
jq -e '.control_points[2].found == false and .control_points[2].distance_m == null' "$work/out.json" >/dev/null \
  || fail "rho 0.05"

# Bad inputs: exit 2 and exactly one stderr line naming the problem.
bad() {
  local what=$1 expect=$2; shift 2
  set +e
  "$cli" distances "$@" > "$work/stdout" 2> "$work/stderr"
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || { echo "FAIL ($what): exit $rc"; cat "$work/stderr"; exit 1; }
  [[ $(wc -l < "$work/stderr") -eq 1 ]] || { echo "FAIL ($what): stderr not one line"; cat "$work/stderr"; exit 1; }
  grep -q -- "$expect" "$work/stderr" || { echo "FAIL ($what): '$expect' not in stderr"; cat "$work/stderr"; exit 1; }
  echo "ok: $what -> $(cat "$work/stderr")"
}
/usr/bin/python3 - "$work" <<'PY'
import sys, zlib, struct
w = sys.argv[1]
data = open(f"{w}/depth.png", "rb").read()
open(f"{w}/truncated.png", "wb").write(data[: len(data) // 2])
open(f"{w}/notpng.png", "w").write("not an image\n")
PY
printf 'translation: [0, 0, 1]\nrotation: [0, 0, 0, 0.8]\n' > "$work/badquat.yaml"
sed 's/image_width: 512/image_width: 640/' "$work/camera_info.yaml" > "$work/wrongsize.yaml"
sed 's/366.38346288148574, 0/.nan, 0/' "$work/camera_info.yaml" > "$work/nanfx.yaml"
sed 's/366.38346288148574, 0/-366.0, 0/' "$work/camera_info.yaml" > "$work/negfx.yaml"
with() { local key=$1 val=$2; local out=(); local i;
  for ((i = 0; i < ${#args[@]}; i += 2)); do
    if [[ ${args[i]} == "$key" ]]; then out+=("$key" "$val"); else out+=("${args[i]}" "${args[i+1]}"); fi
  done; printf '%s\0' "${out[@]}"; }
mapfile -d '' a < <(with --depth "$work/missing.png");      bad "missing depth" "missing.png" "${a[@]}"
mapfile -d '' a < <(with --depth "$work/truncated.png");    bad "truncated png" "truncated.png" "${a[@]}"
mapfile -d '' a < <(with --depth "$work/notpng.png");       bad "not a png" "notpng.png" "${a[@]}"
mapfile -d '' a < <(with --depth "$work/overlay.png");      bad "colour png" "channel" "${a[@]}"
"$cli" distances "${args[@]}" --mask "$work/mask8.png" > /dev/null
mapfile -d '' a < <(with --depth "$work/mask8.png");        bad "8-bit png" "8-bit" "${a[@]}"
mapfile -d '' a < <(with --camera-info "$work/wrongsize.yaml"); bad "size mismatch" "512x424" "${a[@]}"
mapfile -d '' a < <(with --camera-info "$work/nanfx.yaml"); bad "non-finite fx" "finite" "${a[@]}"
mapfile -d '' a < <(with --camera-info "$work/negfx.yaml"); bad "negative fx" "fx" "${a[@]}"
mapfile -d '' a < <(with --extrinsics "$work/badquat.yaml"); bad "non-unit quaternion" "unit length" "${a[@]}"
mapfile -d '' a < <(with --extrinsics "$work/none.yaml");   bad "missing extrinsics" "none.yaml" "${a[@]}"
mapfile -d '' a < <(with --q "1,2,3");                      bad "wrong q size" "--q" "${a[@]}"
mapfile -d '' a < <(with --q "1,x,3");                      bad "q not numbers" "--q" "${a[@]}"
bad "negative rho" "rho" "${args[@]}" --rho -1
echo "script_distances: all checks passed"
