#!/usr/bin/env bash
# SPDX-License-Identifier: MPL-2.0
# Regenerates docs/results.md: the reproductions of issue 8 (ROC of SHvr, aMRG, MDS and SRG with
# and without time filtering on the synthetic 3D video database, the same on its unstructured
# re-meshed version, and precision-recall on the articulated-shape benchmark), with the
# parameters used and the wall times.
#
#   scripts/reproduce.sh            # reduced database (documented in results.md), ~10-15 min on 2 cores
#   scripts/reproduce.sh --full     # the paper's 14 people x 28 motions x 100 frames, 20 shapes per
#                                   # class, the unstructured database at 14 x 28 x 25 frames, and the
#                                   # AUC-against-threshold curves on held-out people 7-13 (42 min on 2 cores)
#
# Options: --smoke (tiny sizes, to test this script), --build DIR (a build folder with bin/descry; configured and built in Release if
# missing, default build/reproduce), --work DIR (data and raw outputs, default
# build/reproduce-data), --threads N, --descriptors "shvr sph amrg mds srg", --no-docs (leave
# docs/results.md alone; the report goes to WORK/results.md only).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=$ROOT/build/reproduce
WORK=$ROOT/build/reproduce-data
FULL=0
THREADS=0
DESCRIPTORS="shvr sph amrg mds srg"
DOCS=1
while [ $# -gt 0 ]; do
  case "$1" in
    --full) FULL=1 ;;
    --smoke) FULL=2 ;;
    --build) BUILD=$2; shift ;;
    --work) WORK=$2; shift ;;
    --threads) THREADS=$2; shift ;;
    --descriptors) DESCRIPTORS=$2; shift ;;
    --no-docs) DOCS=0 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)   # absolute: db_matched holds symbolic links into it
