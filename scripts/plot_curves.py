#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Plot ROC or precision-recall curves written by the descry CLI as PNG.

Each input is a JSON file from `descry roc --json` / `descry retrieve --json` (keys fpr/tpr and
auc, or recall/precision) or a CSV file with a header (`descry roc --csv`: fpr,tpr,threshold;
`descry retrieve --csv`: recall,precision). Append =LABEL to name a curve in the legend.

    scripts/plot_curves.py -o roc.png shvr.json=SHvr amrg.json=aMRG
    scripts/plot_curves.py --kind pr -o pr.png srg_pr.csv=SRG shvr_pr.csv=SHvr

Needs matplotlib (Debian: python3-matplotlib).
"""
import argparse
import csv
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover
    sys.exit("plot_curves.py: matplotlib is missing (Debian: apt-get install python3-matplotlib; "
             "run with /usr/bin/python3 if another python3 comes first in PATH)")


def load(path):
    """Returns a dict of column name -> list of floats, plus scalar entries (auc, ...)."""
    if path.endswith(".json"):
        with open(path) as f:
            j = json.load(f)
        out = {}
        for k, v in j.items():
            if isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v):
                out[k] = [float(x) for x in v]
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                out[k] = float(v)
        return out
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"plot_curves.py: {path} is empty")
    header, data = rows[0], rows[1:]
    return {name: [float(r[i]) for r in data if r] for i, name in enumerate(header)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", help="FILE[=LABEL] (.json or .csv)")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--kind", choices=["auto", "roc", "pr"], default="auto")
    ap.add_argument("--title", default="")
    args = ap.parse_args()

    fig, ax = plt.subplots(figsize=(5.5, 5))
    kind = args.kind
    for item in args.inputs:
        path, _, label = item.partition("=")
        d = load(path)
        label = label or os.path.splitext(os.path.basename(path))[0]
        k = kind
        if k == "auto":
            k = "roc" if "fpr" in d and "tpr" in d else "pr"
        if k == "roc":
            if "fpr" not in d or "tpr" not in d:
                sys.exit(f"plot_curves.py: {path} has no fpr/tpr")
            if isinstance(d.get("auc"), float):
                label += f" (AUC {d['auc']:.3f})"
            ax.plot(d["fpr"], d["tpr"], label=label)
        else:
            if "recall" not in d or "precision" not in d:
                sys.exit(f"plot_curves.py: {path} has no recall/precision")
            ax.plot(d["recall"], d["precision"], marker="o", markersize=3, label=label)
        kind = k
    if kind == "roc":
        ax.plot([0, 1], [0, 1], color="0.7", linestyle=":", linewidth=1)
        ax.set_xlabel("false-positive rate (FPR)")
        ax.set_ylabel("true-positive rate (TPR)")
    else:
        ax.set_xlabel("recall")
        ax.set_ylabel("precision")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right" if kind == "roc" else "upper right", fontsize=8)
    if args.title:
        ax.set_title(args.title)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
