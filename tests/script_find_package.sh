#!/usr/bin/env bash
# Installs setik into a temporary prefix and builds a small outside project against it with
# find_package(setik) + setik::setik (tests/consumer), then runs it on an installed robot URDF.
# Arguments (from ctest): source_dir binary_dir setik_cli
set -euo pipefail
src=$1
bin=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"

echo "== installing $bin into $prefix"
cmake --install "$bin" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; exit 1; }
for f in lib/cmake/setik/setikConfig.cmake lib/cmake/setik/setikConfigVersion.cmake \
         include/setik/kinematics.hpp share/setik/robots/j2s7s300.urdf share/setik/robots/iiwa14.urdf; do
  found=$(find "$prefix" -path "$prefix/${f/lib\//*}" -print -quit 2>/dev/null || true)
  [ -n "$found" ] || { echo "FAIL: not installed: $f"; find "$prefix" | head -50; exit 1; }
done

echo "== configuring and building tests/consumer against the install"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
# The consumer is configured from a copy so that nothing is written into the source tree, and
# only the temporary prefix is searched for setik.
cp -r "$src/tests/consumer" "$tmp/consumer"
cmake -S "$tmp/consumer" -B "$tmp/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$tmp/configure.log" 2>&1 \
  || { cat "$tmp/configure.log"; exit 1; }
grep -q "from $prefix/" "$tmp/configure.log" || { echo "FAIL: setik not found in the prefix"; cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/build" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }

echo "== running the consumer"
urdf=$(find "$prefix" -path "*/share/setik/robots/j2s7s300.urdf" -print -quit)
out=$("$tmp/build/setik_consumer" "$urdf")
echo "$out"
# All joints at pi: the Jaco2 stands straight up, tip 1.2603 m above the base (sum of the
# joint offsets along the arm; see tests/script_inspect.sh).
echo "$out" | /usr/bin/python3 -c '
import sys
lines = sys.stdin.read().splitlines()
assert lines[0].startswith("robot j2s7s300, 7 joints, tip j2s7s300_end_effector"), lines[0]
p = [float(v) for v in lines[1].split()[1:]]
assert abs(p[2] - 1.2603) < 1e-5, p
'
# The installed library rejects bad input with setik::Error.
rc=0
"$tmp/build/setik_consumer" "$prefix/no_such.urdf" 2>"$tmp/err.txt" || rc=$?
[ "$rc" -eq 2 ] && grep -q "cannot open" "$tmp/err.txt" || { echo "FAIL: bad input: exit $rc: $(cat "$tmp/err.txt")"; exit 1; }
echo "script_find_package: passed"
