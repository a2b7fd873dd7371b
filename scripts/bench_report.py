#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Writes docs/benchmarks.md (and docs/images/bench_*.png) from Google Benchmark JSON files.

Usage: bench_report.py --results build/bench-results --build build/release \
                       --out docs/benchmarks.md --images docs/images

Reads every bench_*.json in --results (written by scripts/bench.sh) and run_info.txt (date,
load average before/after, per-binary seconds). Time of a benchmark: real time when it was
registered with UseRealTime (multi-threaded work), CPU time otherwise -- on a shared machine
the wall time of single-threaded code includes waiting for a core, its CPU time does not.
Ratios are always between two benchmarks of the same run. Plots need matplotlib (Debian:
python3-matplotlib); without it the report is written without them.
"""
import argparse
import glob
import json
import math
import os
import re
import subprocess
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
PAPER_SH_OPS = 200 ** 3          # N_g^3 at N_g = 200: "8000K"
PAPER_RG_OPS = 100e3 * 5         # N log10 N at N = 100K: "500K"


# ---------------------------------------------------------------------------------------------
# Loading

class Run:
    """One iteration row of a benchmark JSON file."""

    def __init__(self, binary, row):
        self.binary = binary
        self.row = row
        self.name = row["name"]
        self.real = row["real_time"] * UNIT[row.get("time_unit", "ns")]
        self.cpu = row["cpu_time"] * UNIT[row.get("time_unit", "ns")]
        self.iterations = row.get("iterations", 0)
        self.realtime = "/real_time" in self.name or "/manual_time" in self.name

    @property
    def seconds(self):
        return self.real if self.realtime else self.cpu

    @property
    def clean(self):
        return clean_name(self.name)

    def counter(self, key, default=None):
        v = self.row.get(key)
        return default if v is None else v


def clean_name(name):
    return re.sub(r"/(min_time:[0-9.]+|iterations:\d+|real_time|manual_time|process_time|repeats:\d+)", "", name)


def load(results):
    runs, fits, contexts = {}, {}, {}
    for path in sorted(glob.glob(os.path.join(results, "bench_*.json"))):
        binary = os.path.basename(path)[: -len(".json")]
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            print(f"bench_report: skipping {path}: {e}", file=sys.stderr)
            continue
        contexts[binary] = data.get("context", {})
        runs[binary] = []
        fits[binary] = []
        for row in data.get("benchmarks", []):
            if row.get("run_type") == "aggregate":
                fits[binary].append(row)
            elif "error_occurred" in row and row["error_occurred"]:
                continue
            else:
                runs[binary].append(Run(binary, row))
    return runs, fits, contexts


def read_info(results):
    info = {}
    path = os.path.join(results, "run_info.txt")
    if os.path.exists(path):
        for line in open(path):
            if "=" in line:
                k, v = line.rstrip("\n").split("=", 1)
                info.setdefault(k, v) if k != "failed" else info.setdefault("failed", []).append(v)
    return info


# ---------------------------------------------------------------------------------------------
# Helpers

def fmt_time(s):
    if s is None or s != s:
        return "-"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.3g} us"
    return f"{s * 1e9:.3g} ns"


def fmt_num(x):
    if x is None:
        return "-"
    if abs(x) >= 1e6:
        return f"{x / 1e6:.3g}M"
    if abs(x) >= 1e3:
        return f"{x / 1e3:.3g}K"
    return f"{x:.3g}"


def fmt_ratio(x):
    return "-" if x is None or x != x else (f"{x:.3g}x" if x < 100 else f"{x:.0f}x")


def loglog_slope(xs, ys):
    """Least-squares slope of log y against log x (the measured exponent)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def affine_fit(xs, ys):
    """y = a + b x by least squares; returns (a, b)."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return my - b * mx, b


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def find(runs, binary, pattern):
    rx = re.compile(pattern)
    return [r for r in runs.get(binary, []) if rx.search(r.clean)]


def one(runs, binary, pattern):
    m = find(runs, binary, pattern)
    return m[0] if m else None


def series(runs, binary, family, xkey="vertices"):
    """Runs of one family (clean name starts with `family/`) as sorted (x, seconds, run)."""
    pts = []
    for r in runs.get(binary, []):
        if r.clean.startswith(family + "/") or r.clean == family:
            x = r.counter(xkey)
            if x:
                pts.append((float(x), r.seconds, r))
    return sorted(pts, key=lambda p: p[0])


def fit_rows(fits, binary):
    """Google Benchmark's own fits: family -> (big_o, coefficient, rms)."""
    out = {}
    for row in fits.get(binary, []):
        agg = row.get("aggregate_name")
        fam = clean_name(re.sub(r"_(BigO|RMS)$", "", row["name"]))
        if agg == "BigO":
            out.setdefault(fam, {})["big_o"] = row.get("big_o")
            out[fam]["cpu_coef"] = row.get("cpu_coefficient")
            out[fam]["real_coef"] = row.get("real_coefficient")
            out[fam]["unit"] = row.get("time_unit", "ns")
        elif agg == "RMS":
            out.setdefault(fam, {})["rms"] = row.get("rms")
    return out


# ---------------------------------------------------------------------------------------------
# Machine

