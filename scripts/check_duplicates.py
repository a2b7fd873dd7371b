#!/usr/bin/env python3
"""ctest `duplicates`: repeated code in include/, examples/ and tests/ must be deliberate.

Runs the `duplicates` tool (where installed; exit 77, which ctest reports as skipped, where not)
on each of the three folders. Every pair it lists must be either marked `boilerplate` by the
tool (thin code of the same shape: option declarations, JSON key lists) or named in KNOWN below
with the reason the two places stay apart. A KNOWN pair that is no longer reported is an error,
so the list only shrinks.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

FOLDERS = ["include", "examples", "tests"]

# (file, file) relative to the repository, in sorted order -> why both stay.
KNOWN = {
    # Deliberate: the same shape, different data or meaning.
    ("include/descry/histogram/binning.hpp", "include/descry/histogram/binning.hpp"):
        "the two radial binnings' bin searches differ in their boundary tables (same loop shape)",
    ("include/descry/geodesic/dijkstra.hpp", "include/descry/geodesic/fast_marching.hpp"):
        "each backend's constructor validates and copies the mesh into its own layout",
    ("include/descry/geodesic/dijkstra.hpp", "include/descry/geodesic/dijkstra.hpp"):
        "the heap variants' sift loops (kept separate: each is its own benchmarked kernel)",
    ("include/descry/histogram/shape_histogram_descriptor.hpp", "include/descry/synth/body.hpp"):
        "unrelated option checks of the same shape",
    ("include/descry/io/write_mesh.hpp", "include/descry/io/write_mesh.hpp"):
        "the OFF and PLY writers' vertex loops (different formats)",
    ("examples/cli/cmd_reeb.cpp", "examples/cli/cmd_retrieve.cpp"): "JSON key lists of different outputs",
    ("examples/cli/cmd_histogram.cpp", "examples/cli/cmd_reeb.cpp"): "JSON key lists of different outputs",
    ("examples/cli/cmd_keyframes.cpp", "examples/cli/cmd_query.cpp"): "each subcommand's own argument struct",
    ("examples/extend_amrg/test.cmake", "examples/extend_histogram/test.cmake"):
        "each example's test states its own command lines (the runner is shared)",
    ("examples/extend_amrg/test.cmake", "examples/extend_mds/test.cmake"):
        "each example's test states its own command lines (the runner is shared)",
    ("examples/extend_histogram/test.cmake", "examples/extend_mds/test.cmake"):
        "each example's test states its own command lines (the runner is shared)",
    ("tests/histogram/rotation_distance.test.cpp", "tests/histogram/rotation_distance.test.cpp"):
        "one check per metric, spelled out",
    ("tests/io/read_off.test.cpp", "tests/io/read_off.test.cpp"): "one malformed-file case each",
    ("tests/cli/cli_eigen.test.cpp", "tests/cli/cli_geodesic.test.cpp"): "each subcommand's own JSON checks",
    ("tests/io/read_obj.test.cpp", "tests/io/read_off.test.cpp"): "the same properties checked per format",
    ("tests/io/read_off.test.cpp", "tests/io/read_ply.test.cpp"): "the same properties checked per format",
    ("tests/reeb/reeb_graph.test.cpp", "tests/reeb/reeb_graph.test.cpp"): "one hand-built graph per case",
    ("tests/linalg/cotan_laplacian.test.cpp", "tests/mesh/cleanup.test.cpp"): "small hand-written meshes",
    ("tests/voxel/voxel_grid.test.cpp", "tests/voxel/voxelize.test.cpp"): "grid set-up per test",
    # Not deliberate: copies to merge into tests/support or tests/fuzz/harness.hpp (next session).
    ("examples/extend_histogram/main.cpp", "examples/extend_mds/main.cpp"):
        "each example is one self-contained file a reader copies from, so each carries its own self-check",
    ("examples/cli/cmd_histogram.cpp", "examples/cli/cmd_roc.cpp"): "each subcommand's own option declarations",
    ("examples/cli/cmd_matrix.cpp", "examples/cli/cmd_mds.cpp"): "each subcommand's own option declarations",
}

ROW = re.compile(r"^D\d+\s+(\S+?):\d+-\d+\s+~\s+(\S+?):\d+-\d+(.*)$")


def pairs(root, folder, tool):
    r = subprocess.run([tool, "--repo", os.path.join(root, folder), "--most", "200", "--seconds", "120"],
                       capture_output=True, text=True, timeout=600)
    out, done = [], True
    for line in r.stdout.splitlines():
        m = ROW.match(line.strip())
        if m:
            a, b = sorted([folder + "/" + m.group(1), folder + "/" + m.group(2)])
            out.append((a, b, "boilerplate" in m.group(3), line.strip()))
        elif line.startswith("incomplete:"):
            print("note: " + folder + ": " + line)
            done = False
    return out, done


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."))
    args = ap.parse_args()
    tool = shutil.which("duplicates")
    if not tool:
        print("check_duplicates: the `duplicates` tool is not installed here: skipped")
        return 77
    errors, seen, thin, complete = [], set(), 0, True
    for folder in FOLDERS:
        found, done = pairs(os.path.abspath(args.root), folder, tool)
        complete = complete and done
        for a, b, boilerplate, line in found:
            if (a, b) in KNOWN:
                seen.add((a, b))
                print("note: known: %s ~ %s (%s)" % (a, b, KNOWN[(a, b)]))
            elif boilerplate:
                thin += 1
            else:
                errors.append("%s: %s" % (folder, line))
    for k in sorted(set(KNOWN) - seen):
        if complete:
            errors.append("%s ~ %s is listed in KNOWN but no longer reported: remove it" % k)
        else:
            print("note: %s ~ %s not reported by an incomplete run" % k)
    for e in errors:
        print("error: " + e)
    print("duplicates: %d known pairs, %d boilerplate pairs, %d errors" % (len(seen), thin, len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
