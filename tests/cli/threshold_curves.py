#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""End-to-end check of scripts/threshold_curves.py on a tiny generated database.

Generates 4 people x 2 motions x 8 frames, runs the script for SHvr, aMRG and MDS on people 2-3,
and checks that: every descriptor's raw `descry roc` JSON was written with the requested people,
windows and levels; both plots exist and are PNG files; the Markdown has one AUC row per level and
N_t and one verdict row per level; each verdict agrees with the AUCs of the raw JSON (claim 1:
|SHvr - aMRG| <= margin, claim 2: both above MDS, claim 3: how many descriptors gain from N_t = 9).
The summary lines agree with the verdicts, --reuse redraws the same page without running the CLI,
and an unknown descriptor is refused.

    tests/cli/threshold_curves.py --cli build/bin/descry
"""
import json
import os
import subprocess
import sys

from tiny_database import check as check_named, with_tiny_database

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "threshold_curves.py")
NU = [0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2]
DISTANCES = [0.01, 0.02, 0.05, 0.1]


def check(cond, msg):
    check_named("threshold_curves", cond, msg)


def aucs(j):
    t = {}
    for run in j["runs"]:
        for lv in run["thresholds"]:
            key = ("nu", lv["gt_threshold"]) if "gt_threshold" in lv else ("d", lv["gt_distance"])
            t[(run["window"],) + key] = lv.get("auc")
    return t


def expected_verdicts(raw, kind, x, margin):
    a = {n: aucs(j) for n, j in raw.items()}
    out = []
    for w in (0, 9):
        s, m = a["shvr"].get((w, kind, x)), a["amrg"].get((w, kind, x))
        out.append("-" if None in (s, m) else ("yes" if abs(s - m) <= margin else "no"))
    for w in (0, 9):
        s, m, d = (a[n].get((w, kind, x)) for n in ("shvr", "amrg", "mds"))
        out.append("-" if None in (s, m, d) else ("yes" if s > d and m > d else "no"))
    known = [n for n in a if None not in (a[n].get((0, kind, x)), a[n].get((9, kind, x)))]
    helped = [n for n in known if a[n][(9, kind, x)] > a[n][(0, kind, x)]]
    out.append(f"{len(helped)} of {len(known)}" if known else "-")
    return out


def checks(cli, db, tmp):
    out, md = os.path.join(tmp, "curves"), os.path.join(tmp, "curves.md")
    cmd = [sys.executable, SCRIPT, db, "--cli", cli, "--people", "2-3", "--out", out, "--descriptors",
           "shvr,amrg,mds", "--threads", "1", "--md", md]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, f"threshold_curves.py failed: {p.stderr}")
    raw = {}
    for n in ("shvr", "amrg", "mds"):
        with open(os.path.join(out, f"{n}.json")) as f:
            raw[n] = json.load(f)
        check(raw[n]["people_chosen"] == ["person_02", "person_03"], f"{n}: people {raw[n]['people_chosen']}")
        check([r["window"] for r in raw[n]["runs"]] == [0, 9], f"{n}: windows")
        check(len(raw[n]["runs"][0]["thresholds"]) == len(NU) + len(DISTANCES), f"{n}: levels")
    for png in ("auc_nu.png", "auc_distance.png"):
        with open(os.path.join(out, png), "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG file")
    with open(md) as f:
        lines = f.read().splitlines()
    levels = [("nu", x, f"nu = {x:g}") for x in NU] + [("d", x, f"d < {x * 100:g} cm") for x in DISTANCES]
    for kind, x, name in levels:
        rows = [ln for ln in lines if ln.startswith(f"| {name} |")]
        check(len(rows) == 3, f"{name}: {len(rows)} rows, expected 2 AUC rows and 1 verdict row")
        cells = [c.strip() for c in rows[2].strip("|").split("|")][1:]
        got = [c.split(" (")[0] for c in cells]
        want = expected_verdicts(raw, kind, x, 0.02)
        check(got == want, f"{name}: verdicts {got}, expected {want}")
    # The summary counts agree with the verdict rows: claim 2 at N_t = 0 over all levels.
    yes2 = sum(1 for kind, x, _ in levels if expected_verdicts(raw, kind, x, 0.02)[2] == "yes")
    claim2 = [ln for ln in lines if ln.startswith("- Claim 2 at N_t = 0:")]
    check(len(claim2) == 1 and f"above MDS at {yes2} of {len(levels)} thresholds" in claim2[0],
          f"claim 2 summary {claim2}, expected {yes2} of {len(levels)}")
    check(sum(ln.startswith("- Claim 1 at N_t = ") for ln in lines) == 2, "claim 1 summary lines")
    # --reuse redraws from the raw outputs without running the CLI (a missing --cli would fail).
    md2 = os.path.join(tmp, "curves2.md")
    p = subprocess.run([sys.executable, SCRIPT, db, "--cli", os.path.join(tmp, "no-such-descry"), "--people", "2-3",
                        "--out", out, "--descriptors", "shvr,amrg,mds", "--reuse", "--md", md2],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, f"--reuse failed: {p.stderr}")
    with open(md2) as f:
        check(f.read().splitlines() == lines, "--reuse wrote a different page")
    p = subprocess.run([sys.executable, SCRIPT, db, "--cli", cli, "--out", out, "--descriptors", "shvr,bogus"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode != 0 and "bogus" in p.stderr, f"unknown descriptor not refused: {p.stderr}")
    for bad, needle in ((["--descriptors", ","], "at least one"), (["--margin", "nan"], "--margin"),
                        (["--margin", "-0.1"], "--margin")):
        p = subprocess.run([sys.executable, SCRIPT, db, "--cli", cli, "--out", out] + bad, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        check(p.returncode != 0 and needle in p.stderr, f"{bad} not refused: {p.stderr}")
    print("threshold_curves: OK")


def has_matplotlib():
    for py in (sys.executable, "/usr/bin/python3"):
        if os.path.exists(py) and subprocess.run([py, "-c", "import matplotlib"], capture_output=True).returncode == 0:
            return True
    return False


if __name__ == "__main__":
    if not has_matplotlib():
        print("threshold_curves: skipped, no python3 with matplotlib (Debian: python3-matplotlib)")
        sys.exit(77)  # ctest SKIP_RETURN_CODE
    with_tiny_database(4, "walk,faint", 8, 300, checks)
