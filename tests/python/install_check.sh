#!/usr/bin/env bash
# Installs setik into a temporary prefix and imports the installed Python package with Debian's
# interpreter from outside the build tree: the package sits in <prefix>/lib/python3/dist-packages
# and its extension loads the installed libsetik through its $ORIGIN-relative RPATH.
# Arguments (from ctest): binary_dir python_install_dir (relative to the prefix) python
set -euo pipefail
bin=$1
pydir=$2
python=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
cmake --install "$bin" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; exit 1; }
for f in "$pydir/setik/__init__.py" share/setik/python/plot_run.py share/setik/python/plot_sweep.py \
  share/setik/python/plot_compare.py share/setik/python/plot_common.py; do
  [ -f "$prefix/$f" ] || { echo "FAIL: not installed: $f"; find "$prefix" | head -50; exit 1; }
done
ext=$(find "$prefix/$pydir/setik" -name '_setik*.so')
[ -n "$ext" ] || { echo "FAIL: no extension in $prefix/$pydir/setik"; exit 1; }
readelf -d "$ext" | grep -E 'R(UN)?PATH' | grep -q '\$ORIGIN/' || { echo "FAIL: no \$ORIGIN rpath"; readelf -d "$ext"; exit 1; }
cd "$tmp"
env -u LD_LIBRARY_PATH PYTHONPATH="$prefix/$pydir" PREFIX="$prefix" "$python" -c '
import os, setik
prefix = os.environ["PREFIX"]
assert setik.__file__.startswith(prefix), setik.__file__
libs = {line.split()[-1] for line in open("/proc/self/maps") if "libsetik.so" in line}
assert libs and all(l.startswith(prefix) for l in libs), libs
urdf = os.path.join(prefix, "share/setik/robots/j2s7s300.urdf")
model = setik.RobotModel.from_urdf_file(urdf)
tip = model.link_pose([3.141592653589793] * 7, model.tip_link)[:3, 3]
assert abs(tip[2] - 1.2603) < 1e-5, tip  # all joints at pi: the arm stands straight up
try:
    setik.RobotModel.from_urdf_file(os.path.join(prefix, "no_such.urdf"))
    raise SystemExit("no error")
except setik.Error as e:
    assert "cannot open" in str(e), e
print("installed setik", setik.__version__, "from", os.path.dirname(setik.__file__), "with", sorted(libs)[0])
'
echo "python_install: passed"
