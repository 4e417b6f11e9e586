#!/usr/bin/env python3
"""Checks that the library's layers only point down.

The library's folders, bottom to top (a folder of include/setik/ and its twin of src/):

    core        include/setik/*.hpp, src/*.cpp: errors, the robot model and kinematics, shapes
                and their distances, the camera model, images, meshes, SIMD dispatch
    yaml        the strict YAML reader every configuration reader uses
    tasks       the tasks of the hierarchy
    control     the controller, the solver, the supervisor, the control laws
    render      the depth renderer
    perception  depth images to obstacle distances (the self-filter renders the arm)
    online      the live loop: ControlLoop, LivePerception, the configuration sections both
                the simulator and a real cell read
    sim         the simulator built around the live loop: world, people, cameras, faults, judge
    studies     sweeps, the randomized cell, controller comparisons (on the simulator)
    report      the replay page, plots (of runs and studies)

Rules, each a failure naming the file and line:
  1. A library file includes "setik/<folder>/..." only for a folder at or below its own.
  2. A library file includes a private header (one under src/) only from its own folder.
  3. A public header (include/setik/...) includes no private header.
  4. Files outside the library (tools, bindings, ros, bench, fuzz, tests) include no private
     header of the library.

usage: scripts/check_layers.py [ROOT]    (exit 0: clean; 1: violations, listed)
"""
import pathlib
import re
import sys

LAYERS = ["core", "yaml", "tasks", "control", "render", "perception", "online", "sim", "studies", "report"]
RANK = {name: i for i, name in enumerate(LAYERS)}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
CONSUMERS = ["tools", "bindings", "ros", "bench", "fuzz", "tests", "python"]


def library_folder(rel: pathlib.PurePosixPath):
    """The layer of a library file (include/setik/... or src/...), or None."""
    parts = rel.parts
    if parts[:2] == ("include", "setik"):
        return parts[2] if len(parts) > 3 else "core"
    if parts[:1] == ("src",):
        return parts[1] if len(parts) > 2 else "core"
    return None


def check(root: pathlib.Path):
    problems = []
    files = [p for p in root.rglob("*") if p.suffix in (".hpp", ".cpp", ".h") and p.is_file()]
    for path in sorted(files):
        rel = pathlib.PurePosixPath(path.relative_to(root).as_posix())
        if rel.parts[0].startswith("build") or rel.parts[0].startswith("."):
            continue
        folder = library_folder(rel)
        consumer = rel.parts[0] in CONSUMERS
        if folder is None and not consumer:
            continue
        for lineno, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            where = f"{rel}:{lineno}: #include \"{target}\""
            if target.startswith("setik/"):
                tparts = target.split("/")
                tfolder = tparts[1] if len(tparts) > 2 else "core"
                if folder is not None:
                    if tfolder not in RANK:
                        problems.append(f"{where}: '{tfolder}' is not a known layer ({', '.join(LAYERS)})")
                    elif folder in RANK and RANK[tfolder] > RANK[folder]:
                        problems.append(f"{where}: {folder} includes {tfolder}, a layer above it")
                continue
            # A relative include: resolve it against the including file.
            resolved = (path.parent / target).resolve()
            try:
                trel = pathlib.PurePosixPath(resolved.relative_to(root.resolve()).as_posix())
            except ValueError:
                continue
            if trel.parts[:1] != ("src",):
                continue  # a file of the same consumer (tools' own headers, test support)
            if consumer:
                problems.append(f"{where}: outside the library, includes the library's private {trel}")
            elif rel.parts[0] == "include":
                problems.append(f"{where}: a public header includes the private {trel}")
            elif library_folder(trel) != folder:
                problems.append(f"{where}: includes {trel}, private to {library_folder(trel)}")
        if folder is not None and folder not in RANK:
            problems.append(f"{rel}: folder '{folder}' is not a known layer ({', '.join(LAYERS)})")
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} include(s) break the layers (scripts/check_layers.py)")
        return 1
    print("layers: every include points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
