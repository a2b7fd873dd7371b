#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Writes docs/results.md (Markdown on stdout) from the raw outputs of scripts/reproduce.sh.

Reads OUT/roc_<d>.json, OUT/rocu_<d>.json (descry roc --windows ... --json),
OUT/retrieve_<d>.json (descry retrieve --json), OUT/times.txt and OUT/synth_*.json. Every number
in the report comes from these files; the statements about the papers' orderings are computed
from them too, so a rerun with other data rewrites them consistently.
"""
import argparse
import datetime
import json
import os

NAMES = {"shvr": "SHvr", "sph": "SPH", "amrg": "aMRG", "mds": "MDS", "srg": "SRG", "extent": "extent (baseline)"}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def fmt(x, nd=3):
    return "n/a" if x is None else f"{x:.{nd}f}"


def retrieval_section(p, ret, descs, plots):
    """Section 3: retrieval on the articulated-shape benchmark, from OUT/retrieve_<d>.json."""
    p("## 3. Retrieval on the articulated-shape benchmark (second paper, Figure 5 and Table 1)\n")
    p("Leave-one-out over all shapes, Princeton Shape Benchmark measures (mean over queries):\n")
    p("| descriptor | NN | first tier | second tier | E-measure | DCG | descriptors (s) | matrix (s) |")
    p("|---|---|---|---|---|---|---|---|")
    for d in descs:
        r = ret[d]
        if not r:
            p(f"| {NAMES.get(d, d)} | missing | | | | | | |")
            continue
        p(f"| {NAMES.get(d, d)} | {fmt(r['nn'])} | {fmt(r['first_tier'])} | {fmt(r['second_tier'])} | "
          f"{fmt(r['e_measure'])} | {fmt(r['dcg'])} | {fmt(r.get('descriptor_seconds'), 1)} | {fmt(r.get('matrix_seconds'), 1)} |")
    p("\nInterpolated precision at recall 0, 0.1, ..., 1:\n")
    rr = next((ret[d] for d in descs if ret[d]), None)
    if rr:
        p("| descriptor | " + " | ".join(f"{x:.1f}" for x in rr["recall"]) + " |")
        p("|---|" + "---|" * len(rr["recall"]))
        for d in descs:
            if ret[d]:
                p(f"| {NAMES.get(d, d)} | " + " | ".join(f"{x:.2f}" for x in ret[d]["precision"]) + " |")
    p(f"\n![precision-recall]({plots}/pr.png)\n")
    have = [d for d in descs if ret[d]]
    if have:
        rank = sorted(have, key=lambda d: -ret[d]["dcg"])
        p("Order by DCG: " + " > ".join(f"{NAMES.get(d, d)} ({fmt(ret[d]['dcg'])})" for d in rank) + ".\n")
        p("What the second paper claims (its Figure 5): on the McGill articulated-shape benchmark its SRG is above "
          "the spherical-harmonic descriptor (Kazhdan et al. 2003) and medial surfaces, and slightly above the Reeb "
          "graph path dissimilarity of its authors' earlier paper, in precision-recall. It did not compare with SHvr, "
          "aMRG or MDS. Of its baselines only the spherical-harmonic descriptor is implemented here (SPH), so that is "
          "the claim this benchmark can check" + ("." if "srg" in have and "sph" in have else
                                                 " (SPH or SRG is missing in this run).") + "\n")
        if "srg" in have and "sph" in have:
            keys = [("nn", "NN"), ("first_tier", "first tier"), ("second_tier", "second tier"), ("e_measure", "E"),
                    ("dcg", "DCG")]
            above = [lab for k, lab in keys if ret["srg"][k] > ret["sph"][k]]
            below = [lab for k, lab in keys if ret["srg"][k] < ret["sph"][k]]
            pr = list(zip(ret["srg"]["precision"], ret["sph"]["precision"]))
            gain = sum(x - y for x, y in pr) / len(pr)
            verdict = "holds here" if not below else "does NOT hold here" if not above else "holds only in part here"
            p(f"SRG against SPH: SRG is higher on {', '.join(above) or 'no measure'} and lower on "
              f"{', '.join(below) or 'no measure'}; its interpolated precision is {gain:+.3f} on average over the "
              f"recall levels. The claim {verdict}, on our synthetic shapes (docs/synth.md), not McGill's.\n")
    for d in ("srg",) + tuple(x for x in descs if x != "srg"):
        r = ret.get(d)
        if not r:
            continue
        cls = r["classes"]
        p(f"Class-by-class mean dissimilarity under {NAMES.get(d, d)} (Table 1 shape: rows = query class; the "
          f"smallest entry of a row should be on the diagonal; here it is in {r['class_table_diagonal_smallest']} of "
          f"{len(cls)} rows):\n")
        p("| | " + " | ".join(cls) + " |")
        p("|---|" + "---|" * len(cls))
        for i, row in enumerate(r["class_table"]):
            cells = []
            best = min((v for v in row if v is not None), default=None)
            for v in row:
                s = "n/a" if v is None else f"{v:.3g}"
                cells.append(f"**{s}**" if v is not None and v == best else s)
            p(f"| {cls[i]} | " + " | ".join(cells) + " |")
        p("")
        break


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    for k in ["full", "people", "frames", "u-people", "u-frames", "per-class", "vertices", "nproc"]:
        ap.add_argument("--" + k, type=int, default=0)
    for k in ["motions", "u-motions", "windows", "descriptors", "settings", "plots", "work", "note"]:
        ap.add_argument("--" + k, default="")
    ap.add_argument("--gt", type=float, default=0.1)
    ap.add_argument("--retrieval-only", action="store_true",
                    help="print only section 3 (retrieval), from OUT/retrieve_<d>.json")
    a = ap.parse_args()
    descs = a.descriptors.split()
    if a.retrieval_only:
        retrieval_section(print, {d: load(os.path.join(a.out, f"retrieve_{d}.json")) for d in descs}, descs,
                          a.plots)
        return
    windows = [int(w) for w in a.windows.split(",")]
    times = {}
    if os.path.exists(os.path.join(a.out, "times.txt")):
        for line in open(os.path.join(a.out, "times.txt")):
            k, _, v = line.strip().partition(" ")
            if v:
                times[k] = float(v)
    roc = {d: load(os.path.join(a.out, f"roc_{d}.json")) for d in descs}
    rocu = {d: load(os.path.join(a.out, f"rocu_{d}.json")) for d in descs}
    rocm = {d: load(os.path.join(a.out, f"rocm_{d}.json")) for d in descs}
    ret = {d: load(os.path.join(a.out, f"retrieve_{d}.json")) for d in descs}
    synth_db = load(os.path.join(a.out, "synth_database.json")) or {}
    synth_u = load(os.path.join(a.out, "synth_unstructured.json")) or {}
    synth_s = load(os.path.join(a.out, "synth_shapes.json")) or {}

    def auc_by_window(j):
        if not j:
            return {}
        runs = j.get("runs", [j])
        return {r["window"]: r for r in runs}

    A = {d: auc_by_window(roc[d]) for d in descs}
    AU = {d: auc_by_window(rocu[d]) for d in descs}
    AM = {d: auc_by_window(rocm[d]) for d in descs}
    p = print
    p("# Results: reproducing the evaluations of both papers\n")
    p(f"Generated by `scripts/reproduce.sh{' --full' if a.full else ''}` on "
      f"{datetime.datetime.utcnow().strftime('%Y-%m-%d %H:%M UTC')} ({a.nproc} cores); "
      f"total wall time {fmt(times.get('total'), 0)} s. Every number below is read from the raw JSON the "
      f"`descry` CLI wrote (`{a.work or 'build/reproduce-data'}/out/`); rerun the command to regenerate this page. "
      "Wall times are upper bounds: nothing else ran heavy work on the machine, but it was not reserved.\n")
    if a.note:
        p(f"Note on this run: {a.note}\n")
    p("## Setup\n")
    red = "" if a.full else " (**reduced**: the paper has 14 people x 28 motions x 100 frames; `--full` runs that)"
    p(f"- Synthetic 3D video (`descry synth database`): {a.people} people x motions [{a.motions}] x {a.frames} "
      f"frames, ~{a.vertices} vertices per mesh, one connectivity per person{red}. "
      f"{synth_db.get('sequences', '?')} sequences.")
    p(f"- Unstructured version (`--unstructured`: every frame re-polygonised from the posed implicit body, "
      f"vertex count varying by 10%, parts merging on contact): {a.u_people} people x [{a.u_motions}] x "
      f"{a.u_frames} frames.")
    p(f"- Articulated-shape benchmark (`descry synth shapes`): {a.per_class} shapes per class, "
      f"{synth_s.get('shapes', '?')} shapes in {synth_s.get('classes') if isinstance(synth_s.get('classes'), int) else len(synth_s.get('classes', [])) or '?'} classes.")
    p(f"- Ground truth: d_ij = mean distance of corresponding vertices after superposing centroids and the best "
      f"rotation about the vertical (synth::ground_truth_matrix); a pair is *similar* when d_ij / d_max < {a.gt} "
      "(d_max over the whole database); with a time filter the same eq. 11 filter is applied to d first "
      "(temporal ground truth). Pairs: the upper triangle of every sequence's self-similarity matrix without "
      "the diagonal, pooled over all people and motions (one global threshold sweep, as Figure 6).")
    p(f"- Time filter: eq. 11 box filter, window 2 N_t + 1, N_t in {windows}, truncated and renormalised at the "
      "sequence ends.")
    p("- Descriptor parameters (the `parameters()` string of each descriptor, as used):\n")
    for d in descs:
        par = (roc[d] or ret[d] or {}).get("parameters", "not run")
        p(f"  - **{NAMES.get(d, d)}**: `{par}`")
    p(f"\n  Command-line settings: `{a.settings}`\n")

    def auc_table(T, title):
        p(f"| descriptor | " + " | ".join(f"AUC N_t={w}" for w in windows) + " | EER N_t=0 | TPR@FPR=0.1 N_t=0 |"
          " descriptors (s) | matrices (s) |")
        p("|---|" + "---|" * (len(windows) + 4))
        for d in descs:
            r = T[d]
            if not r:
                p(f"| {NAMES.get(d, d)} | " + " | ".join("missing" for _ in windows) + " | | | | |")
                continue
            j0 = r.get(windows[0], {})
            src = (roc if T is A else rocu)[d]
            p(f"| {NAMES.get(d, d)} | " + " | ".join(fmt(r.get(w, {}).get("auc")) for w in windows) +
              f" | {fmt(j0.get('eer'))} | {fmt(j0.get('tpr_at_fpr_0.1'))} | {fmt(src.get('descriptor_seconds'), 1)}"
              f" | {fmt(src.get('matrix_seconds'), 1)} |")
        p("")

    p("## 1. ROC on the synthetic 3D video database (first paper, Figure 6)\n")
    any_roc = next((roc[d] for d in descs if roc[d]), None)
    if any_roc:
        p(f"{any_roc.get('sequences')} sequences, {any_roc.get('frames')} frames; per N_t "
          f"{any_roc.get('positives')} similar and {any_roc.get('negatives')} dissimilar pairs at N_t = {windows[0]}.\n")
    auc_table(A, "corresponded")
    p(f"Curves: " + ", ".join(f"![N_t={w}]({a.plots}/roc_nt{w}.png)" for w in windows) + "\n")

    def ordering(T, label):
        lines = []
        have = [d for d in descs if T[d]]
        if not have:
            return ["No descriptor produced a result."]
        w0, w1 = windows[0], windows[-1]
        for w in (w0, w1):
            rank = sorted(have, key=lambda d: -T[d].get(w, {}).get("auc", 0))
            lines.append(f"At N_t = {w} the order by AUC is " +
                         " > ".join(f"{NAMES.get(d, d)} ({fmt(T[d].get(w, {}).get('auc'))})" for d in rank) + ".")
        if "shvr" in have and "amrg" in have:
            diff = T["shvr"].get(w0, {}).get("auc", 0) - T["amrg"].get(w0, {}).get("auc", 0)
            comparable = abs(diff) < 0.03
            lines.append(f"SHvr vs aMRG at N_t = {w0}: difference {diff:+.3f} -> "
                         f"{'comparable (|diff| < 0.03), as the paper reports' if comparable else 'NOT comparable (the paper reports them comparable)'}.")
        if "mds" in have:
            for o in ("shvr", "amrg"):
                if o in have:
                    better = all(T[o].get(w, {}).get("auc", 0) > T["mds"].get(w, {}).get("auc", 0) for w in windows)
                    lines.append(f"{NAMES[o]} {'beats' if better else 'does NOT beat'} MDS at every N_t "
                                 f"({'as' if better else 'unlike'} the paper).")
        for d in have:
            au = [T[d].get(w, {}).get("auc") for w in windows]
            if None in au:
                continue
            inc = all(au[k + 1] >= au[k] - 1e-4 for k in range(len(au) - 1))
            lines.append(f"{NAMES.get(d, d)}: time filtering {'improves' if au[-1] > au[0] else 'does NOT improve'} AUC "
                         f"({fmt(au[0])} -> {fmt(au[-1])}){', monotonically in N_t' if inc else ', not monotonically'}.")
        return lines

    p("**The paper's ordering** (SH and RG comparable, both better than MDS; time filtering improves all), checked "
      "on these numbers:\n")
    for l in ordering(A, "corresponded"):
        p(f"- {l}")
    p("")
    p("## 2. The unstructured (re-meshed per frame) database\n")
    auc_table(AU, "unstructured")
    p(f"Curves: " + ", ".join(f"![N_t={w}]({a.plots}/roc_unstructured_nt{w}.png)" for w in windows) + "\n")
    for l in ordering(AU, "unstructured"):
        p(f"- {l}")
    p("\nThe same poses with their original connectivity (the corresponded frames of exactly these people, motions "
      "and frames), against the unstructured ones:\n")
    p("| descriptor | " + " | ".join(f"N_t={w}: corresponded / unstructured / change" for w in windows) + " |")
    p("|---|" + "---|" * len(windows))
    for d in descs:
        if AM[d] and AU[d]:
            cells = []
            for w in windows:
                c, u = AM[d].get(w, {}).get("auc"), AU[d].get(w, {}).get("auc")
                cells.append(f"{fmt(c)} / {fmt(u)} / {u - c:+.3f}" if c is not None and u is not None else "n/a")
            p(f"| {NAMES.get(d, d)} | " + " | ".join(cells) + " |")
    p("\n(The paper's claim: the Reeb graph suffers from topology changes, so aMRG should lose more than SHvr when "
      "the meshes are re-polygonised per frame.)\n")
    retrieval_section(p, ret, descs, a.plots)
    p("## Discussion: how this compares with the papers\n")
    w0, w1 = windows[0], windows[-1]
    def auc(T, d, w):
        return T.get(d, {}).get(w, {}).get("auc") if T.get(d) else None
    notes = []
    sh, rg = auc(A, "shvr", w0), auc(A, "amrg", w0)
    if sh is not None and rg is not None and sh - rg >= 0.03:
        notes.append(
            f"**aMRG is clearly below SHvr** (AUC {fmt(rg)} vs {fmt(sh)} at N_t = {w0}), whereas the first paper finds "
            "them comparable. Likely reasons, in order of our confidence: (1) the aMRG similarity of Tung & Schmitt "
            "could not be read exactly (docs/algorithms.md, \"Augmented Reeb graph attributes\"): descry's attribute "
            "weights are a reconstruction (only R and the small-leaf flattening were tuned, on training people: "
            "\"Tuning protocol\"), while the paper tuned its aMRG for this task; (2) a Reeb graph of few "
            "intervals sees little of a pose: poses whose limbs move within the same mu intervals (phases of a "
            "walk) get nearly the same graph, while SHvr sees every limb's position in space; (3) our synthetic "
            "people and motions are not the paper's data. How the gap depends on the ground-truth threshold: "
            "\"AUC against the ground-truth threshold\".")
    elif sh is not None and rg is not None:
        notes.append(f"SHvr and aMRG are within 0.03 AUC of each other at N_t = {w0}, as the paper reports.")
    md = auc(A, "mds", w0)
    if md is not None and sh is not None:
        notes.append(f"MDS ({fmt(md)} at N_t = {w0}) {'is below' if md < sh else 'is NOT below'} SHvr"
                     + (f" and {'below' if rg is not None and md < rg else 'NOT below'} aMRG" if rg is not None else "")
                     + ": the paper's explanation, that the canonical form is blind to any bending that keeps "
                     "geodesic distances (exactly what changes between poses), predicts MDS to be the weakest pose "
                     "descriptor.")
    sr = auc(A, "srg", w0)
    if sr is not None:
        notes.append(f"SRG (not in the first paper) scores {fmt(sr)} at N_t = {w0}: its endpoint features are "
                     "ratios of skeleton path lengths and areas, designed for class retrieval and largely invariant "
                     "to articulation, so (like MDS) it is not expected to separate poses of one person well.")
    gains = [(d, auc(A, d, w1) - auc(A, d, w0)) for d in descs if auc(A, d, w0) is not None and auc(A, d, w1) is not None]
    if gains:
        notes.append("Time filtering: AUC change from N_t = %d to %d: " % (w0, w1) +
                     ", ".join(f"{NAMES.get(d, d)} {g:+.3f}" for d, g in gains) +
                     ". The paper reports clear gains for all descriptors; here " +
                     ("every gain is below 0.02 AUC" if all(g < 0.02 for _, g in gains) else "the gains are uneven") +
                     ". One reason is that the ground truth is filtered with the same window (temporal ground truth, "
                     "docs/algorithms.md, \"Ground truth and temporal windows\"), so the task changes with N_t too; another "
                     "is that our motions are "
                     "smooth and periodic, so the frame-to-frame matrices have few isolated false matches for the "
                     "filter to remove. The unstructured table shows larger gains (noisier frame-to-frame matrices).")
    su, ru = auc(AU, "shvr", w0), auc(AU, "amrg", w0)
    sh, rg = auc(AM, "shvr", w0), auc(AM, "amrg", w0)  # the same poses, corresponded
    if sh is not None and rg is not None and su is not None and ru is not None:
        notes.append(f"Unstructured meshes: aMRG changes by {ru - rg:+.3f} and SHvr by {su - sh:+.3f} at N_t = {w0} "
                     "(same poses, corresponded vs re-meshed). "
                     + ("aMRG loses where SHvr does not, which is the paper's observation: the Reeb graph of mu "
                        "follows the surface's connectivity, so limbs merging on contact and re-meshing noise change "
                        "the graph, while a volumetric histogram hardly moves." if ru - rg < su - sh - 0.02 else
                        "The expected drop of aMRG relative to SHvr is not clearly visible here."))
        others = [(d, auc(AU, d, w0) - auc(AM, d, w0)) for d in descs
                  if d not in ("shvr", "amrg") and auc(AU, d, w0) is not None and auc(AM, d, w0) is not None]
        if others:
            notes.append("The other intrinsic descriptors lose too: " +
                         ", ".join(f"{NAMES.get(d, d)} {g:+.3f}" for d, g in others) +
                         f" at N_t = {w0}; MDS (geodesic distances) and SRG (Laplace-Beltrami eigenfunction) depend "
                         "on the surface's connectivity as the Reeb graph does, and a merge of two limbs changes "
                         "geodesics and the spectrum globally.")
    sens = {d: auc_by_window(load(os.path.join(a.out, f"roc05_{d}.json"))) for d in descs}
    sens_txt = ""
    if any(sens.values()):
        sens_txt = (" With the stricter threshold 0.05 (`descry roc --gt-threshold 0.05`) the AUCs at N_t = 0 / 9 are: " +
                    "; ".join(f"{NAMES.get(d, d)} {fmt(sens[d].get(0, {}).get('auc'))} / {fmt(sens[d].get(9, {}).get('auc'))}"
                              for d in descs if sens[d]) + ".")
        order1 = sorted([d for d in descs if sens[d] and A[d]], key=lambda d: -A[d].get(0, {}).get("auc", 0))
        order2 = sorted([d for d in descs if sens[d] and A[d]], key=lambda d: -sens[d].get(0, {}).get("auc", 0))
        sens_txt += (" The order of these descriptors is the same at both thresholds." if order1 == order2 else
                     " The order of these descriptors CHANGES with the threshold.")
        s0, r0 = auc(A, "shvr", w0), auc(A, "amrg", w0)  # at the main threshold
        if sens.get("shvr") and sens.get("amrg") and s0 is not None and r0 is not None:
            dd = sens["shvr"].get(0, {}).get("auc", 0) - sens["amrg"].get(0, {}).get("auc", 0)
            d0 = s0 - r0
            change = ("reverses" if dd * d0 < 0 else "shrinks" if abs(dd) < abs(d0) else "grows")
            sens_txt += (f" The SHvr - aMRG difference {change} ({d0:+.3f} at {a.gt:g}, {dd:+.3f} at 0.05), so how "
                         "'comparable' the two are depends on what counts as a similar pose (the curves over the "
                         "threshold are in the sections below).")
    notes.append(f"Ground truth threshold: d / d_max < {a.gt} with d_max over the whole database. The faint motion "
                 "(lying on the ground) makes d_max large, so this threshold is lenient: a large share of pairs "
                 "within walks counts as similar (see the positives/negatives counts). The exact threshold of the "
                 "paper (nu_GT of [9]) was not available (docs/algorithms.md, \"Ground truth and temporal "
                 "windows\")." + sens_txt)
    if not a.full:
        notes.append("This is the reduced default run (see Setup); `scripts/reproduce.sh --full` runs the paper's "
                     "sizes. Numbers from the reduced run carry more sampling noise, especially the unstructured "
                     "table (2 people).")
    for n in notes:
        p(f"- {n}")
    p("")
    # Sections measured by other scripts, kept as files and copied verbatim: cut stability
    # (scripts/cut_stability.py), the tuning protocol (scripts/tune.py) and the threshold curves
    # (scripts/threshold_curves.py).
    for name in ["cut_stability.md", "tuning.md", "thresholds.md"]:
        path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results", name)
        if os.path.exists(path):
            with open(path) as f:
                p(f.read().rstrip() + "\n")
    full_thr = os.path.join(a.out, "thresholds_full.md")
    if os.path.exists(full_thr):
        with open(full_thr) as f:
            body = f.read().rstrip()
        body = body.replace("(auc_nu.png)", f"({a.plots}/auc_nu_full.png)").replace(
            "(auc_distance.png)", f"({a.plots}/auc_distance_full.png)")
        p("## AUC against the ground-truth threshold on the full database: held-out people 7-13\n")
        p("Written by this run (`scripts/reproduce.sh --full` calls `scripts/threshold_curves.py`), on the "
          "database of section 1, its held-out people only: the aMRG defaults were chosen on people 0-6 "
          "(\"Tuning protocol\"), nothing here chose anything. Within-sequence pairs; the descriptors "
          "come from the cache of section 1 (the papers' R = 2 aMRG is computed here). The same analysis "
          "on a 25-frame database, with cross-motion pairs too, is the section before.\n")
        p(body + "\n")
    p("## Wall times\n")
    p("| step | seconds |")
    p("|---|---|")
    for k, v in times.items():
        p(f"| {k} | {v:.1f} |")
    p("")


if __name__ == "__main__":
    main()
