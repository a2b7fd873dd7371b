#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""End-to-end check of scripts/tune.py's protocol on a tiny generated database.

Generates 4 people x 2 motions x 8 frames with `descry synth database`, tunes a descriptor
over a two-value grid on people 0-1 and reports on people 2-3, then checks from --log and the
JSON that: every search command got the training people and no held-out person; the held-out
commands come after every search command and are exactly default and chosen; the chosen
setting is the candidate with the best training score; the Markdown table names it. Also
checks that overlapping --train/--test is refused.

    tests/cli/tune_protocol.py --cli build/bin/descry
"""
import json
import os
import subprocess
import sys

from tiny_database import check as check_named, with_tiny_database

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TUNE = os.path.join(ROOT, "scripts", "tune.py")


def check(cond, msg):
    check_named("tune_protocol", cond, msg)


def people_of(argv):
    return argv[argv.index("--people") + 1]


def checks(cli, db, tmp):
    out, log, md = (os.path.join(tmp, n) for n in ("tune.json", "tune.log", "tune.md"))
    cmd = [sys.executable, TUNE, db, "--descriptor", "shvr", "--grid", "grid=12,20", "--train", "0-1",
           "--test", "2-3", "--windows", "0,1", "--gt-thresholds", "0.1,0.3", "--gt-distances", "0.05",
           "--threads", "1", "--descry", cli, "--json", out, "--md", md, "--log", log]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, f"tune.py failed: {p.stderr}")
    with open(out) as f:
        r = json.load(f)
    with open(log) as f:
        runs = [json.loads(line) for line in f]
    phases = [x["phase"] for x in runs]
    # Search first (default + 2 grid points), then held-out (default + chosen unless chosen is default).
    n_search = phases.count("search")
    check(n_search == 3, f"expected 3 search runs, got {n_search}")
    check(phases[:n_search] == ["search"] * n_search, "a held-out run came before the end of the search")
    check(all(p == "heldout" for p in phases[n_search:]), "unexpected phases")
    for x in runs:
        want = "0-1" if x["phase"] == "search" else "2-3"
        check(people_of(x["argv"]) == want, f"{x['phase']} run got --people {people_of(x['argv'])}")
        check(x["argv"].count("--people") == 1, "--people passed twice")
        check("--cache" in x["argv"], "no --cache passed")
    # The chosen setting is the best training score (the earliest on ties).
    scores = [c["score"] for c in r["candidates"]]
    best = scores.index(max(scores))
    check(r["candidates"][best]["setting"] == r["chosen"], "chosen is not the best training candidate")
    check(r["chosen_training_score"] == max(scores), "chosen training score differs")
    held = [x["setting"] for x in runs[n_search:]]
    check(held[0] == {}, "the first held-out run is not the default")
    check(held[1:] == ([] if r["chosen"] == {} else [r["chosen"]]), "held-out runs are not default + chosen")
    # Every candidate was scored on the same (N_t, level) keys: 2 windows x 3 levels.
    check(len(r["scored"]) + len(r["left_out"]) == 6, f"scored keys {r['scored']} left out {r['left_out']}")
    for c in r["candidates"]:
        vals = [c["aucs"][k] for k in r["scored"]]
        check(all(0 <= v <= 1 for v in vals), f"AUC out of [0, 1]: {vals}")
        check(abs(c["score"] - sum(vals) / len(vals)) < 1e-12, "score is not the mean training AUC")
    for name in ("default", "chosen"):
        check(set(r["heldout"][name]["aucs"]) == set(r["heldout"]["keys"]), f"held-out {name} keys")
    with open(md) as f:
        text = f.read()
    check("**(chosen)**" in text and "Held-out people" in text, "the Markdown lacks the chosen row")
    # Overlapping people are refused before any run.
    p = subprocess.run([sys.executable, TUNE, db, "--descriptor", "shvr", "--grid", "grid=12", "--train",
                        "0-2", "--test", "2-3", "--descry", cli, "--json", out], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    check(p.returncode != 0 and "share people" in p.stderr, f"overlap not refused: {p.stderr}")
    print("tune_protocol: OK")


if __name__ == "__main__":
    with_tiny_database(4, "walk,faint", 8, 300, checks)
