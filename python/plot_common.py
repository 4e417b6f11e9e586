"""What the figure scripts of a setik output directory share: pyplot without a display, the
directory from the command line, and its JSON files.

Exit code 3 when matplotlib is missing (setik reports how to install it); 2 on a bad command line.
"""
import json
import os
import sys


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed); exits 3 when it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit(3)
    return plt


def output_dir(script):
    """The one argument, DIR; prints the usage of `script` and exits 2 without it."""
    if len(sys.argv) != 2:
        print("usage: %s DIR" % script, file=sys.stderr)
        sys.exit(2)
    return sys.argv[1]


def load_json(out_dir, name):
    """The JSON file DIR/name."""
    with open(os.path.join(out_dir, name)) as f:
        return json.load(f)
