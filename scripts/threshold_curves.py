#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""AUC of every descriptor as a curve over the ground-truth threshold, and the first paper's
three claims checked at each threshold (issue 19: a ground truth that does not decide the verdict).

    scripts/threshold_curves.py DB --cli build/release/bin/descry --people 7-13 --out DIR \\
        [--descriptors shvr,amrg,amrg_r2,mds,srg] [--threads 2] [--pairs within] [--md FILE]

For each descriptor it runs `descry roc DB --people P --windows 0,9` with a sweep of relative
thresholds nu (a pair is similar when d / d_max < nu: 0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2) and
absolute ones (d < 1, 2, 5, 10 cm), d being the mean distance of corresponding vertices. It writes DIR/<name>.json (the
raw `roc` output), DIR/auc_nu.png and DIR/auc_distance.png (AUC against the threshold, N_t = 0
solid and 9 dashed), and a Markdown section (--md, default stdout) with the AUC tables and, per
threshold, whether each claim holds:

1. SHvr and aMRG are comparable: |AUC(SHvr) - AUC(aMRG)| <= --margin (default 0.02), at N_t = 0
   and at N_t = 9 (aMRG: the descriptor named `amrg`, today's default; `amrg_r2` is plotted and
   tabulated only);
2. both are above MDS: AUC(SHvr) > AUC(MDS) and AUC(aMRG) > AUC(MDS), at N_t = 0 and 9;
3. time filtering helps: AUC(N_t = 9) > AUC(N_t = 0), for each descriptor.