def sh(cmd):
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True, timeout=20).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def machine(build, contexts, info):
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    cache = {}
    cache_path = os.path.join(build, "CMakeCache.txt")
    if os.path.exists(cache_path):
        for line in open(cache_path):
            m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)", line.strip())
            if m:
                cache[m.group(1)] = m.group(2)
    cxx = cache.get("CMAKE_CXX_COMPILER", "c++")
    version = sh(f"'{cxx}' --version").splitlines()
    ctx = next(iter(contexts.values()), {})
    mem = "?"
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal:"):
                mem = f"{int(line.split()[1]) / 2**20:.1f}"
    except OSError:
        pass
    kernel = sh("uname -r")
    lines = [
        f"- CPU: {cpu or 'unknown'}, {sh('nproc') or ctx.get('num_cpus', '?')} cores "
        f"({ctx.get('mhz_per_cpu', '?')} MHz reported), caches: "
        + ", ".join(f"L{c['level']} {c['type']} {c['size'] // 1024} KiB" for c in ctx.get("caches", [])),
        f"- Memory: {mem} GiB; kernel {kernel}",
        f"- Compiler: {version[0] if version else cxx}",
        f"- Flags: CMAKE_BUILD_TYPE={cache.get('CMAKE_BUILD_TYPE', '?')}, CMAKE_CXX_FLAGS_RELEASE="
        f"`{cache.get('CMAKE_CXX_FLAGS_RELEASE', '?')}`, benchmarks add `-O3 -DNDEBUG` (bench/CMakeLists.txt); "
        f"CMAKE_CXX_FLAGS=`{cache.get('CMAKE_CXX_FLAGS', '')}`",
        f"- Google Benchmark library build type: {ctx.get('library_build_type', '?')} (Debian's libbenchmark "
        "reports 'debug'; that concerns the harness, not the timed code)",
        f"- Run: {info.get('date_utc', '?')}, DESCRY_BENCH_LARGE={info.get('large', '0')}, "
        f"total {info.get('total_seconds', '?')} s for all binaries",
        f"- Load: before `{info.get('uptime_before', '?').strip()}`; after `{info.get('uptime_after', '?').strip()}`",
    ]
    # Binaries whose JSON is newer than the suite run (re-run alone after later commits).
    import datetime as _dt

    def _when(text):
        try:
            return _dt.datetime.fromisoformat(str(text).replace("Z", "+00:00"))
        except ValueError:
            return None

    start = _when(info.get("date_utc", ""))
    end = start + _dt.timedelta(seconds=float(info.get("total_seconds", 0)) + 60) if start else None
    later = []
    for binary, c in sorted(contexts.items()):
        when = _when(c.get("date", ""))
        date = when.strftime("%Y-%m-%d %H:%M") if when else ""
        if when and end and when > end:
            load = c.get("load_avg") or []
            later.append(f"{binary} at {date} UTC" + (f" (load {load[0]:.2f})" if load else ""))
    if later:
        lines.append("- Re-run alone after the suite run (their tables and ratios come from these runs): " +
                     ", ".join(later))
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Plots

def plot_sh_vs_rg(runs, images):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench_report: matplotlib missing (apt-get install python3-matplotlib); no plots", file=sys.stderr)
        return {}
    os.makedirs(images, exist_ok=True)
    slopes = {}
    fig, ax = plt.subplots(figsize=(8, 5.5))
    styles = {"person": "o", "bull": "s"}
    curves = [
        ("ShapeHistogram/MeshSize_Ng200", "SH (N_g = 200)", "tab:red"),
        ("ReebGraph/Amrg_total_threads1", "aMRG total (mu + builder)", "tab:blue"),
        ("ReebGraph/IntegralGeodesic_threads1", "integral geodesic mu", "tab:cyan"),
        ("ReebGraph/Builder_R2", "Reeb builder (R = 2)", "tab:green"),
        ("SRG/Total", "SRG total", "tab:purple"),
    ]
    for fam in ("person", "bull"):
        for prefix, label, colour in curves:
            pts = series(runs, "bench_paper", f"{prefix}/family:{fam}")
            if len(pts) < 2:
                continue
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            k = loglog_slope(xs, ys)
            slopes[(prefix, fam)] = k
            ax.loglog(xs, ys, marker=styles[fam], color=colour, linestyle="-" if fam == "person" else "--",
                      label=f"{label}, {fam}: slope {k:.2f}")
    ax.axvline(1e5, color="grey", linewidth=0.8, linestyle=":")
    ax.set_xlabel("mesh vertices N")
    ax.set_ylabel("time per extraction (s)")
    ax.set_title("Shape Histogram vs Reeb graph against mesh size (log-log, fitted slopes)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(images, "bench_sh_vs_rg.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for fam, mesh in (("person", "personx3"), ("bull", "bullx2")):
        pts = series(runs, "bench_paper", f"ShapeHistogram/Grid/mesh:{mesh}", xkey="grid")
        if len(pts) < 2:
            continue
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        k = loglog_slope(xs, ys)
        slopes[("grid", fam)] = k
        ax.loglog(xs, ys, marker=styles[fam], label=f"SH, {mesh}: slope {k:.2f}")
    ax.set_xlabel("grid resolution N_g")
    ax.set_ylabel("time per extraction (s)")
    ax.set_title("Shape Histogram against N_g at ~100K vertices")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(images, "bench_sh_grid.png"), dpi=110)
    plt.close(fig)
    return slopes


