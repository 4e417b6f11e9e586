#!/usr/bin/env bash
# setik sweep --shard and setik sweep merge: a sweep of tests/data/sweep_short.yaml run in one
# process, then as 3 shards in separate processes (on other thread counts) and merged. The merged
# sweep.json must hold the same per-run records, compared as written (tests/compare_sweeps.py;
# the runs' measured wall times aside), and the same totals; the figure must be the same PNG.
# Bad shards (bad --shard, overlapping, missing, of other options or of an edited scenario,
# malformed) must each exit 2 with one "setik: error:" line saying what is wrong.
# Args: source_dir binary_dir setik_cli
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/support/cli_script.sh"
scenario=$src/tests/data/sweep_short.yaml
common=(--runs 6 --seed 5 --quiet)

sweep() {  # sweep ARGS...: setik sweep, exit 0 or 1 (1: a run violated — a result, not an error)
  local rc=0
  "$cli" sweep "$@" > "$work/last.out" 2>&1 || rc=$?
  [[ $rc -le 1 ]] || { cat "$work/last.out"; fail "setik sweep $*: exit $rc"; }
}

sweep "$scenario" "${common[@]}" --threads 2 --out "$work/one"
for i in 0 1 2; do
  sweep "$scenario" "${common[@]}" --threads $((i % 2 + 1)) --shard "$i/3" --no-plots --out "$work/s$i"
done
# a shard holds its own block: runs 2 and 3 of 6
/usr/bin/python3 - "$work/s1/sweep.json" <<'PY' || fail "shard 1/3 does not hold runs 2..3"
import json, sys
s = json.load(open(sys.argv[1]))
assert [r["index"] for r in s["per_run"]] == [2, 3] and s["runs"] == 2 and s["options"]["runs"] == 6
assert s["shard"] == {"index": 1, "count": 3, "first": 2, "end": 4}
PY
sweep merge "$work/s2" "$work/s0" "$work/s1/sweep.json" --out "$work/merged"
grep -q "merged from 3 results" "$work/last.out" || { cat "$work/last.out"; fail "no merge summary"; }
/usr/bin/python3 "$src/tests/compare_sweeps.py" "$work/one/sweep.json" "$work/merged/sweep.json" 6 ||
  fail "merged shards differ from the one-process sweep"
cmp "$work/one/min_distance_vs_speed.png" "$work/merged/min_distance_vs_speed.png" ||
  fail "the merged figure differs from the one-process sweep's"

expect_error shard-syntax "--shard: expected I/N" -- sweep "$scenario" --out "$work/x" --shard 2
expect_error shard-index "--shard: the shard index must be within \[0, 2\], got 3" -- \
  sweep "$scenario" --out "$work/x" --shard 3/3
expect_error shard-count "--shard: the shard count must be within \[1, runs = 6\], got 7" -- \
  sweep "$scenario" --out "$work/x" --runs 6 --shard 0/7
expect_error overlap "s0/sweep.json: per_run: run 0 is also in .*s0/sweep.json: the shards overlap" -- \
  sweep merge "$work/s0" "$work/s1" "$work/s2" "$work/s0" --out "$work/x"
expect_error missing "runs 2..3 of the 6 are in none of the given results" -- \
  sweep merge "$work/s0" "$work/s2" --out "$work/x"
# a shard of a sweep with other options (a different seed)
sweep "$scenario" --runs 6 --seed 6 --quiet --shard 1/3 --no-plots --out "$work/seed6"
expect_error options "seed6/sweep.json: options.seed: differs from .*s0/sweep.json" -- \
  sweep merge "$work/s0" "$work/seed6" "$work/s2" --out "$work/x"
# a shard of an edited base scenario, one value changed (one run of it: shard 5/6 holds run 5 only;
# the copy's ../../robots is the source tree's robots/)
mkdir -p "$work/a/b" && ln -s "$src/robots" "$work/robots"
sed 's/tolerance_m: 0.005/tolerance_m: 0.006/' "$scenario" > "$work/a/b/edited.yaml"
sweep "$work/a/b/edited.yaml" "${common[@]}" --shard 5/6 --no-plots --out "$work/edited"
expect_error scenario "edited/sweep.json: scenario: 'sweep_short' (digest [0-9a-f]*) is not the base scenario of" -- \
  sweep merge "$work/s0" "$work/s1" "$work/edited" --out "$work/x"
echo '{"scenario": ' > "$work/bad.json"
expect_error malformed "bad.json: not valid JSON" -- sweep merge "$work/bad.json" --out "$work/x"
expect_error no-dir "nowhere: no such directory or file" -- sweep merge "$work/nowhere" --out "$work/x"
mkdir "$work/empty"
expect_error no-json "empty/sweep.json: cannot be read" -- sweep merge "$work/empty" --out "$work/x"
# The randomized cell (--cell): its shards merge into the one-process sweep too, the per-run
# cell records (cameras, people drawn) and the cell totals included.
cell=(--runs 4 --seed 5 --quiet --cell --duration 1 --no-plots)
sweep "$scenario" "${cell[@]}" --threads 2 --out "$work/cell_one"
sweep "$scenario" "${cell[@]}" --threads 1 --shard 0/2 --out "$work/cell_s0"
sweep "$scenario" "${cell[@]}" --threads 2 --shard 1/2 --out "$work/cell_s1"
sweep merge "$work/cell_s1" "$work/cell_s0" --no-plots --out "$work/cell_merged"
/usr/bin/python3 "$src/tests/compare_sweeps.py" "$work/cell_one/sweep.json" "$work/cell_merged/sweep.json" 4 ||
  fail "merged cell shards differ from the one-process cell sweep"
grep -q '"cell"' "$work/cell_merged/sweep.json" || fail "the merged cell sweep has no cell records"
echo "sweep shards: merged = one process (6 runs, 3 shards); bad shards rejected; the same for a randomized cell"