Settings per descriptor are those of scripts/reproduce.sh (listed in DESCRIPTORS below); the
descriptors are cached in DIR/cache (or --cache), so a rerun costs only the pairs; --reuse takes
the raw outputs of an earlier run from DIR and only redraws. Needs python3-matplotlib.
"""
import argparse
import json
import os
import subprocess
import sys
import time

# name -> (label, `descry roc` arguments); the settings of scripts/reproduce.sh.
DESCRIPTORS = {
    "shvr": ("SHvr", ["--descriptor", "shvr", "--set", "grid=100"]),
    "amrg": ("aMRG (default)", ["--descriptor", "amrg"]),
    "amrg_r2": ("aMRG, R = 2 (the paper's)", ["--descriptor", "amrg", "--set", "resolution=2",
                                             "--set", "min_leaf_area=0"]),
    "mds": ("MDS", ["--descriptor", "mds", "--set", "method=landmark", "--set", "landmarks=100",
                    "--set", "points=300"]),
    "srg": ("SRG", ["--descriptor", "srg"]),
    "sph": ("SPH", ["--descriptor", "sph"]),
}
NU = [0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2]
DISTANCES = [0.01, 0.02, 0.05, 0.1]
WINDOWS = [0, 9]


def fail(msg):
    sys.exit(f"threshold_curves.py: {msg}")


def ensure_matplotlib():
    """Re-runs this script under the system python3 when the current one lacks matplotlib (a
    python3 of pyenv or a venv first on PATH, as CMake may pick for the tests)."""
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    alt = "/usr/bin/python3"
    if (os.path.exists(alt) and os.path.realpath(alt) != os.path.realpath(sys.executable) and
            subprocess.run([alt, "-c", "import matplotlib"], capture_output=True).returncode == 0):
        os.execv(alt, [alt] + sys.argv)
    fail("needs python3 with matplotlib (Debian: python3-matplotlib)")


def run_roc(a, name):
    out = os.path.join(a.out, f"{name}.json")
    if a.reuse and os.path.exists(out):  # --reuse: redraw from an earlier run's raw output
        with open(out) as f:
            return json.load(f)
    cmd = [a.cli, "roc", a.db] + DESCRIPTORS[name][1] + [
        "--people", a.people, "--pairs", a.pairs, "--windows", ",".join(map(str, WINDOWS)),
        "--gt-threshold", str(max(a.nu)), "--gt-thresholds", ",".join(map(str, a.nu)), "--gt-distances", ",".join(map(str, a.distances)),
        "--threads", str(a.threads), "--cache", a.cache or os.path.join(a.out, "cache"), "--quiet", "--json"]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed:\n{r.stderr.strip()}")
    with open(out, "w") as f:
        f.write(r.stdout)
    print(f"{name}: {time.time() - t0:.1f} s", file=sys.stderr)
    return json.loads(r.stdout)


def auc_table(j):
    """{(window, 'nu'|'d', level): auc or None} of one roc output."""
    t = {}
    for run in j["runs"]:
        for lv in run.get("thresholds", []):
            kind, level = ("nu", lv["gt_threshold"]) if "gt_threshold" in lv else ("d", lv["gt_distance"])
            t[(run["window"], kind, level)] = lv.get("auc")
    return t


def plot(results, kind, levels, path, xlabel):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8.6, 4.2))
    for name, t in results.items():
        colour = f"C{list(DESCRIPTORS).index(name)}"  # one colour per descriptor in every plot
        for w, style in zip(WINDOWS, ("-", "--")):
            xs = [x for x in levels if t.get((w, kind, x)) is not None]
            ax.plot([x * (100 if kind == "d" else 1) for x in xs], [t[(w, kind, x)] for x in xs], style,
                    color=colour, marker="o", ms=3, label=f"{DESCRIPTORS[name][0]}, N_t = {w}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("AUC")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(x):
    return "-" if x is None else f"{x:.3f}"


def level_name(kind, x):
    return f"nu = {x:g}" if kind == "nu" else f"d < {x * 100:g} cm"


def claims(results, kind, x):
    """The three claims' inputs at one threshold: per window, aMRG - SHvr (claim 1) and
    (SHvr - MDS, aMRG - MDS) (claim 2), None where a descriptor is missing; and the descriptors
    with both windows known and those among them that gain from N_t = 9 (claim 3)."""
    def auc(name, w):
        return results.get(name, {}).get((w, kind, x))
    c1, c2 = {}, {}
    for w in WINDOWS:
        s, m, d = auc("shvr", w), auc("amrg", w), auc("mds", w)
        c1[w] = None if s is None or m is None else m - s
        c2[w] = None if None in (s, m, d) else (s - d, m - d)
    known = [n for n in results if None not in (auc(n, 0), auc(n, 9))]
    helped = [n for n in known if auc(n, 9) > auc(n, 0)]
    return c1, c2, known, helped


def verdicts(results, kind, x, margin):
    """The three claims at one threshold: a list of Markdown cells."""
    c1, c2, known, helped = claims(results, kind, x)
    cells = ["-" if c1[w] is None else f"{'yes' if abs(c1[w]) <= margin else 'no'} ({c1[w]:+.3f})"
             for w in WINDOWS]
    cells += ["-" if c2[w] is None else
              f"{'yes' if min(c2[w]) > 0 else 'no'} ({c2[w][0]:+.3f}, {c2[w][1]:+.3f})" for w in WINDOWS]
    if not known:
        cells.append("-")
    else:
        cells.append(f"{len(helped)} of {len(known)}" + (f" ({', '.join(DESCRIPTORS[n][0] for n in helped)})"
                                                         if helped and len(helped) < len(known) else ""))
    return cells


def summary(results, a):
    """The claims in words, counted over all thresholds (each statement computed, never typed)."""
    levels = [(k, x) for k, xs in (("nu", a.nu), ("d", a.distances)) for x in xs]
    per_level = {lv: claims(results, *lv) for lv in levels}
    L = ["In short (counted over the " + str(len(levels)) + " thresholds):", ""]
    for w in WINDOWS:
        d = [(lv, c[0][w]) for lv, c in per_level.items() if c[0][w] is not None]
        if not d:
            continue
        above = [level_name(*lv) for lv, v in d if v > a.margin]
        close = [level_name(*lv) for lv, v in d if abs(v) <= a.margin]
        below = [level_name(*lv) for lv, v in d if v < -a.margin]
        L.append(f"- Claim 1 at N_t = {w}: aMRG within {a.margin:g} of SHvr at {len(close)} of {len(d)} "
                 f"thresholds ({', '.join(close) or 'none'}); above SHvr at {len(above)} "
                 f"({', '.join(above) or 'none'}); below at {len(below)} ({', '.join(below) or 'none'}).")
    for w in WINDOWS:
        b = [(lv, min(c[1][w]) > 0) for lv, c in per_level.items() if c[1][w] is not None]
        if b:
            fails = [level_name(*lv) for lv, v in b if not v]
            L.append(f"- Claim 2 at N_t = {w}: SHvr and aMRG both above MDS at {len(b) - len(fails)} of {len(b)} "
                     f"thresholds" + (f" (not at {', '.join(fails)})." if fails else "."))
    parts = []
    for n in results:
        known = [lv for lv, c in per_level.items() if n in c[2]]
        if known:
            gains = sum(1 for lv in known if n in per_level[lv][3])
            parts.append(f"{DESCRIPTORS[n][0]} at {gains} of {len(known)}")
    if parts:
        L.append("- Claim 3: time filtering (N_t = 9 against 0) raises the AUC of " + "; ".join(parts) + ".")
    return L


def markdown(a, results, raw):
    first = next(iter(raw.values()))
    L = [f"Database `{a.db}`, people {a.people} ({first['frames']} frames, {first['pairs']} {a.pairs} pairs,"
         f" d_max = {first['gt_max_distance']:.3f} m over them). Command: `scripts/threshold_curves.py "
         f"{a.db} --people {a.people} --pairs {a.pairs} --descriptors {','.join(results)} --margin {a.margin:g}`.", ""]
    L += ["![AUC against nu](auc_nu.png) ![AUC against the absolute threshold](auc_distance.png)", ""]
    for w in WINDOWS:
        L += [f"AUC at N_t = {w}:", "", "| threshold | " + " | ".join(DESCRIPTORS[n][0] for n in results) + " |",
              "|---|" + "---|" * len(results)]
        for kind, levels in (("nu", a.nu), ("d", a.distances)):
            for x in levels:
                L.append(f"| {level_name(kind, x)} | " +
                         " | ".join(fmt(results[n].get((w, kind, x))) for n in results) + " |")
        L.append("")
    L += [f"The first paper's claims per threshold (aMRG: today's default; comparable: |AUC difference| <= "
          f"{a.margin:g}; in brackets aMRG - SHvr, and SHvr - MDS, aMRG - MDS):", "",
          "| threshold | 1. comparable, N_t = 0 | 1. comparable, N_t = 9 | 2. above MDS, N_t = 0 | "
          "2. above MDS, N_t = 9 | 3. filtering helps (N_t 9 > 0) |", "|---|---|---|---|---|---|"]
    for kind, levels in (("nu", a.nu), ("d", a.distances)):
        for x in levels:
            L.append(f"| {level_name(kind, x)} | " + " | ".join(verdicts(results, kind, x, a.margin)) + " |")
    L += [""] + summary(results, a)
    L += ["", "Seconds per descriptor (extraction + dissimilarities, cached descriptors reused): " +
          ", ".join(f"{DESCRIPTORS[n][0]} {raw[n]['seconds']:.0f}" for n in results) + "."]
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("db", help="a database folder of `descry synth database`")
    ap.add_argument("--cli", required=True, help="the built descry executable")
    ap.add_argument("--people", default="7-13", help="`descry roc --people`: the held-out people")
    ap.add_argument("--pairs", default="within", choices=["within", "cross", "all"])
    ap.add_argument("--out", required=True, help="folder for the raw JSON, the cache and the plots")
    ap.add_argument("--descriptors", default="shvr,amrg,mds,srg")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--margin", type=float, default=0.02)
    ap.add_argument("--cache", default="", help="descriptor cache folder (default OUT/cache)")
    ap.add_argument("--md", default="", help="write the Markdown section here (default: stdout)")
    ap.add_argument("--reuse", action="store_true",
                    help="take each descriptor's raw output from OUT/<name>.json when present (redraw only)")
    a = ap.parse_args()
    ensure_matplotlib()
    a.nu, a.distances = NU, DISTANCES
    names = [n for n in a.descriptors.split(",") if n]
    if not names:
        fail("--descriptors: give at least one descriptor")
    if not (a.margin >= 0 and a.margin < 1):
        fail(f"--margin: {a.margin} must lie in [0, 1)")
    for n in names:
        if n not in DESCRIPTORS:
            fail(f"--descriptors: unknown '{n}' (known: {', '.join(DESCRIPTORS)})")
    os.makedirs(a.out, exist_ok=True)
    raw = {n: run_roc(a, n) for n in names}
    results = {n: auc_table(j) for n, j in raw.items()}
    plot(results, "nu", a.nu, os.path.join(a.out, "auc_nu.png"), "nu (similar when d / d_max < nu)")
    plot(results, "d", a.distances, os.path.join(a.out, "auc_distance.png"), "absolute threshold (cm)")
    text = markdown(a, results, raw)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