# ---------------------------------------------------------------------------------------------
# Sections

def scaling_table(runs, binary, families, xkey="vertices", xlabel="N (vertices)"):
    rows = []
    for fam, label in families:
        pts = series(runs, binary, fam, xkey)
        if not pts:
            continue
        k = loglog_slope([p[0] for p in pts], [p[1] for p in pts])
        cells = "; ".join(f"{fmt_num(x)}: {fmt_time(t)}" for x, t, _ in pts)
        rows.append([label, cells, "-" if k is None else f"{k:.2f}"])
    return table(["benchmark", f"{xlabel}: time", "log-log slope"], rows) if rows else "_(not run)_"


def paper_section(runs, out):
    out.append("## 1. The paper's cost claim: SH at N_g = 200 against aMRG at N = 100K\n")
    out.append(
        "The first paper (§3.2, end) argues that the Shape Histogram costs O(N_g^3) and the Reeb graph "
        "O(N log N) through Dijkstra, so with N_g = 200 and N = 100K vertices the SH costs 8000K operations "
        f"against 500K for the Reeb graph: a predicted ratio SH / aMRG of {PAPER_SH_OPS / PAPER_RG_OPS:.0f} "
        "(\"about 10x cheaper\"). Measured on the same meshes (`bench_paper`, `Paper/...`):\n")
    rows = []
    verdicts = []
    for mesh, label in (("personx3", "synthetic person, 3 splits"), ("bullx2", "CGAL bull, 2 splits")):
        def g(p):
            return one(runs, "bench_paper", rf"^Paper/{p}/mesh:{mesh}$")
        sh_, am1, am2 = g("ShapeHistogram_Ng200"), g("Amrg_total_threads1"), g("Amrg_total_threads2")
        mu, amb, rb, dj = g("IntegralGeodesic_threads1"), g("AmrgBuilderFromMu"), g("ReebBuilder_R2"), g(
            "DijkstraOneSource")
        if not sh_ or not am1:
            continue
        nv = sh_.counter("vertices")
        bases = mu.counter("bases") if mu else None
        rows.append([f"{label} ({fmt_num(nv)} V)", fmt_time(sh_.seconds), fmt_time(am1.seconds),
                     f"{fmt_time(am2.seconds)} wall ({fmt_time(am2.cpu)} CPU)" if am2 else "-", fmt_time(mu.seconds) if mu else "-",
                     fmt_time(amb.seconds) if amb else "-", fmt_time(rb.seconds) if rb else "-",
                     fmt_time(dj.seconds) if dj else "-", fmt_num(bases)])
        r_total = sh_.seconds / am1.seconds
        r_two = sh_.seconds / am2.seconds if am2 else None
        r_builder = sh_.seconds / rb.seconds if rb else None
        r_dij = sh_.seconds / dj.seconds if dj else None
        mu_per_dij = mu.seconds / dj.seconds if (mu and dj) else None
        verdicts.append((label, nv, r_total, r_two, r_builder, r_dij, mu_per_dij, bases, sh_, am1, mu, amb, rb, dj))
    if not rows:
        out.append("_bench_paper did not run._\n")
        return None
    out.append(table(["mesh", "SH N_g=200", "aMRG 1 thread", "aMRG 2 threads", "mu (1 thr)", "aMRG builder from mu",
                      "Reeb builder only", "1 Dijkstra", "bases"], rows))
    out.append("")
    rrows = []
    for (label, nv, r_total, r_two, r_builder, r_dij, mu_per_dij, bases, *_rest) in verdicts:
        rrows.append([label, fmt_ratio(r_total), fmt_ratio(r_two), fmt_ratio(r_builder), fmt_ratio(r_dij),
                      fmt_ratio(mu_per_dij), "16x"])
    out.append(table(["mesh", "SH / aMRG (1 thr)", "SH / aMRG (2 thr)", "SH / Reeb builder", "SH / one Dijkstra",
                      "mu / one Dijkstra", "paper's SH / RG"], rrows))
    out.append("")
    return verdicts


