#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Topology-flip rate of the aMRG's finest Reeb graph on generated walks (issue 19, cut stability).

    scripts/cut_stability.py --cli build/release/bin/descry [--work DIR] [--people 0,1,2] [--frames 80]

Writes one walk per person (`descry synth sequence --person P --motion walk --frames N`) into
WORK/walk_pP (kept between runs), runs `descry reeb WORK/walk_pP --json` for each setting below and
prints a Markdown table of the flip rates (share of consecutive frame pairs whose finest graphs
differ in node or endpoint count), one column per person, plus their mean. These are measurements
on generated walks, not tuned settings.
"""
import argparse
import json
import os
import statistics
import subprocess

# (label, extra arguments of `descry reeb`). The papers' aMRG is R = 2 with the range normalisation;
# today's default is R = 1, range, leaves below 0.003 of the area flattened.
SETTINGS = [
    ("R = 2, range (the papers')", ["--resolution", "2"]),
    ("R = 2, hilaga", ["--resolution", "2", "--normalization", "hilaga"]),
    ("R = 2, fixed: the sequence's range", ["--resolution", "2", "--normalization", "fixed"]),
    ("R = 2, fixed: [0.39, 1.05]", ["--resolution", "2", "--normalization", "fixed", "--mu-lo", "0.39",
                                    "--mu-hi", "1.05"]),
    ("R = 1, range", ["--resolution", "1"]),
    ("R = 1, hilaga", ["--resolution", "1", "--normalization", "hilaga"]),
    ("R = 1, fixed: the sequence's range", ["--resolution", "1", "--normalization", "fixed"]),
    ("R = 1, fixed: [0.39, 1.05]", ["--resolution", "1", "--normalization", "fixed", "--mu-lo", "0.39",
                                    "--mu-hi", "1.05"]),
]
# Small leaves flattened onto their cut (the aMRG's min_leaf_area, a share of the surface area).
for r in ("2", "1"):
    for leaf in ("0.001", "0.003", "0.01", "0.03"):
        SETTINGS.append((f"R = {r}, range, leaves < {leaf} flattened",
                         ["--resolution", r, "--min-leaf-area", leaf]))


def run_json(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", required=True, help="the built descry executable")
    ap.add_argument("--work", default="build/cut-stability", help="folder for the walks")
    ap.add_argument("--people", default="0,1,2,3,4,7,10", help="person indices, comma-separated")
    ap.add_argument("--frames", type=int, default=80)
    ap.add_argument("--only", default="", help="run only the settings whose label contains this text")
    a = ap.parse_args()
    people = [int(p) for p in a.people.split(",")]
    walks = {}
    for p in people:
        walks[p] = os.path.join(a.work, f"walk_p{p}")
        if not os.path.isdir(walks[p]):
            run_json([a.cli, "synth", "sequence", "--person", str(p), "--motion", "walk", "--frames",
                      str(a.frames), "-o", walks[p], "--json"])
    print("| setting | " + " | ".join(f"person {p}" for p in people) + " | mean |")
    print("|---|" + "---|" * (len(people) + 1))
    for label, extra in SETTINGS:
        if a.only not in label:
            continue
        rates = [run_json([a.cli, "reeb", walks[p], "--json"] + extra)["flip_rate"] for p in people]
        print(f"| {label} | " + " | ".join(f"{r:.2f}" for r in rates) + f" | {statistics.mean(rates):.2f} |")


if __name__ == "__main__":
    main()
