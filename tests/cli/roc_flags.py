#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""What `descry roc`'s --people lists, ground-truth sweeps and pair sets compute, on a tiny
generated database (3 people x 2 motions x 6 frames):

- `--people 0-1` and `--people 0,1` select what `--people 2` does (same AUC and pairs);
  `--people 1-2` names person_01 and person_02;
- a sweep level equal to the main ground truth reproduces its AUC and counts, for every N_t;
- `--pairs cross` counts every pair of frames of the two motions of each person (3 x 6 x 6), `all`
  the within pairs plus those, and `within` (given explicitly) the default's numbers.

    tests/cli/roc_flags.py --cli build/bin/descry
"""
import json
import subprocess

from tiny_database import check as check_named, with_tiny_database


def check(cond, msg):
    check_named("roc_flags", cond, msg)


def checks(cli, db, tmp):
    def roc(*args):
        p = subprocess.run([cli, "roc", db, "--descriptor", "extent", "--json", "--quiet", *args],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check(p.returncode == 0, f"roc {' '.join(args)} failed: {p.stderr}")
        return json.loads(p.stdout)

    first2 = roc("--people", "2")
    for spec in ("0-1", "0,1", "1,0"):
        j = roc("--people", spec)
        check(j["auc"] == first2["auc"] and j["pairs"] == first2["pairs"], f"--people {spec} differs from 2")
        check(j["people"] == 2 and "people_chosen" in j, f"--people {spec}: people keys")
    check("people_chosen" not in first2, "--people N printed people_chosen")
    check(roc("--people", "1-2")["people_chosen"] == ["person_01", "person_02"], "--people 1-2 names")

    main_nu = roc("--windows", "0,1", "--gt-thresholds", "0.05,0.1")
    main_m = roc("--windows", "0,1", "--gt-distance", "0.02", "--gt-distances", "0.02")
    for j, k in ((main_nu, 1), (main_m, 0)):
        for r in j["runs"]:
            t = r["thresholds"][k]
            check(t["auc"] == r["auc"] and t["positives"] == r["positives"] and t["negatives"] == r["negatives"],
                  f"sweep level differs from the main ground truth at N_t = {r['window']}")

    within = roc()
    check(roc("--pairs", "within")["auc"] == within["auc"], "--pairs within differs from the default")
    cross = roc("--pairs", "cross", "--gt-threshold", "0.9")
    both = roc("--pairs", "all", "--gt-threshold", "0.9")
    check(cross["pairs"] == 3 * 6 * 6, f"cross pairs {cross['pairs']}, expected 108")
    check(both["pairs"] == within["pairs"] + cross["pairs"], "all != within + cross pairs")
    check(cross["pair_set"] == "cross" and "pair_set" not in within, "pair_set key")
    print("roc_flags: OK")


if __name__ == "__main__":
    with_tiny_database(3, "walk,sneak", 6, 200, checks)