def discussion(verdicts, runs, out):
    if not verdicts:
        return
    v = verdicts[0]
    label, nv, r_total, r_two, r_builder, r_dij, mu_per_dij, bases, sh_, am1, mu, amb, rb, dj = v
    out.append("### What the ratio says about the paper's estimate\n")
    cheaper = "cheaper" if r_total < 1 else "more expensive"
    out.append(
        f"- On the {label} ({fmt_num(nv)} vertices), the SH at N_g = 200 takes {fmt_time(sh_.seconds)} and the "
        f"complete aMRG {fmt_time(am1.seconds)} on one thread: SH / aMRG = {r_total:.3g}, i.e. the SH is "
        f"{(1 / r_total if r_total < 1 else r_total):.3g}x {cheaper} than the aMRG, where the paper "
        "predicted the aMRG to be 16x cheaper.")
    if mu and dj:
        out.append(
            f"- The paper counts ONE Dijkstra solve (N log N). The integral geodesic mu (Hilaga et al., eq. 9) "
            f"runs one solve per base vertex: here {fmt_num(bases)} bases (cover radius sqrt(c A), c = 0.005), "
            f"and mu costs {mu_per_dij:.3g} single-source solves. Against that one solve alone "
            f"({fmt_time(dj.seconds)}), SH / Dijkstra = {r_dij:.3g}: "
            + ("even ONE solve costs about as much as, or more than, the whole SH, so the paper's estimate is off "
               "already in its constant factors; the base count, which it leaves out, adds two more orders of "
               "magnitude." if r_dij < 1.5 else
               "the paper's argument holds for a single solve and is undone by the base count, which its "
               "estimate leaves out."))
    if rb:
        out.append(
            f"- The Reeb builder alone (the sweep over the mu values, R = 2) takes {fmt_time(rb.seconds)} "
            f"(SH / builder = {r_builder:.3g}); the aMRG builder with Tung-Schmitt attributes "
            f"{fmt_time(amb.seconds) if amb else '-'}. Once mu is known the graph is cheap; mu is the cost.")
    out.append(
        "- Constant factors: the SH does not visit N_g^3 cells one by one -- voxelisation rasterises the "
        "triangles into N_g^2 columns of spans (the in-run naive per-voxel inside test in `bench_histogram` "
        "is the O(N_g^3) algorithm the paper had in mind; see its ratio below), and binning touches "
        "occupied voxels only, by column. A Dijkstra step is a heap operation on scattered memory "
        "(tens of ns), a voxel step is a sequential span fill (about a ns), so 'operations' of the two "
        "estimates are not comparable to within an order of magnitude either.")
    out.append(
        f"- With two threads mu's solves run in parallel (SH / aMRG = {fmt_ratio(r_two)} in wall time, which on "
        "this loaded VM is inflated by waiting for cores, see the load average; on an idle machine expect about "
        "half the 1-thread time); the SH extraction is single-threaded, so on more cores the gap shrinks "
        "about linearly in the core count, never by two orders of magnitude.\n")


def module_tables(runs, fits, out):
    out.append("## 9. Every module's benchmarks (raw table, same run)\n")
    out.append("Time column: CPU time for single-threaded benchmarks (process CPU time where the name says "
               "`process_time`: all threads), wall time where the name says `real_time` (multi-threaded). "
               "Counters as reported by the benchmark.\n")
    skip_counters = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations",
                     "real_time", "cpu_time", "time_unit", "family_index", "per_family_instance_index",
                     "aggregate_name", "aggregate_unit", "error_occurred", "error_message", "label"}
    for binary in sorted(runs):
        out.append(f"### {binary}\n")
        rows = []
        for r in runs[binary]:
            counters = [f"{k}={fmt_num(v)}" for k, v in r.row.items()
                        if k not in skip_counters and isinstance(v, (int, float))][:5]
            rows.append([f"`{r.name}`", fmt_time(r.seconds), fmt_time(r.real), r.iterations, " ".join(counters)])
        out.append(table(["benchmark", "time", "wall", "iters", "counters"], rows) if rows else "_(no rows)_")
        f = fit_rows(fits, binary)
        if f:
            out.append("\nGoogle Benchmark complexity fits (coefficient in the benchmark's time unit; RMS = "
                       "relative residual, large means the model does not fit):\n")
            out.append(table(["family", "fit", "cpu coefficient", "RMS"],
                             [[f"`{k}`", v.get("big_o", "-"), f"{v.get('cpu_coef', 0):.4g} {v.get('unit', '')}",
                               "-" if v.get("rms") is None else f"{100 * v['rms']:.0f} %"]
                              for k, v in sorted(f.items())]))
        out.append("")


