#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Tunes a descriptor's settings on training people and reports them on held-out people.

The protocol (docs/results.md, "Tuning protocol"):

1. The search space is a set of `--set` keys of one registered descriptor, each with a list of
   values (--space JSON or repeated --grid KEY=V1,V2,...). The candidates are the current
   default (no --set from the space) and every combination of the space (--search grid), or
   --samples distinct combinations drawn with --seed (--search random).
2. Every candidate is scored on the TRAINING people only (--train, passed to `descry roc
   --people`): the mean AUC over every N_t of --windows and every ground-truth level of
   --gt-thresholds / --gt-distances (the main --gt-threshold when neither is given). Levels
   leaving one class empty on the training people have no AUC for any candidate and are left
   out of the mean.
3. The chosen setting is the candidate with the best training score (ties: the earlier one, the
   default first). Only then are the default and the chosen setting run on the HELD-OUT people
   (--test); their numbers are reported, never used to choose.

Every `descry roc` command run is written to --log (one JSON object per line: phase "search" or
"heldout", argv), so that the separation can be checked afterwards. Descriptors are cached in
--cache (default: a folder next to --json); the cache key holds the descriptor's parameters, so
one folder serves every setting.

Writes --json (search space, every candidate's training scores, the chosen setting, held-out
AUCs of default and chosen) and --md (the same as Markdown tables).

    scripts/tune.py DB --descriptor amrg --grid resolution=1,2 --grid c=0.5,1 \\
        --train 0-6 --test 7-13 --windows 0,9 --gt-thresholds 0.05,0.1,0.2 \\
        --threads 1 --json tune.json --md tune.md --log tune.log
