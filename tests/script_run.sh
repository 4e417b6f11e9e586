#!/usr/bin/env bash
# setik run end to end on bad input: a missing file, a non-YAML file, a typo'd key and a missing
# URDF each exit 2 with one "setik: error:" line naming the file and the key; --help lists run.
# (The case studies themselves are checked by test_case_studies.)
# Args: source_dir binary_dir setik_cli
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/support/cli_script.sh"

expect_error missing "nope.yaml: file not found" -- run "$work/nope.yaml" --out "$work/o"
printf '\x89PNG\r\n\x1a\n\0\0\0' > "$work/image.yaml"
expect_error binary "image.yaml: is a binary file" -- run "$work/image.yaml" --out "$work/o"
sed 's/^duration_s: 75/duratoin_s: 75/' "$src/scenarios/case_study_1.yaml" > "$work/typo.yaml"
sed -i "s#\.\./robots/j2s7s300.urdf#$src/robots/j2s7s300.urdf#" "$work/typo.yaml"
expect_error typo "typo.yaml: duration_s: missing (required); found the unknown key .duratoin_s." -- run "$work/typo.yaml" --out "$work/o"
sed 's#urdf: \.\./robots/j2s7s300.urdf#urdf: robots/none.urdf#' "$src/scenarios/case_study_1.yaml" > "$work/nourdf.yaml"
expect_error urdf "nourdf.yaml: robot.urdf: file not found" -- run "$work/nourdf.yaml" --out "$work/o"
# Plotting without matplotlib: the script says so (exit 3) and setik run turns that into one line,
# exit 1, with log.csv and summary.json still written.
sed -e 's/^duration_s: 75/duration_s: 0.5/' -e "s#\.\./robots/j2s7s300.urdf#$src/robots/j2s7s300.urdf#" \
  "$src/scenarios/case_study_1.yaml" > "$work/short.yaml"
set +e
/usr/bin/python3 -S "$src/python/plot_run.py" "$work" 2> "$work/err"; rc=$?
set -e
[[ $rc -eq 3 ]] || fail "plot_run.py without matplotlib: exit $rc, expected 3"
grep -q "needs matplotlib" "$work/err" || fail "plot_run.py: no clear message"
printf 'import sys\nsys.stderr.write("no matplotlib\\n")\nsys.exit(3)\n' > "$work/fake_plot.py"
set +e
SETIK_PLOT_SCRIPT="$work/fake_plot.py" "$cli" run "$work/short.yaml" --out "$work/short" --quiet > /dev/null 2> "$work/err"; rc=$?
set -e
[[ $rc -eq 1 ]] || { cat "$work/err"; fail "run with a failing plot: exit $rc, expected 1"; }
grep -q "setik: error: plotting needs matplotlib" "$work/err" || { cat "$work/err"; fail "no matplotlib message"; }
[[ -s "$work/short/log.csv" && -s "$work/short/summary.json" ]] || fail "log/summary not written"
# A likely unit mistake is a warning naming the file and field (the run goes on); a stalled
# camera makes the supervisor stop, and the report says so by reason; log.csv has names.
sed -e 's/^duration_s: 75/duration_s: 3/' -e 's/  rho_m: 0.5/  rho_m: 0.38/' \
  -e "s#\.\./robots/j2s7s300.urdf#$src/robots/j2s7s300.urdf#" "$src/scenarios/case_study_1.yaml" > "$work/warn.yaml"
printf 'faults:\n  stall_camera: [[1, 2]]\n' >> "$work/warn.yaml"
"$cli" run "$work/warn.yaml" --out "$work/warn" --quiet --no-plots --no-replay > "$work/out" 2> "$work/err" \
  || { cat "$work/err"; fail "run with a warning: non-zero exit"; }
grep -q "^setik: warning: .*warn.yaml: controller.hierarchy\[1\].*safety_distance_m: the activation distance .* is beyond the perception radius" "$work/err" \
  || { cat "$work/err"; fail "no warning about rho_m"; }
grep -q "supervisor: 1 stop (first at 1\.[0-9]* s), [0-9.]* s stopped; stops caused by: perception_stale 1" "$work/out" \
  || { cat "$work/out"; fail "the report lacks the supervisor's stop"; }
head -1 "$work/warn/log.csv" | tr , '\n' > "$work/header"
col=$(grep -n '^safety_reasons$' "$work/header" | cut -d: -f1)
cut -d, -f"$col" "$work/warn/log.csv" | sort -u | grep -qx "perception_stale" || fail "log.csv safety_reasons lacks perception_stale"
col=$(grep -n '^safety_state$' "$work/header" | cut -d: -f1)
cut -d, -f"$col" "$work/warn/log.csv" | sort -u | grep -qx "holding" || fail "log.csv safety_state lacks holding"
"$cli" --help | grep -q "run" || fail "--help does not list run"
"$cli" run --help | grep -q -- "--out" || fail "run --help lacks --out"
echo "script_run: ok"