# In-run baselines: (module, what, numerator regex, denominator regex); the `key` group pairs
# instances (e.g. the same mesh). Ratio = numerator / denominator, < 1 means descry is faster.
BASELINES = [
    ("bench_geodesic", "Dijkstra per source: descry / Boost CSR", r"^BM_Dijkstra/(?P<key>mesh:\d+)$",
     r"^BM_BoostDijkstra/(?P<key>mesh:\d+)$"),
    ("bench_geodesic", "set-up: DijkstraGeodesics / Boost CSR build", r"^BM_DijkstraPrepare/(?P<key>mesh:\d+)$",
     r"^BM_BoostCsrBuild/(?P<key>mesh:\d+)$"),
    ("bench_geodesic", "150-source integral: descry (2 threads) / Boost", r"^BM_Integral150/(?P<key>mesh:\d+)/threads:2$",
     r"^BM_BoostIntegral150/(?P<key>mesh:\d+)$"),
    ("bench_geodesic", "Dijkstra per source: default heap / decrease-key heap", r"^BM_Dijkstra/(?P<key>mesh:\d+)$",
     r"^BM_DijkstraDecreaseKey/(?P<key>mesh:\d+)$"),
    ("bench_geodesic", "fast marching / Dijkstra per source", r"^BM_FastMarching/(?P<key>mesh:\d+)$",
     r"^BM_Dijkstra/(?P<key>mesh:\d+)$"),
    ("bench_spectral", "k=3 eigenpairs: descry / scipy eigsh", r"^eigs_k3/(?P<key>\w+/\d+)$",
     r"^scipy_eigsh_k3/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "heat set-up: descry / CGAL Heat_method_3", r"^heat_setup/(?P<key>\w+/\d+)$",
     r"^cgal_heat_setup/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "heat per source: descry / CGAL", r"^heat_per_source/(?P<key>\w+/\d+)$",
     r"^cgal_heat_per_source/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "LDLT: nested dissection / AMD", r"^factor_ldlt_descry/(?P<key>\w+/\d+)$",
     r"^factor_ldlt_amd/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "factorisation, one ordering: supernodal (analysis + numeric, 1 thread) / Eigen SimplicialLDLT",
     r"^factor_ldlt_supernodal_1thread/(?P<key>\w+/\d+)$", r"^factor_ldlt_eigen_same_order/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "factorisation, one ordering: supernodal numeric only (1 thread) / Eigen SimplicialLDLT",
     r"^factor_ldlt_supernodal_numeric_1thread/(?P<key>\w+/\d+)$", r"^factor_ldlt_eigen_same_order/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "factorisation: supernodal numeric 2 threads / 1 thread",
     r"^factor_ldlt_supernodal_numeric_2threads/(?P<key>\w+/\d+)$", r"^factor_ldlt_supernodal_numeric_1thread/(?P<key>\w+/\d+)$"),
    ("bench_spectral", "factorisation, one ordering: supernodal (1 thread) / CHOLMOD supernodal",
     r"^factor_ldlt_supernodal_1thread/(?P<key>\w+/\d+)$", r"^factor_ldlt_cholmod/(?P<key>\w+/\d+)$"),
    ("bench_histogram", "voxelisation: spans / naive per-voxel inside test", r"^BM_Voxelize_Grid/(?P<key>200)$",
     r"^BM_Voxelize_NaivePerVoxel/(?P<key>200)$"),
    ("bench_histogram", "rotation distance, mixed pairs: fast exact / naive re-binning",
     r"^BM_RotationDistance_Fast<After>(?P<key>)$", r"^BM_RotationDistance_Naive(?P<key>)$"),
    ("bench_histogram", "rotation distance, all pairs of a walk: fast exact / naive re-binning",
     r"^BM_RotationDistance_WalkSequence<After>(?P<key>)$", r"^BM_RotationDistance_WalkSequenceNaive(?P<key>)$"),
    ("bench_histogram", "rotation distance: this search / the previous one (same run)",
     r"^BM_RotationDistance_(?P<key>\w+)<After>$", r"^BM_RotationDistance_(?P<key>\w+)<Before>$"),
    ("bench_winding", "open-mesh voxelisation: box and column solver / previous per-voxel evaluation",
     r"^BM_WindingVoxelize<Solver>/(?P<key>mesh:\d+/grid:\d+)$", r"^BM_WindingVoxelize<OldPerVoxel>/(?P<key>mesh:\d+/grid:\d+)$"),
    ("bench_winding", "open-mesh voxelisation: box and column solver / closed path on the capped mesh",
     r"^BM_WindingVoxelize<Solver>/(?P<key>mesh:\d+/grid:\d+)$", r"^BM_WindingVoxelize<ClosedPath>/(?P<key>mesh:\d+/grid:\d+)$"),
    ("bench_reeb", "Reeb builder / bare edge table (adjacency)", r"^BM_ReebBuild/(?P<key>mesh:\d+)/R:6$",
     r"^BM_Adjacency/(?P<key>mesh:\d+)$"),
    ("bench_graph_descriptors", "SRG dissimilarity: assignment / all-pairs sum (eq. 6)",
     r"^BM_SrgDissimilarity<descry::AssignmentMatching>(?P<key>)$", r"^BM_SrgDissimilarity<descry::AllPairsSum>(?P<key>)$"),
    ("bench_mds", "Hausdorff: k-d tree / brute force", r"^BM_Hausdorff/(?P<key>\d+)$",
     r"^BM_HausdorffBruteForce/(?P<key>\d+)$"),
    ("bench_mds", "landmark MDS: Dijkstra / FMM backend", r"^BM_LandmarkMdsDijkstra/(?P<key>mesh:\d+)$",
     r"^BM_LandmarkMds/(?P<key>mesh:\d+)$"),
    ("bench_sequence", "temporal filter: box (prefix sums) / direct window", r"^TemporalFilter/Box/(?P<key>.*)$",
     r"^TemporalFilter/Direct/(?P<key>.*)$"),
    ("bench_sequence", "similarity matrix: 2 threads / 1 thread", r"^Sequence/SimilarityMatrix100/(?P<key>descriptor:\w+)/threads:2$",
     r"^Sequence/SimilarityMatrix100/(?P<key>descriptor:\w+)/threads:1$"),
]


NOTES = """### Notes on reading the per-module tables

- Google Benchmark measures the CPU time of the calling thread only. A benchmark that starts worker
  threads and is not registered with `UseRealTime()` or `MeasureProcessCPUTime()` therefore reports
  little more than the join: in `bench_reeb`, `BM_IntegralGeodesic/.../threads:2` (and the oNLogN fit
  over those instances) is such a case -- read `ReebGraph/IntegralGeodesic_threads1` in `bench_paper`
  (one thread, process CPU time) instead. `bench_paper` and `bench_sequence` use process CPU time
  throughout, and wall time for their 2-thread variants.
- Complexity fits: Google Benchmark fits `c * f(N)` without a constant term and reports the relative
  RMS residual; a fit with a large RMS (e.g. the Shape Histogram against N_g, whose time is dominated
  by N_g-independent work below N_g = 200) says the model is wrong, not that the code is slow. The
  log-log slopes in sections 2-5 are least-squares exponents over the measured points.
"""