"""
import argparse
import itertools
import json
import os
import random
import subprocess
import sys
import time


def fail(msg):
    sys.exit(f"tune.py: {msg}")


def people_indices(spec, flag):
    """The 0-based person indices of a --people value: "N" (the first N) or indices and
    inclusive ranges ("7-13", "0,2,5", "0-2,9"), as `descry roc --people` reads them."""
    spec = spec.strip()
    if spec.isdigit():
        n = int(spec)
        if n < 1:
            fail(f"{flag}: '{spec}' must be at least 1")
        return list(range(n))
    out = []
    for tok in spec.split(","):
        a, _, b = tok.partition("-")
        if not a.isdigit() or (b and not b.isdigit()) or (tok.endswith("-")):
            fail(f"{flag}: '{tok}' is neither an index nor a range A-B (in '{spec}')")
        lo, hi = int(a), int(b) if b else int(a)
        if hi < lo:
            fail(f"{flag}: the range '{tok}' is empty")
        for i in range(lo, hi + 1):
            if i in out:
                fail(f"{flag}: person {i} is chosen twice in '{spec}'")
            out.append(i)
    return out


def parse_space(args):
    """The search space: key -> list of values (as strings, passed to --set KEY=VALUE)."""
    space = {}
    if args.space:
        text = args.space
        if os.path.isfile(text):
            with open(text) as f:
                text = f.read()
        try:
            j = json.loads(text)
        except ValueError as e:
            fail(f"--space: not JSON or a JSON file: {e}")
        if not isinstance(j, dict) or not j:
            fail("--space: expected a non-empty JSON object {key: [values]}")
        for k, v in j.items():
            if not isinstance(v, list) or not v:
                fail(f"--space: the values of '{k}' are not a non-empty list")
            space[k] = [json.dumps(x) if not isinstance(x, str) else x for x in v]
    for g in args.grid or []:
        k, eq, vals = g.partition("=")
        if not eq or not k or not vals or "" in vals.split(","):
            fail(f"--grid: expected KEY=V1,V2,..., got '{g}'")
        space[k] = vals.split(",")
    if not space:
        fail("no search space: give --space or --grid")
    for k, vals in space.items():
        if len(set(vals)) != len(vals):
            fail(f"search space: '{k}' lists a value twice")
    return space


def candidates(space, search, samples, seed):
    """The default ({}) then the combinations of the space (all, or `samples` drawn with `seed`)."""
    keys = list(space)
    combos = [dict(zip(keys, vals)) for vals in itertools.product(*(space[k] for k in keys))]
    if search == "random":
        rng = random.Random(seed)
        combos = rng.sample(combos, min(samples, len(combos)))
    return [{}] + combos


def setting_name(s):
    return "default" if not s else " ".join(f"{k}={v}" for k, v in s.items())


class Runner:
    """Runs `descry roc ... --json` and logs every command."""

    def __init__(self, args):
        self.args = args
        self.log = open(args.log, "w") if args.log else None

    def roc(self, setting, people, phase):
        a = self.args
        argv = [a.descry, "roc", a.database, "--descriptor", a.descriptor, "--json", "--quiet", "--people", people]
        for kv in a.set or []:
            argv += ["--set", kv]
        for k, v in setting.items():
            argv += ["--set", f"{k}={v}"]
        if a.windows:
            argv += ["--windows", a.windows]
        if a.gt_thresholds:
            argv += ["--gt-thresholds", a.gt_thresholds]
        if a.gt_distances:
            argv += ["--gt-distances", a.gt_distances]
        for flag, v in (("--pairs", a.pairs), ("--motions", a.motions), ("--threads", a.threads),
                        ("--exclude-band", a.exclude_band)):
            if v is not None:
                argv += [flag, str(v)]
        if a.exclude_window:
            argv.append("--exclude-window")
        if a.cache:
            argv += ["--cache", a.cache]
        if self.log:
            self.log.write(json.dumps({"phase": phase, "setting": setting, "people": people, "argv": argv}) + "\n")
            self.log.flush()
        t0 = time.monotonic()
        p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            fail(f"{' '.join(argv)} failed ({p.returncode}): {p.stderr.strip()}")
        try:
            j = json.loads(p.stdout)
        except ValueError as e:
            fail(f"{' '.join(argv)} printed no JSON: {e}")
        j["_wall_seconds"] = time.monotonic() - t0
        return j


def aucs(j):
    """{(N_t, level): AUC or None} of one roc JSON: every run (N_t) and level."""
    out = {}
    for r in j.get("runs", [j]):
        w = r["window"]
        if "thresholds" in r:
            for t in r["thresholds"]:
                lvl = f"nu={t['gt_threshold']}" if "gt_threshold" in t else f"d<{t['gt_distance']}m"
                out[(w, lvl)] = t.get("auc")  # absent where the level leaves one class empty
        else:
            lvl = f"nu={j['gt_threshold']}" if "gt_threshold" in j else f"d<{j['gt_distance']}m"
            out[(w, lvl)] = r["auc"]
    return out


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def fmt(x):
    return "n/a" if x is None else f"{x:.4f}"


def key_name(k):
    return f"N_t={k[0]}, {k[1]}"


def write_md(path, r):
    lines = []
    p = lines.append
    p(f"# Tuning {r['descriptor']} on {r['database']}\n")
    p(f"Training people `{r['train']}` ({r['train_people']} people), held-out people `{r['test']}` "
      f"({r['test_people']} people); score: mean training AUC over {len(r['scored'])} (N_t, ground truth) "
      f"combinations; search: {r['search']}"
      + (f" ({r['samples']} samples, seed {r['seed']})" if r["search"] == "random" else "") + ".\n")
    if r["left_out"]:
        p("Left out of the score (no AUC on the training people: one class empty): "
          + ", ".join(r["left_out"]) + ".\n")
    p("Search space:\n")
    p("| key | values |")
    p("|---|---|")
    for k, v in r["space"].items():
        p(f"| `{k}` | {', '.join(v)} |")
    p("")
    p("Training scores (every candidate):\n")
    p("| setting | mean AUC | " + " | ".join(r["scored"]) + " | seconds |")
    p("|---|---|" + "---|" * len(r["scored"]) + "---|")
    for c in r["candidates"]:
        mark = " **(chosen)**" if c["setting"] == r["chosen"] else ""
        p(f"| {setting_name(c['setting'])}{mark} | {fmt(c['score'])} | "
          + " | ".join(fmt(c["aucs"].get(k)) for k in r["scored"]) + f" | {c['seconds']:.1f} |")
    p("")
    h = r["heldout"]
    p(f"Held-out people (chosen: `{setting_name(r['chosen'])}`):\n")
    p("| ground truth | default | chosen | chosen - default |")
    p("|---|---|---|---|")
    for k in h["keys"]:
        d, c = h["default"]["aucs"].get(k), h["chosen"]["aucs"].get(k)
        diff = None if d is None or c is None else c - d
        p(f"| {k} | {fmt(d)} | {fmt(c)} | {'n/a' if diff is None else f'{diff:+.4f}'} |")
    d, c = h["default"]["score"], h["chosen"]["score"]
    p(f"| **mean** | {fmt(d)} | {fmt(c)} | {'n/a' if d is None or c is None else f'{c - d:+.4f}'} |")
    p("")
    p(f"Parameters of the default: `{h['default']['parameters']}`; of the chosen: `{h['chosen']['parameters']}`.\n")
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("database")
    ap.add_argument("--descriptor", required=True)
    ap.add_argument("--space", help="search space: JSON object {key: [values]} or a JSON file")
    ap.add_argument("--grid", action="append", help="KEY=V1,V2,... (repeatable; adds to --space)")
    ap.add_argument("--search", choices=["grid", "random"], default="grid")
    ap.add_argument("--samples", type=int, default=10, help="random search: combinations drawn")
    ap.add_argument("--seed", type=int, default=0, help="random search: seed")
    ap.add_argument("--set", action="append", help="fixed setting KEY=VALUE for every run (repeatable)")
    ap.add_argument("--train", required=True, help="training people (descry roc --people syntax), e.g. 0-6")
    ap.add_argument("--test", required=True, help="held-out people, e.g. 7-13")
    ap.add_argument("--windows", help="N_t values scored, e.g. 0,9 (default: N_t = 0)")
    ap.add_argument("--gt-thresholds", help="ground-truth levels d/d_max < nu scored, e.g. 0.05,0.1,0.2")
    ap.add_argument("--gt-distances", help="absolute levels d < M metres scored, e.g. 0.02,0.05")
    ap.add_argument("--pairs", choices=["within", "cross", "all"])
    ap.add_argument("--motions")
    ap.add_argument("--exclude-band", type=int)
    ap.add_argument("--exclude-window", action="store_true")
    ap.add_argument("--threads", type=int)
    ap.add_argument("--cache", help="descriptor cache folder (default: JSON path + '.cache')")
    ap.add_argument("--no-cache", action="store_true")
    ap.add_argument("--descry", default="descry", help="path of the descry binary")
    ap.add_argument("--json", required=True, dest="out_json")
    ap.add_argument("--md", dest="out_md")
    ap.add_argument("--log", help="every command run, one JSON line each")
    a = ap.parse_args()
    if a.samples < 1:
        fail("--samples must be at least 1")
    train, test = people_indices(a.train, "--train"), people_indices(a.test, "--test")
    if set(train) & set(test):
        fail(f"--train and --test share people {sorted(set(train) & set(test))}")
    space = parse_space(a)
    fixed = {kv.partition("=")[0] for kv in a.set or []}
    if fixed & set(space):
        fail(f"--set fixes {sorted(fixed & set(space))}, which the search space varies")
    if a.no_cache:
        a.cache = None
    elif not a.cache:
        a.cache = a.out_json + ".cache"
    runner = Runner(a)

    # 1-2. Every candidate on the training people.
    cands = []
    for s in candidates(space, a.search, a.samples, a.seed):
        j = runner.roc(s, a.train, "search")
        cands.append({"setting": s, "aucs": aucs(j), "seconds": j["_wall_seconds"],
                      "parameters": j.get("parameters")})
        print(f"tune.py: {setting_name(s)}: {cands[-1]['aucs']}", file=sys.stderr)
    keys = list(cands[0]["aucs"])
    scored = [k for k in keys if all(c["aucs"].get(k) is not None for c in cands)]
    left_out = [key_name(k) for k in keys if k not in scored]
    if not scored:
        fail("no (N_t, ground truth) combination has an AUC on the training people")
    for c in cands:
        c["score"] = mean(c["aucs"][k] for k in scored)
    best = max(range(len(cands)), key=lambda i: (cands[i]["score"], -i))
    chosen = cands[best]["setting"]

    # 3. Only now the held-out people: default and chosen.
    held = {"default": runner.roc({}, a.test, "heldout")}
    held["chosen"] = held["default"] if not chosen else runner.roc(chosen, a.test, "heldout")
    hkeys = list(aucs(held["default"]))
    heldout = {"keys": [key_name(k) for k in hkeys]}
    for name, j in held.items():
        x = aucs(j)
        heldout[name] = {"setting": {} if name == "default" else chosen, "parameters": j.get("parameters"),
                         "aucs": {key_name(k): x[k] for k in hkeys},
                         "score": mean(x[k] for k in hkeys),
                         "seconds": j["_wall_seconds"], "frames": j.get("frames"),
                         "sequences": j.get("sequences")}

    def keyed(c):
        return {**c, "aucs": {key_name(k): v for k, v in c["aucs"].items()}}

    r = {"descriptor": a.descriptor, "database": a.database, "train": a.train, "test": a.test,
         "train_people": len(train), "test_people": len(test), "search": a.search, "samples": a.samples,
         "seed": a.seed, "fixed_settings": a.set or [], "space": space, "scored": [key_name(k) for k in scored],
         "left_out": left_out, "candidates": [keyed(c) for c in cands], "chosen": chosen,
         "chosen_training_score": cands[best]["score"], "heldout": heldout, "cache": a.cache}
    with open(a.out_json, "w") as f:
        json.dump(r, f, indent=2)
        f.write("\n")
    if a.out_md:
        write_md(a.out_md, r)
    print(f"tune.py: chosen {setting_name(chosen)} (training {fmt(cands[best]['score'])}); held-out "
          f"default {fmt(heldout['default']['score'])}, chosen {fmt(heldout['chosen']['score'])}", file=sys.stderr)


if __name__ == "__main__":
    main()