case "$BUILD" in /*) ;; *) BUILD=$PWD/$BUILD ;; esac

# --- sizes ---------------------------------------------------------------------------------
if [ $FULL = 2 ]; then   # a minute-long check of this script itself, numbers meaningless
  PEOPLE=1; MOTIONS=walk,faint; FRAMES=12
  U_PEOPLE=1; U_MOTIONS=walk,faint; U_FRAMES=10
  PER_CLASS=2
elif [ $FULL = 1 ]; then
  PEOPLE=14; MOTIONS=""; FRAMES=100                 # the paper's 14 x 28 x 100
  # The unstructured database is descry's own experiment, not the paper's: every person and
  # motion, but 25 frames (re-meshing 39200 frames alone would take ~35 min on 2 cores).
  U_PEOPLE=14; U_MOTIONS=""; U_FRAMES=25
  PER_CLASS=20
else
  PEOPLE=4; MOTIONS=walk,walk-fast,run,sneak,vogue,faint; FRAMES=50
  U_PEOPLE=2; U_MOTIONS=walk,run,vogue,faint; U_FRAMES=40   # must not exceed FRAMES (db_matched)
  PER_CLASS=10
fi
VERTICES=1000
WINDOWS=0,2,5,9
GT=0.1          # ground truth: similar when d / d_max < GT (d: mean corresponding-vertex distance)
# Per-descriptor settings (defaults of the descriptor classes unless listed; see results.md).
declare -A SETTINGS=(
  [shvr]="--set grid=100"
  [sph]=""
  [amrg]=""
  [mds]="--set method=landmark --set landmarks=100 --set points=300"
  [srg]=""
)

# --- tools ---------------------------------------------------------------------------------
if [ ! -x "$BUILD/bin/descry" ]; then
  echo "== building descry in $BUILD (Release)" >&2
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DDESCRY_BUILD_TESTS=OFF -DDESCRY_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$BUILD" --target descry_cli -j2
fi
DESCRY=$BUILD/bin/descry
PY=""
for p in python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null && "$p" -c "import matplotlib" 2>/dev/null; then PY=$p; break; fi
done
[ -n "$PY" ] || { echo "reproduce.sh: needs python3 with matplotlib (Debian: python3-matplotlib)" >&2; exit 1; }

OUT=$WORK/out
mkdir -p "$WORK" "$OUT"
TIMES=$OUT/times.txt
: > "$TIMES"
now() { date +%s.%N; }
timed() {  # timed LABEL command...: runs it, appends "LABEL seconds" to times.txt
  local label=$1; shift
  local t0; t0=$(now)
  "$@"
  echo "$label $(echo "$(now) - $t0" | bc)" >> "$TIMES"
}
T0=$(now)
THR=()
[ "$THREADS" -gt 0 ] && THR=(--threads "$THREADS")

# --- data ----------------------------------------------------------------------------------
echo "== synthetic databases and shapes" >&2
MOT=(); [ -n "$MOTIONS" ] && MOT=(--motions "$MOTIONS")
UMOT=(); [ -n "$U_MOTIONS" ] && UMOT=(--motions "$U_MOTIONS")
rm -rf "$WORK/db" "$WORK/db_unstructured" "$WORK/shapes"
timed synth_database "$DESCRY" synth database --people $PEOPLE "${MOT[@]}" --frames $FRAMES --vertices $VERTICES \
  "${THR[@]}" -o "$WORK/db" --json > "$OUT/synth_database.json"
timed synth_unstructured "$DESCRY" synth database --people $U_PEOPLE "${UMOT[@]}" --frames $U_FRAMES \
  --vertices $VERTICES --unstructured "${THR[@]}" -o "$WORK/db_unstructured" --json > "$OUT/synth_unstructured.json"
timed synth_shapes "$DESCRY" synth shapes --per-class $PER_CLASS "${THR[@]}" -o "$WORK/shapes" --json > "$OUT/synth_shapes.json"
# The corresponded frames of exactly the unstructured sequences (same people, motions and first
# U_FRAMES frames, as symbolic links), so the effect of re-meshing is measured on the same poses.
# Without a sequence.json, descry roc computes their ground truth from the correspondence.
rm -rf "$WORK/db_matched"
for seq in "$WORK"/db_unstructured/person_*/*/; do
  rel=${seq#"$WORK/db_unstructured/"}
  mkdir -p "$WORK/db_matched/$rel"
  for f in "$seq"frame_*; do
    name=$(basename "$f"); src="$WORK/db/$rel${name%.*}.off"
    [ -e "$src" ] && ln -s "$src" "$WORK/db_matched/$rel$name"
  done
done

# --- evaluations ---------------------------------------------------------------------------
for d in $DESCRIPTORS; do
  # shellcheck disable=SC2086
  S=${SETTINGS[$d]:-}
  echo "== $d: ROC (corresponded)" >&2
  timed "roc_$d" "$DESCRY" roc "$WORK/db" --descriptor "$d" $S --windows $WINDOWS --gt-threshold $GT \
    "${THR[@]}" --quiet --cache "$WORK/cache" --csv "$OUT/roc_$d.csv" --json > "$OUT/roc_$d.json" || echo "roc $d failed" >&2
  echo "== $d: ROC (unstructured)" >&2
  timed "roc_unstructured_$d" "$DESCRY" roc "$WORK/db_unstructured" --descriptor "$d" $S --windows $WINDOWS \
    --gt-threshold $GT "${THR[@]}" --quiet --csv "$OUT/rocu_$d.csv" --json > "$OUT/rocu_$d.json" \
    || echo "roc (unstructured) $d failed" >&2
  echo "== $d: ROC (corresponded, the unstructured sequences' poses)" >&2
  timed "roc_matched_$d" "$DESCRY" roc "$WORK/db_matched" --descriptor "$d" $S --windows $WINDOWS \
    --gt-threshold $GT "${THR[@]}" --quiet --cache "$WORK/cache" --json > "$OUT/rocm_$d.json" \
    || echo "roc (matched) $d failed" >&2
  echo "== $d: retrieval" >&2
  timed "retrieve_$d" "$DESCRY" retrieve "$WORK/shapes" --descriptor "$d" $S "${THR[@]}" --quiet \
    --csv "$OUT/pr_$d.csv" --json > "$OUT/retrieve_$d.json" || echo "retrieve $d failed" >&2
done

# Sensitivity to the ground-truth threshold (descriptors from the cache; MDS skipped for time).
GT2=0.05
for d in $DESCRIPTORS; do
  [ "$d" = mds ] && continue
  S=${SETTINGS[$d]:-}
  timed "roc_gt${GT2}_$d" "$DESCRY" roc "$WORK/db" --descriptor "$d" $S --windows 0,9 --gt-threshold $GT2 \
    "${THR[@]}" --quiet --cache "$WORK/cache" --json > "$OUT/roc05_$d.json" || echo "roc (gt $GT2) $d failed" >&2
done

# AUC as a curve over the ground-truth threshold on the held-out people of the full database
# (the aMRG defaults were tuned on people 0-6): within-sequence pairs, descriptors from the cache.
if [ $FULL = 1 ]; then
  timed thresholds "$PY" "$ROOT/scripts/threshold_curves.py" "$WORK/db" --cli "$DESCRY" --people 7-13 \
    --pairs within --descriptors shvr,amrg,amrg_r2,mds,srg --threads "$THREADS" --cache "$WORK/cache" \
    --out "$OUT/thresholds" --md "$OUT/thresholds_full.md" || echo "threshold curves failed" >&2
fi

# --- plots and report ----------------------------------------------------------------------
echo "== plots and docs/results.md" >&2
mkdir -p "$ROOT/docs/results"
PLOTS=$OUT
[ $DOCS = 1 ] && PLOTS=$ROOT/docs/results
for nt in ${WINDOWS//,/ }; do
  args=(); argsu=()
  for d in $DESCRIPTORS; do
    [ -s "$OUT/roc_${d}_nt$nt.csv" ] && args+=("$OUT/roc_${d}_nt$nt.csv=$d")
    [ -s "$OUT/rocu_${d}_nt$nt.csv" ] && argsu+=("$OUT/rocu_${d}_nt$nt.csv=$d")
  done
  [ ${#args[@]} -gt 0 ] && "$PY" "$ROOT/scripts/plot_curves.py" --kind roc --title "ROC, N_t = $nt" -o "$PLOTS/roc_nt$nt.png" "${args[@]}"
  [ ${#argsu[@]} -gt 0 ] && "$PY" "$ROOT/scripts/plot_curves.py" --kind roc --title "ROC unstructured, N_t = $nt" -o "$PLOTS/roc_unstructured_nt$nt.png" "${argsu[@]}"
done
for k in nu distance; do   # the full run's threshold curves (threshold_curves.py drew them)
  [ -s "$OUT/thresholds/auc_$k.png" ] && cp "$OUT/thresholds/auc_$k.png" "$PLOTS/auc_${k}_full.png"
done
args=()
for d in $DESCRIPTORS; do [ -s "$OUT/pr_$d.csv" ] && args+=("$OUT/pr_$d.csv=$d"); done
[ ${#args[@]} -gt 0 ] && "$PY" "$ROOT/scripts/plot_curves.py" --kind pr --title "Precision-recall, shapes benchmark" -o "$PLOTS/pr.png" "${args[@]}"
echo "total $(echo "$(now) - $T0" | bc)" >> "$TIMES"

REPORT=$WORK/results.md
"$PY" "$ROOT/scripts/results_md.py" --out "$OUT" --full $FULL --people $PEOPLE --motions "${MOTIONS:-all 28}" \
  --frames $FRAMES --u-people $U_PEOPLE --u-motions "${U_MOTIONS:-all 28}" --u-frames $U_FRAMES \
  --per-class $PER_CLASS --vertices $VERTICES --gt $GT --windows $WINDOWS --descriptors "$DESCRIPTORS" \
  --settings "$(for d in $DESCRIPTORS; do echo -n "$d:${SETTINGS[$d]:-(defaults)};"; done)" \
  --plots "$( [ $DOCS = 1 ] && echo results || echo "$OUT")" --nproc "$(nproc)" --work "$WORK" > "$REPORT"
[ $DOCS = 1 ] && cp "$REPORT" "$ROOT/docs/results.md"
echo "== done: $REPORT ($(tail -1 "$TIMES"))" >&2