def baseline_section(runs, out):
    out.append("## 8. Ratios against the in-run baselines\n")
    out.append("Each ratio divides two benchmarks of the same run (< 1: the first is faster).\n")
    rows = []
    for binary, what, num, den in BASELINES:
        if binary not in runs:
            rows.append([binary, what, "_(binary not run)_", "", ""])
            continue
        nums = {}
        for r in runs[binary]:
            m = re.match(num, r.clean)
            if m:
                nums[m.group("key")] = r
        found = False
        for r in runs[binary]:
            m = re.match(den, r.clean)
            if m and m.group("key") in nums:
                a = nums[m.group("key")]
                rows.append([binary, what, m.group("key") or "-", f"{fmt_time(a.seconds)} / {fmt_time(r.seconds)}",
                             fmt_ratio(a.seconds / r.seconds) if r.seconds > 0 else "-"])
                found = True
        if not found:
            rows.append([binary, what, "_(baseline not in this run)_", "", ""])
    out.append(table(["binary", "comparison", "instance", "times", "ratio"], rows))
    out.append("")


def sequence_section(runs, out):
    out.append("## 6. Sequences: distances per pair, similarity matrix, temporal filter\n")
    if "bench_sequence" not in runs:
        out.append("_bench_sequence did not run._\n")
        return
    rows = []
    for d in ("shvr", "amrg", "srg", "mds"):
        ex = one(runs, "bench_sequence", rf"^Sequence/Extract/descriptor:{d}$")
        di = one(runs, "bench_sequence", rf"^Sequence/DistancePerPair/descriptor:{d}$")
        s1 = one(runs, "bench_sequence", rf"^Sequence/SimilarityMatrix100/descriptor:{d}/threads:1$")
        s2 = one(runs, "bench_sequence", rf"^Sequence/SimilarityMatrix100/descriptor:{d}/threads:2$")
        rows.append([d, fmt_time(ex.seconds) if ex else "-", fmt_time(di.seconds) if di else "-",
                     fmt_num(1 / di.seconds) if di else "-", fmt_time(s1.seconds) if s1 else "-",
                     fmt_time(s2.seconds) if s2 else "-",
                     fmt_num(5050 / s2.seconds) if s2 else "-",
                     fmt_ratio(100 * ex.seconds / s2.seconds) if (ex and s2) else "-"])
    out.append("Synthetic person (1000 vertices) walking, 100 frames; descriptors from `builtin_descriptors()` "
               "with default settings (single-threaded extraction, as the sequence code runs them).\n")
    out.append(table(["descriptor", "extract / frame", "distance / pair", "pairs/s (1 thr)",
                      "100x100 matrix 1 thr", "2 thr", "pairs/s (2 thr)", "extracting 100 frames / matrix"], rows))
    out.append("")
    rows = []
    for n in (100, 1000):
        for nt in (1, 2, 4, 8, 16, 32):
            b = one(runs, "bench_sequence", rf"^TemporalFilter/Box/frames:{n}/Nt:{nt}$")
            d = one(runs, "bench_sequence", rf"^TemporalFilter/Direct/frames:{n}/Nt:{nt}$")
            if b and d:
                rows.append([n, nt, fmt_time(b.seconds), fmt_time(d.seconds), fmt_ratio(d.seconds / b.seconds)])
    if rows:
        out.append("Temporal filter of eq. 11 (window 2 N_t + 1) on an N x N matrix: `BoxFilter` (prefix sums along "
                   "diagonals, O(N^2)) against the direct window sum (O(N^2 N_t)) in the same run.\n")
        out.append(table(["N frames", "N_t", "box", "direct", "direct / box"], rows))
        for n in (100, 1000):
            for fam in ("Box", "Direct"):
                pts = [(r.row.get("Nt") or int(re.search(r"Nt:(\d+)", r.clean).group(1)), r.seconds)
                       for r in find(runs, "bench_sequence", rf"^TemporalFilter/{fam}/frames:{n}/")]
                k = loglog_slope([p[0] for p in pts], [p[1] for p in pts])
                if k is not None:
                    out.append(f"\n- {fam}, N = {n}: log-log slope in N_t = {k:.2f}")
        out.append("")


def user_section(verdicts, runs, slopes, out):
    out.append("## 7. What this means for a user choosing a descriptor\n")
    lines = []
    if verdicts:
        label, nv, r_total, r_two, r_builder, r_dij, mu_per_dij, bases, sh_, am1, mu, amb, rb, dj = verdicts[0]
        if r_total < 1:
            lines.append(
                f"- **The paper's cost claim does not hold for descry at its own operating point.** At N = "
                f"{fmt_num(nv)} vertices and N_g = 200 the Shape Histogram ({fmt_time(sh_.seconds)}) is "
                f"{1 / r_total:.3g}x cheaper than the aMRG ({fmt_time(am1.seconds)}), not 16x more expensive. "
                "The reason is the integral geodesic: it is a sum over "
                f"{fmt_num(bases)} Dijkstra solves, and the SH's voxelisation is span-based, far below N_g^3 "
                "per-voxel tests.")
        else:
            lines.append(
                f"- At N = {fmt_num(nv)} and N_g = 200 the aMRG is {r_total:.3g}x cheaper than the SH, as the "
                "paper claims (predicted 16x).")
    sh_slope = [v for (p, f), v in slopes.items() if p == "ShapeHistogram/MeshSize_Ng200" and v is not None]
    rg_slope = [v for (p, f), v in slopes.items() if p == "ReebGraph/Amrg_total_threads1" and v is not None]
    grid = [v for (p, f), v in slopes.items() if p == "grid" and v is not None]
    # SH / aMRG at every mesh size both were measured at (same family, same mesh).
    ratios = []
    for fam in ("person", "bull"):
        sh_pts = {round(x): t for x, t, _ in series(runs, "bench_paper", f"ShapeHistogram/MeshSize_Ng200/family:{fam}")}
        for x, t, _ in series(runs, "bench_paper", f"ReebGraph/Amrg_total_threads1/family:{fam}"):
            if round(x) in sh_pts:
                ratios.append((x, fam, t / sh_pts[round(x)]))
    if sh_slope and rg_slope:
        lines.append(
            f"- Scaling: at fixed N_g = 200 the SH grows with a log-log slope of {min(sh_slope):.2f}-"
            f"{max(sh_slope):.2f} in N (a fixed voxel cost plus a per-triangle term), the aMRG with "
            f"{min(rg_slope):.2f}-{max(rg_slope):.2f} (N log N times the base count, which barely changes with N: see the `bases` counter). "
            "The gap therefore widens with mesh size.")
    if ratios:
        lo = min(ratios, key=lambda r: r[2])
        hi = max(ratios, key=lambda r: r[2])
        lines.append(
            f"- Over all measured sizes the aMRG costs {lo[2]:.3g}x (at {fmt_num(lo[0])} vertices, {lo[1]}) to "
            f"{hi[2]:.3g}x (at {fmt_num(hi[0])}, {hi[1]}) the SH at N_g = 200; "
            + ("it is never the cheaper one in this range." if lo[2] > 1 else
               "it is cheaper only on the smallest meshes."))
    if grid:
        k = max(grid)
        if k < 1.5:
            lines.append(
                f"- At ~100K vertices the SH's time depends only weakly on N_g (log-log slope {min(grid):.2f}-"
                f"{k:.2f} for N_g = 32..256, against 3 in the paper's model): rasterising the triangles and the "
                "fixed-size histogram and rotation table dominate, so a finer grid is almost free and a coarser "
                "one saves little.")
        else:
            lines.append(
                f"- The SH's time grows with N_g (slope {min(grid):.2f}-{k:.2f} against N_g); halving N_g cuts it "
                f"by about 2^{k:.1f}.")
    seq_rows = []
    for d in ("shvr", "amrg", "srg", "mds"):
        ex = one(runs, "bench_sequence", rf"^Sequence/Extract/descriptor:{d}$")
        di = one(runs, "bench_sequence", rf"^Sequence/DistancePerPair/descriptor:{d}$")
        if ex and di:
            seq_rows.append((d, ex.seconds, di.seconds))
    if seq_rows:
        parts = [f"{d}: {fmt_time(e)} per frame, {fmt_time(p)} per pair (a 100-frame self-similarity matrix: "
                 f"{fmt_time(100 * e)} extraction + {fmt_time(5050 * p)} distances)" for d, e, p in seq_rows]
        lines.append("- For a 3D video (1000-vertex frames), extraction is paid once per frame and the distance once "
                     "per pair: " + "; ".join(parts) + ". For long sequences (N^2 / 2 pairs) the per-pair cost "
                     "decides; for short ones the per-frame cost.")
    lines.append(
        "- The aMRG's cost is almost all mu: fewer bases (larger c) or more cores reduce it about linearly; "
        "the Reeb builder itself is a small fraction. The SRG replaces mu by one sparse eigensolve (phi_2, "
        "section 4). MDS canonical forms are the most expensive per frame (all-pairs or landmark geodesics "
        "plus an eigensolve) and only landmark MDS is usable beyond a few thousand vertices.")
    out.extend(lines)
    out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", default="build/bench-results")
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--out", default="docs/benchmarks.md")
    ap.add_argument("--images", default="docs/images")
    a = ap.parse_args()
    runs, fits, contexts = load(a.results)
    if not runs:
        sys.exit(f"bench_report: no bench_*.json in {a.results}; run scripts/bench.sh first")
    info = read_info(a.results)
    slopes = plot_sh_vs_rg(runs, a.images)

    out = ["# Benchmarks", "",
           "Generated by `scripts/bench.sh` (build Release, run every `bench_*` binary with "
           "`--benchmark_format=json` into `build/bench-results/`, then `scripts/bench_report.py`). "
           "Do not edit by hand; rerun the command.", "",
           "```sh", "scripts/bench.sh                    # build + run all + write this file (~10 min on 2 cores)",
           "DESCRY_BENCH_LARGE=1 scripts/bench.sh   # adds 1.6M-vertex meshes", 
           "scripts/bench.sh --report-only     # regenerate from existing JSON", "```", "",
           "## Machine", "", machine(a.build, contexts, info), "",
           "**These timings were taken on a shared 2-core VM** (see the load averages above: a load above 2 "
           "means other processes competed for the cores). Single-threaded benchmarks are reported in CPU "
           "time, which waiting for a core does not inflate; multi-threaded ones in wall time, which it does. "
           "Ratios are between benchmarks of the same run. CPU time is not immune either: when the other vCPU "
           "(possibly a hyperthread sibling) is busy, the same code runs slower per CPU second -- the same "
           "100K-vertex aMRG measured 2.2 s in `Paper/` and 4.2 s in `ReebGraph/` of one loaded run. Read ratios "
           "of benchmarks run back to back (each `Paper/` block runs within a minute) rather than absolute "
           "times, and expect ~2x noise between sections.", ""]
    if info.get("failed"):
        out.append("**Binaries that failed in this run:** " + ", ".join(info["failed"]) + "\n")
    per_bin = {k[len("seconds_"):]: v for k, v in info.items() if k.startswith("seconds_")}
    if per_bin:
        out.append("Run time per binary: " + ", ".join(f"{k} {v} s" for k, v in sorted(per_bin.items())) + "\n")

    verdicts = paper_section(runs, out)
    discussion(verdicts, runs, out)

    out.append("## 2. Shape Histogram against N_g and mesh size\n")
    if os.path.exists(os.path.join(a.images, "bench_sh_grid.png")):
        out.append("![SH against N_g](images/bench_sh_grid.png)\n")
    out.append(scaling_table(runs, "bench_paper", [("ShapeHistogram/Grid/mesh:personx3", "SH, person x3 (100K V)"),
                                                   ("ShapeHistogram/Grid/mesh:bullx2", "SH, bull x2 (99K V)")],
                             xkey="grid", xlabel="N_g"))
    out.append("\nPaper's model: slope 3 in N_g. At fixed N_g = 200 against mesh size the model is a + b N "
               "(fixed voxel work plus one visit per triangle; Google Benchmark's `oN` fit has no constant, so "
               "the affine fit is given too):\n")
    out.append(scaling_table(runs, "bench_paper", [("ShapeHistogram/MeshSize_Ng200/family:person", "SH, person"),
                                                   ("ShapeHistogram/MeshSize_Ng200/family:bull", "SH, bull")]))
    for fam in ("person", "bull"):
        pts = series(runs, "bench_paper", f"ShapeHistogram/MeshSize_Ng200/family:{fam}")
        f = affine_fit([p[0] for p in pts], [p[1] for p in pts])
        if f:
            out.append(f"\n- {fam}: t = {fmt_time(f[0])} + {f[1] * 1e9:.3g} ns x N (N = vertices)")
    out.append("")

    out.append("## 3. Reeb graph (aMRG) against N\n")
    if os.path.exists(os.path.join(a.images, "bench_sh_vs_rg.png")):
        out.append("![SH vs RG against N](images/bench_sh_vs_rg.png)\n")
    fams = []
    for fam in ("person", "bull"):
        for p, l in (("ReebGraph/IntegralGeodesic_threads1", "mu (integral geodesic, 1 thread)"),
                     ("ReebGraph/Builder_R2", "Reeb builder, R = 2"),
                     ("ReebGraph/AmrgBuilderFromMu", "aMRG builder + attributes from mu"),
                     ("ReebGraph/Amrg_total_threads1", "aMRG total, 1 thread")):
            fams.append((f"{p}/family:{fam}", f"{l}, {fam}"))
    out.append(scaling_table(runs, "bench_paper", fams))
    out.append("\nModel: N log N (slope slightly above 1 over this range: log N grows from 12.6 to 18.6 bits "
               "between 6K and 400K, i.e. slope ~1.07). Google Benchmark's `oNLogN` fits and their RMS are in "
               "section 9.\n")

    out.append("## 4. SRG (eigensolve + builder) against N\n")
    fams = []
    for fam in ("person", "bull"):
        for p, l in (("SRG/Eigensolve", "phi_2 eigensolve"), ("SRG/BuilderFromPhi2", "SRG builder from phi_2"),
                     ("SRG/Total", "SRG total")):
            fams.append((f"{p}/family:{fam}", f"{l}, {fam}"))
    out.append(scaling_table(runs, "bench_paper", fams))
    out.append("")

    out.append("## 5. MDS canonical form (full and landmark) against N\n")
    out.append(scaling_table(runs, "bench_paper", [("MDS/Full", "full MDS (fast marching, all pairs)"),
                                                   ("MDS/Landmark150/family:person", "landmark MDS, 150 landmarks")]))
    out.append("\nFull MDS is quadratic in memory (16 N^2 bytes) and at least quadratic in time; `bench_mds` "
               "(section 9) has the same on icospheres and the armadillo.\n")

    sequence_section(runs, out)
    user_section(verdicts, runs, slopes, out)
    baseline_section(runs, out)
    out.append(NOTES)
    module_tables(runs, fits, out)

    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out, "w") as f:
        f.write("\n".join(out).rstrip() + "\n")
    print(f"bench_report: wrote {a.out}")


if __name__ == "__main__":
    main()
