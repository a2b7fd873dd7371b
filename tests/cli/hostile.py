#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""The hostile corpus of issue 16: the built `descry` run against every subcommand with
malformed and degenerate meshes in every format, broken sequence folders and databases, and
hostile arguments of every class (non-finite, negative, zero, out-of-range and absurdly large
values, empty lists, inconsistent combinations).

Every run is checked for the command-line contract:
  * no signal, no timeout (--timeout, 30 s), peak RSS of the child <= 2 GB (watched while it
    runs and taken from wait4's ru_maxrss);
  * exit status 0 or 1;
  * exit 1: exactly one stderr line, starting `descry: error: `;
  * exit 0: no NaN/inf number in stdout (with --json: the JSON parses and holds no NaN, inf or
    null number, except under keys where null means "none");
  * cases marked "refuse" exit 1 (an invalid value is never accepted), cases marked "ok" exit 0,
    and a refusal expected to come from the memory budget names it.

Usage: hostile.py --cli path/to/descry [--quick] [--jobs N] [--timeout S] [--keep DIR]
(ctest runs it with DESCRY_CLI set; --quick is the subset for sanitizer builds).
"""

import argparse
import json
import math
import os
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

RSS_LIMIT_KB = 2 * 1024 * 1024  # 2 GB (--rss-limit-mb)
NULL_ALLOWED_KEYS = {"bbox_min", "bbox_max", "output", "class_table"}
NONFINITE_TEXT = re.compile(r"(?<![A-Za-z0-9_'])[-+]?(nan|inf|infinity)(?![A-Za-z0-9_'])", re.IGNORECASE)


# ----------------------------------------------------------------------------------------------
# Running one case


class Result:
    def __init__(self, case, status, sig, stdout, stderr, seconds, rss_kb, timed_out, rss_killed):
        self.case, self.status, self.sig = case, status, sig
        self.stdout, self.stderr = stdout, stderr
        self.seconds, self.rss_kb = seconds, rss_kb
        self.timed_out, self.rss_killed = timed_out, rss_killed


def run_child(cli, case, timeout, cwd):
    argv = [cli] + case["args"]
    env = dict(os.environ)
    env.update(case.get("env", {}))
    out_path = os.path.join(cwd, ".out-%d" % threading.get_ident())
    err_path = os.path.join(cwd, ".err-%d" % threading.get_ident())
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        t0 = time.monotonic()
        p = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL, cwd=cwd, env=env,
                             start_new_session=True)
        timed_out = rss_killed = False
        status = None
        while True:
            pid, st, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                status = st
                break
            elapsed = time.monotonic() - t0
            if elapsed > timeout and not timed_out:
                timed_out = True
                os.killpg(p.pid, signal.SIGKILL)
            if not rss_killed and current_rss_kb(p.pid) > RSS_LIMIT_KB:
                rss_killed = True
                os.killpg(p.pid, signal.SIGKILL)
            time.sleep(0.005 if elapsed < 0.5 else 0.02)
        p.returncode = 0  # reaped by wait4 above; keep Popen from waiting again
        seconds = time.monotonic() - t0
    with open(out_path, "rb") as f:
        stdout = f.read().decode("utf-8", "replace")
    with open(err_path, "rb") as f:
        stderr = f.read().decode("utf-8", "replace")
    sig = os.WTERMSIG(status) if os.WIFSIGNALED(status) else 0
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else -1
    return Result(case, code, sig, stdout, stderr, seconds, ru.ru_maxrss, timed_out, rss_killed)


def current_rss_kb(pid):
    try:
        with open("/proc/%d/statm" % pid) as f:
            return int(f.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)
    except (OSError, ValueError, IndexError):
        return 0


def nonfinite_in_json(value, path="$"):
    """Paths of NaN, inf or (outside NULL_ALLOWED_KEYS) null numbers in a parsed JSON value."""
    bad = []
    if isinstance(value, float):
        if not math.isfinite(value):
            bad.append(path)
    elif isinstance(value, dict):
        for k, v in value.items():
            if v is None and k not in NULL_ALLOWED_KEYS:
                bad.append(path + "." + k + " (null)")
            elif k not in NULL_ALLOWED_KEYS or v is not None:
                if k in NULL_ALLOWED_KEYS:
                    bad += [b for b in nonfinite_in_json(v, path + "." + k) if not b.endswith("(null)")]
                else:
                    bad += nonfinite_in_json(v, path + "." + k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            if v is None:
                bad.append("%s[%d] (null)" % (path, i))
            else:
                bad += nonfinite_in_json(v, "%s[%d]" % (path, i))
    return bad


def reject_constant(name):
    raise ValueError("non-standard JSON constant " + name)


def check(r, sanitized):
    """The list of contract violations of one run (empty: it passed)."""
    c = r.case
    problems = []
    if r.timed_out:
        problems.append("timeout after %.0f s" % r.seconds)
    if r.rss_killed or r.rss_kb > RSS_LIMIT_KB:
        problems.append("peak RSS %.0f MB above 2 GB" % (r.rss_kb / 1024.0))
    if r.sig and not r.timed_out and not r.rss_killed:
        problems.append("killed by signal %d (%s)" % (r.sig, signal.Signals(r.sig).name))
    if problems:
        return problems
    if sanitized and ("ERROR: AddressSanitizer" in r.stderr or "runtime error:" in r.stderr
                      or "ERROR: LeakSanitizer" in r.stderr):
        problems.append("sanitizer report: " + first_line(r.stderr, "ERROR:", "runtime error:"))
    if r.status not in (0, 1):
        problems.append("exit status %d" % r.status)
        return problems
    lines = r.stderr.splitlines()
    if r.status == 1:
        if len(lines) != 1 or not lines[0].startswith("descry: error: "):
            problems.append("exit 1 but stderr is not one 'descry: error:' line: %r" % r.stderr[:300])
        if c.get("budget") and "budget" not in r.stderr:
            problems.append("refused, but not by the memory budget: %r" % r.stderr[:200])
        if c.get("stderr") and not re.search(c["stderr"], r.stderr):
            problems.append("message does not match /%s/: %r" % (c["stderr"], r.stderr[:200]))
    if r.status == 0:
        if "--json" in c["args"]:
            try:
                j = json.loads(r.stdout, parse_constant=reject_constant)
                bad = nonfinite_in_json(j)
                if bad:
                    problems.append("non-finite or null numbers in JSON: " + ", ".join(bad[:5]))
            except ValueError as e:
                problems.append("stdout is not JSON: %s: %r" % (e, r.stdout[:200]))
        else:
            m = NONFINITE_TEXT.search(r.stdout)
            if m:
                problems.append("non-finite number in text output: %r" % line_of(r.stdout, m.start()))
        if c.get("stdout") and not re.search(c["stdout"], r.stdout):
            problems.append("stdout does not match /%s/: %r" % (c["stdout"], r.stdout[:200]))
    expect = c.get("expect", "any")
    if expect == "refuse" and r.status != 1:
        problems.append("must refuse (exit 1) but exited %d: %r" % (r.status, r.stdout[:200]))
    if expect == "ok" and r.status != 0:
        problems.append("must succeed but exited %d: %r" % (r.status, r.stderr[:300]))
    return problems


def first_line(text, *needles):
    for l in text.splitlines():
        if any(n in l for n in needles):
            return l.strip()[:200]
    return text[:200]


def line_of(text, pos):
    b = text.rfind("\n", 0, pos) + 1
    e = text.find("\n", pos)
    return text[b:e if e >= 0 else len(text)][:200]


# ----------------------------------------------------------------------------------------------
# The hostile files

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def off_text(V, F, header="OFF"):
    s = "%s\n%d %d 0\n" % (header, len(V), len(F))
    s += "".join("%s %s %s\n" % tuple(repr(float(c)) if isinstance(c, float) else str(c) for c in v) for v in V)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in F)
    return s


def obj_text(V, F):
    s = "".join("v %s %s %s\n" % tuple(str(c) for c in v) for v in V)
    s += "".join("f %s\n" % " ".join(str(i + 1) for i in f) for f in F)
    return s


def ply_ascii(V, F, extra_header=""):
    s = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % len(V)
    s += "element face %d\nproperty list uchar int vertex_indices\n%send_header\n" % (len(F), extra_header)
    s += "".join("%s %s %s\n" % tuple(str(c) for c in v) for v in V)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in F)
    return s


def ply_binary(V, F, vertex_count=None, face_count=None, truncate=None):
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
         "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        len(V) if vertex_count is None else vertex_count, len(F) if face_count is None else face_count)
    b = h.encode()
    for v in V:
        b += struct.pack("<3f", *v)
    for f in F:
        b += struct.pack("<B", len(f)) + struct.pack("<%di" % len(f), *f)
    return b if truncate is None else b[:truncate]


def stl_binary(tris, count=None, truncate=None):
    b = b"\0" * 80 + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        b += struct.pack("<3f", 0, 0, 0)
        for v in t:
            b += struct.pack("<3f", *v)
        b += b"\0\0"
    return b if truncate is None else b[:truncate]


def stl_ascii(tris):
    s = "solid t\n"
    for t in tris:
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %s %s %s\n" % tuple(str(c) for c in v) for v in t)
        s += "  endloop\n endfacet\n"
    return s + "endsolid t\n"


def tetra_tris(V=TETRA_V):
    return [tuple(V[i] for i in f) for f in TETRA_F]


def scaled(V, s):
    return [tuple(c * s for c in v) for v in V]


def hostile_meshes(quick):
    """name -> bytes or str. Every one a mesh a user might hand to any subcommand."""
    m = {}
    nan_V = [(0, 0, 0), (1, 0, 0), ("nan", 1, 0), (0, 0, 1)]
    inf_V = [(0, 0, 0), (1, 0, 0), ("inf", 1, 0), (0, 0, 1)]
    big_V = [(0, 0, 0), (1e308, 0, 0), (0, 1e308, 0), (0, 0, 1e308)]
    negbig_V = [(-1e308, -1e308, -1e308), (1e308, -1e308, -1e308), (-1e308, 1e308, -1e308), (-1e308, -1e308, 1e308)]
    # --- OFF
    m["empty.off"] = ""
    m["header_only.off"] = "OFF\n"
    m["wrong_magic.off"] = "FFO\n4 4 0\n"
    m["truncated.off"] = "OFF\n4 4 0\n0 0 0\n1 0 0\n"
    m["truncated_faces.off"] = off_text(TETRA_V, TETRA_F)[:-12]
    m["huge_counts.off"] = "OFF\n2000000000 2000000000 0\n0 0 0\n1 0 0\n"
    m["huge_counts2.off"] = "OFF\n99999999999999999999 1 0\n0 0 0\n"
    m["negative_counts.off"] = "OFF\n-4 -4 0\n"
    m["nan.off"] = off_text(nan_V, TETRA_F)
    m["inf.off"] = off_text(inf_V, TETRA_F)
    m["oob_index.off"] = off_text(TETRA_V, TETRA_F[:3] + [(1, 2, 99)])
    m["negative_index.off"] = off_text(TETRA_V, TETRA_F[:3] + [(1, 2, -1)])
    m["huge_index.off"] = off_text(TETRA_V, TETRA_F[:3] + [(1, 2, 99999999999999999999)])
    m["degenerate_face.off"] = off_text(TETRA_V, TETRA_F + [(0, 0, 1)])
    m["all_degenerate.off"] = off_text(TETRA_V, [(0, 0, 1), (1, 1, 2), (2, 3, 3)])
    m["collinear.off"] = off_text([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1, 2)])
    m["coincident.off"] = off_text([(0, 0, 0)] * 4, TETRA_F)
    m["coords_1e308.off"] = off_text(big_V, TETRA_F)
    m["coords_pm1e308.off"] = off_text(negbig_V, TETRA_F)
    m["scaled_1e200.off"] = off_text(scaled(TETRA_V, 1e200), TETRA_F)
    m["scaled_1e-200.off"] = off_text(scaled(TETRA_V, 1e-200), TETRA_F)
    m["underflow.off"] = off_text([(0, 0, 0), (1, 0, 0), (0, 1, 0), ("1e-400", 0, 1)], TETRA_F)
    m["overflow_literal.off"] = off_text([(0, 0, 0), (1, 0, 0), (0, 1, 0), ("1e400", 0, 1)], TETRA_F)
    m["no_faces.off"] = off_text(TETRA_V, [])
    m["no_vertices.off"] = "OFF\n0 0 0\n"
    m["single_triangle.off"] = off_text(TETRA_V[:3], [(0, 1, 2)])
    m["nonmanifold.off"] = off_text(TETRA_V + [(1, 1, 1)], [(0, 1, 2), (0, 1, 3), (0, 1, 4)])
    m["two_components.off"] = off_text(TETRA_V + [(x + 5, y, z) for x, y, z in TETRA_V],
                                       TETRA_F + [tuple(i + 4 for i in f) for f in TETRA_F])
    m["duplicate_faces.off"] = off_text(TETRA_V, TETRA_F + TETRA_F)
    m["unreferenced.off"] = off_text(TETRA_V + [(9, 9, 9)] * 3, TETRA_F)
    m["flat_quad.off"] = off_text([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [(0, 1, 2, 3)])
    m["face_arity_short.off"] = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1\n"
    m["face_arity_huge.off"] = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2000000000 0 1 2\n"
    m["face_arity_2.off"] = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n"
    m["text_in_coords.off"] = "OFF\n4 4 0\n0 0 0\n1 zero 0\n0 1 0\n0 0 1\n" + "3 0 1 2\n" * 4
    m["garbage.off"] = bytes(range(256)) * 8
    m["crlf.off"] = off_text(TETRA_V, TETRA_F).replace("\n", "\r\n")
    # --- OBJ
    m["empty.obj"] = ""
    m["garbage.obj"] = bytes((i * 37) % 256 for i in range(4096))
    m["nan.obj"] = obj_text(nan_V, TETRA_F)
    m["coords_1e308.obj"] = obj_text(big_V, TETRA_F)
    m["oob_index.obj"] = obj_text(TETRA_V, TETRA_F[:3]) + "f 1 2 99\n"
    m["zero_index.obj"] = obj_text(TETRA_V, TETRA_F[:3]) + "f 0 1 2\n"
    m["relative_oob.obj"] = obj_text(TETRA_V, TETRA_F[:3]) + "f -1 -2 -9\n"
    m["huge_index.obj"] = obj_text(TETRA_V, TETRA_F[:3]) + "f 1 2 99999999999999999999\n"
    m["short_vertex.obj"] = "v 1 2\nv 0 0 0\nv 1 0 0\nf 1 2 3\n"
    m["face_one_index.obj"] = obj_text(TETRA_V, []) + "f 1\n"
    m["degenerate.obj"] = obj_text(TETRA_V, TETRA_F + [(2, 2, 3)])
    m["only_comments.obj"] = "# nothing\n# here\n"
    # --- PLY
    m["empty.ply"] = ""
    m["header_only.ply"] = "ply\nformat ascii 1.0\n"
    m["no_end_header.ply"] = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
    m["huge_counts.ply"] = ply_ascii(TETRA_V, TETRA_F).replace("element vertex 4", "element vertex 2000000000")
    m["huge_counts_binary.ply"] = ply_binary(TETRA_V, TETRA_F, vertex_count=2000000000, face_count=2000000000)
    m["truncated_binary.ply"] = ply_binary(TETRA_V, TETRA_F, truncate=-7)
    m["nan.ply"] = ply_ascii(nan_V, TETRA_F)
    m["coords_1e308.ply"] = ply_ascii(big_V, TETRA_F).replace("property float", "property double")
    m["oob_index.ply"] = ply_ascii(TETRA_V, TETRA_F[:3] + [(1, 2, 99)])
    m["list_count_255.ply"] = ply_ascii(TETRA_V, TETRA_F).replace("3 1 2 3\n", "255 1 2 3\n")
    m["duplicate_vertex_element.ply"] = ply_ascii(TETRA_V, TETRA_F).replace(
        "element face", "element vertex 4\nproperty float x\nelement face")
    m["duplicate_face_element_empty.ply"] = ply_ascii(TETRA_V, TETRA_F).replace(
        "end_header", "element face 0\nproperty list uchar int vertex_indices\nend_header")
    m["duplicate_face_element_other.ply"] = ply_ascii(TETRA_V, TETRA_F).replace(
        "end_header", "element face 1\nproperty float q\nend_header") + "0.5\n"
    m["no_x_property.ply"] = ply_ascii(TETRA_V, TETRA_F).replace("property float x\n", "property float w\n")
    m["bad_format.ply"] = ply_ascii(TETRA_V, TETRA_F).replace("format ascii 1.0", "format ebcdic 9.9")
    m["bad_type.ply"] = ply_ascii(TETRA_V, TETRA_F).replace("property float y", "property quaternion y")
    m["degenerate.ply"] = ply_ascii(TETRA_V, TETRA_F + [(3, 3, 3)])
    # --- STL
    m["empty.stl"] = ""
    m["empty_solid.stl"] = "solid x\nendsolid x\n"
    m["huge_count.stl"] = stl_binary(tetra_tris(), count=0xFFFFFFFF)
    m["truncated.stl"] = stl_binary(tetra_tris(), truncate=150)
    m["nan.stl"] = stl_binary([((0, 0, 0), (1, 0, 0), (float("nan"), 1, 0))] + tetra_tris())
    m["coords_1e308.stl"] = stl_ascii(tetra_tris(big_V))
    m["degenerate.stl"] = stl_binary([((0, 0, 0), (0, 0, 0), (0, 0, 0))] + tetra_tris())
    m["ascii_truncated.stl"] = stl_ascii(tetra_tris())[:-60]
    m["ascii_garbage_vertex.stl"] = stl_ascii(tetra_tris()).replace("vertex 1 0 0", "vertex one 0 0", 1)
    # --- no format
    m["unknown.xyz"] = off_text(TETRA_V, TETRA_F)
    m["no_extension"] = off_text(TETRA_V, TETRA_F)
    if quick:
        keep = {"empty.off", "truncated.off", "huge_counts.off", "nan.off", "oob_index.off", "degenerate_face.off",
                "coords_1e308.off", "scaled_1e200.off", "no_faces.off", "two_components.off", "oob_index.obj",
                "huge_counts.ply", "duplicate_vertex_element.ply", "duplicate_face_element_empty.ply",
                "huge_count.stl", "degenerate.stl"}
        m = {k: v for k, v in m.items() if k in keep}
    return m


def write(path, content):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())


# ----------------------------------------------------------------------------------------------
# The cases


def mesh_cases(files, d):
    """Every single-mesh subcommand on every hostile file."""
    cases = []
    good = os.path.join(d, "good", "frame_0000.off")
    for name in files:
        f = os.path.join(d, "meshes", name)
        for args in (["info", f], ["info", f, "--json"], ["geodesic", f, "--source", "0", "--json"],
                     ["geodesic", f, "--source", "0", "--backend", "heat"], ["eigen", f, "--k", "2", "--json"],
                     ["histogram", f, "--grid", "24", "--json"], ["histogram", f, "--grid", "24", "--winding"],
                     ["reeb", f, "--json"], ["reeb", f, "--variant", "srg", "--json"], ["mds", f, "--json"],
                     ["distance", f, good, "--descriptor", "shvr", "--set", "grid=24", "--json"],
                     ["distance", good, f, "--descriptor", "extent", "--json"],
                     ["distance", f, f, "--descriptor", "amrg", "--json"],
                     ["distance", f, good, "--descriptor", "srg", "--json"]):
            cases.append({"name": name, "args": args})
    return cases


def argument_cases(d):
    """Hostile values of every numeric and list option of every subcommand. "refuse": must exit 1."""
    F = os.path.join(d, "good", "frame_0000.off")
    S = os.path.join(d, "good")
    S2 = os.path.join(d, "good2")
    DB = os.path.join(d, "db")
    SH = os.path.join(d, "shapes")
    OUT = os.path.join(d, "out")
    cases = []

    def refuse(*args, budget=False, stderr=None):
        cases.append({"args": list(args), "expect": "refuse", "budget": budget, "stderr": stderr})

    def ok(*args, stdout=None):
        cases.append({"args": list(args), "expect": "ok", "stdout": stdout})

    def anyc(*args):
        cases.append({"args": list(args), "expect": "any"})

    non_finite = ["nan", "inf", "-inf", "1e400", "NaN", "abc", "", "1,2", "0x10"]
    # --- top level
    refuse("frobnicate", stderr="frobnicate")
    refuse()
    refuse("--max-memory", "0", "info", F)
    refuse("--max-memory", "-1G", "info", F)
    refuse("--max-memory", "lots", "info", F)
    cases.append({"args": ["info", F], "expect": "refuse", "env": {"DESCRY_MAX_MEMORY": "nan"}})
    ok("--max-memory", "1G", "info", F, "--json")
    ok("info", F, "--max-memory", "1G", "--json")
    # --- geodesic
    for v in non_finite + ["-1"]:
        refuse("geodesic", F, "--source", "0", "--radius", v)
    for v in ["0,", ",0", "0,,1", "-1", "1e30", "99999999999999999999", "nan", "", "0.5", "2147483648"]:
        refuse("geodesic", F, "--source", v)
    refuse("geodesic", F, "--source", "0", "--backend", "warp")
    ok("geodesic", F, "--source", "0,1", "--radius", "0.5", "--json")
    ok("geodesic", F, "--source", "0", "-o", os.path.join(OUT, "g.txt"), "--json")
    refuse("geodesic", F, "--source", "0", "-o", os.path.join(d, "missing_dir", "g.txt"))
    refuse("geodesic", F, "--source", "0", "-o", S)
    # --- eigen
    for v in non_finite + ["0", "-1", "2147483648", "1.5", "1e9", "99999999999999999999"]:
        refuse("eigen", F, "--k", v)
    refuse("eigen", F, "--mass", "heavy")
    ok("eigen", F, "--k", "4", "--json")
    ok("eigen", F, "--k", "2", "-o", os.path.join(OUT, "phi.txt"), "--json")
    refuse("eigen", F, "--k", "2", "-o", os.path.join(d, "missing_dir", "phi.txt"))
    # --- histogram
    for v in non_finite + ["0", "-0.1", "-0"]:
        refuse("histogram", F, "--cell", v)
    refuse("histogram", F, "--cell", "1e-9", stderr=r"1e-09 m")
    refuse("histogram", F, "--cell", "0.05", "--grid", "32")
    for v in non_finite + ["0", "-1", "4097", "1e9", "2.5"]:
        refuse("histogram", F, "--grid", v)
    for v in ["0,10,20", "-5,10,20", "5,10", "5,10,20,1", "5,,20", "5,10,", "nan,1,1", "5.5,10,20", "", "1e30,1,1"]:
        refuse("histogram", F, "--bins", v)
    refuse("histogram", F, "--grid", "24", "--bins", "400,400,400", budget=True)
    refuse("histogram", F, "--grid", "24", "--bins", "100000,100000,100000", budget=True)
    refuse("--max-memory", "1M", "histogram", F, "--grid", "24", "--bins", "50,50,50", budget=True)
    refuse("--max-memory", "1G", "histogram", F, "--cell", "0.0001", budget=True)
    for v in non_finite + ["0", "-1.5"]:
        refuse("histogram", F, "--rmax", v)
    for v in ["0,0,0", "nan,0,1", "1,2", "0,0,inf", "1e400,0,0", ""]:
        refuse("histogram", F, "--up", v)
    refuse("histogram", F, "--binning", "hexagonal")
    refuse("histogram", F, "--winding", "--auto-inside")
    ok("histogram", F, "--grid", "24", "--json")
    ok("histogram", F, "--cell", "0.05", "--json")
    ok("histogram", F, "--cell", "0.05", stdout=r"cell 0\.05 m")
    ok("histogram", F, "--grid", "24", "-o", os.path.join(OUT, "h.json"), "--json")
    ok("histogram", F, "--grid", "24", "-o", os.path.join(OUT, "h.shvr"))
    refuse("histogram", F, "--grid", "24", "-o", os.path.join(d, "missing_dir", "h.json"))
    # --- reeb
    for v in non_finite + ["0", "-1", "1e9", "2147483648"]:
        refuse("reeb", F, "--levels", v)
    refuse("reeb", F, "--levels", "100000000", budget=True)
    for v in non_finite + ["-1", "13", "1e9"]:
        refuse("reeb", F, "--resolution", v)
    for v in non_finite + ["0", "-0.005"]:
        refuse("reeb", F, "--mu-coeff", v)
    refuse("reeb", F, "--variant", "xyz")
    refuse("reeb", F, "--morse", "xyz")
    refuse("reeb", F, "--variant", "srg", "-o", os.path.join(OUT, "r.json"))
    ok("reeb", F, "--levels", "8", "--json")
    ok("reeb", F, "--variant", "srg", "--levels", "8", "--json")
    ok("reeb", F, "-o", os.path.join(OUT, "r.json"), "--json")
    for v in non_finite:
        refuse("reeb", F, "--normalization", "fixed", "--mu-lo", v, "--mu-hi", "1")
        refuse("reeb", S, "--normalization", "fixed", "--mu-lo", "0", "--mu-hi", v)
    for v in ["-1", "1025", "1.5"]:
        refuse("reeb", S, "--threads", v)
    refuse("reeb", F, "--normalization", "fixed")  # one mesh: no reference to take
    refuse("reeb", F, "--normalization", "fixed", "--mu-lo", "1", "--mu-hi", "0.5")
    refuse("reeb", F, "--normalization", "xyz")
    refuse("reeb", F, "--mu-lo", "0.4", "--mu-hi", "1")  # without fixed
    refuse("reeb", S, "-o", os.path.join(OUT, "r.json"))
    refuse("reeb", os.path.join(d, "missing_dir"))
    ok("reeb", F, "--normalization", "fixed", "--mu-lo", "0.4", "--mu-hi", "1", "--json")
    ok("reeb", S, "--resolution", "2", "--normalization", "fixed", "--json", stdout=r'"flip_rate"')
    for v in non_finite + ["-0.1", "1", "2"]:
        refuse("reeb", F, "--min-leaf-area", v)
    refuse("reeb", F, "--variant", "srg", "--min-leaf-area", "0.01")
    ok("reeb", F, "--min-leaf-area", "0.01", "--json", stdout=r'"flattened_leaves"')
    ok("reeb", S, "--resolution", "2", "--min-leaf-area", "0.001", "--json", stdout=r'"min_leaf_area"')
    # --- mds
    for v in non_finite + ["-1", "1.5", "2147483648", "99999999999999999999", "3", "1000000"]:
        refuse("mds", F, "--landmarks", v)
    refuse("mds", F, "--backend", "teleport")
    ok("mds", F, "--json")
    ok("mds", F, "--landmarks", "10", "--json")
    ok("mds", F, "--dry-run")
    ok("mds", F, "--dry-run", "--json")
    ok("mds", F, "--landmarks", "10", "--dry-run", "--json")
    refuse("--max-memory", "1K", "mds", F, budget=True)
    # --- descriptor options (shared by distance, matrix, roc, retrieve, transitions, keyframes, query)
    G = os.path.join(d, "good", "frame_0001.off")
    for v in ["-1", "nan", "1e9", "4294967296", "abc"]:
        refuse("distance", F, G, "--descriptor", "extent", "--threads", v)
    refuse("distance", F, G, "--descriptor", "teleport")
    refuse("distance", F, G, "--descriptor", "shvr", "--metric", "cosine")
    for kv in ["grid=nan", "grid=0", "grid=-3", "grid=1e9", "cell=0", "cell=-1", "cell=nan", "rmax=0", "rmax=-1",
               "rmax=inf", "bins=0,1,1", "bins=400,400,400", "padding=-1", "azimuth=0", "azimuth=-4", "up=0,0,0",
               "scale=nan", "bogus=1", "grid", "=3", "grid=", "bins=5,,20"]:
        refuse("distance", F, G, "--descriptor", "shvr", "--set", kv)
    for kv in ["resolution=nan", "resolution=-1", "resolution=1e9", "resolution=2.5", "c=nan", "c=0", "c=-1",
               "c=inf", "threads=-1", "threads=1e12", "threads=nan"]:
        refuse("distance", F, G, "--descriptor", "amrg", "--set", kv)
    for kv in ["levels=nan", "levels=0", "levels=-5", "levels=1e12", "levels=2.5", "prune=nan", "prune=2",
               "prune=-1"]:
        refuse("distance", F, G, "--descriptor", "srg", "--set", kv)
    for kv in ["points=nan", "points=-1", "points=1e12", "landmarks=-1", "landmarks=nan",
               "landmarks=2.5", "threads=-1", "method=magic", "distance=far", "alignment=up", "backend=teleport"]:
        refuse("distance", F, G, "--descriptor", "mds", "--set", kv)
    refuse("distance", F, G, "--descriptor", "extent", "--set", "x=1")
    refuse("distance", F, G, "--descriptor", "extent", "--cache", os.path.join(F, "sub"))
    refuse("distance", F, G, "--descriptor", "extent", "--cache", F)
    refuse("matrix", S, "--descriptor", "extent", "--cache", F)
    ok("distance", F, G, "--descriptor", "extent", "--cache", os.path.join(OUT, "cache"), "--json")
    ok("distance", F, G, "--descriptor", "shvr", "--set", "grid=24", "--set", "bins=4,4,8", "--json")
    ok("distance", F, G, "--descriptor", "amrg", "--set", "resolution=3", "--json")
    ok("distance", F, G, "--descriptor", "srg", "--set", "levels=16", "--json")
    ok("distance", F, G, "--descriptor", "mds", "--set", "points=50", "--json")
    # --- matrix
    for v in non_finite + ["-1", "1e9", "2147483648", "2.5"]:
        refuse("matrix", S, "--descriptor", "extent", "--window", v)
    for v in non_finite + ["-1", "0", "1e9", "1e300"]:
        refuse("matrix", S, "--descriptor", "extent", "--gaussian", v)
    refuse("matrix", S, "--descriptor", "extent", "--gaussian", "1", "--window", "2")
    for v in non_finite + ["0", "-1", "2.5"]:
        refuse("matrix", S, "--descriptor", "extent", "--png", os.path.join(OUT, "m.png"), "--scale", v)
    refuse("matrix", S, "--descriptor", "extent", "--png", os.path.join(OUT, "m.png"), "--scale", "1000000",
           budget=True)
    refuse("matrix", S, "--descriptor", "extent", "--scale", "4")
    refuse("matrix", S, "--descriptor", "extent", "--png", os.path.join(OUT, "m.png"), "--colormap", "rainbow")
    refuse("matrix", S, "--descriptor", "extent", "-o", os.path.join(d, "missing_dir", "m.npy"))
    refuse("--max-memory", "100", "matrix", S, "--descriptor", "extent", budget=True)
    ok("matrix", S, "--descriptor", "extent", "--json")
    ok("matrix", S, S2, "--descriptor", "shvr", "--set", "grid=24", "--gaussian", "1.5", "--values", "--json")
    ok("matrix", S, "--descriptor", "extent", "--png", os.path.join(OUT, "m.png"), "--scale", "3", "-o",
       os.path.join(OUT, "m.npy"), "--csv", os.path.join(OUT, "m.csv"), "--json")
    ok("matrix", S, "--descriptor", "extent", "--dry-run")
    ok("matrix", S, S2, "--descriptor", "shvr", "--dry-run", "--json")
    # --- roc
    for v in non_finite + ["-1", "0", "1e9"]:
        refuse("roc", DB, "--descriptor", "extent", "--people", v)
    for v in non_finite + ["-1", "0", "1.5"]:
        refuse("roc", DB, "--descriptor", "extent", "--gt-threshold", v)
    for v in non_finite + ["-1", "0"]:
        refuse("roc", DB, "--descriptor", "extent", "--gt-distance", v)
    for v in non_finite + ["-5", "-2", "1e9"]:
        refuse("roc", DB, "--descriptor", "extent", "--exclude-band", v)
    for v in non_finite + ["-1", "0", "1", "2.5"]:
        refuse("roc", DB, "--descriptor", "extent", "--points", v)
    refuse("roc", DB, "--descriptor", "extent", "--points", "1000000000", budget=True)
    for v in ["0,", ",2", "0,,2", "-1", "nan", "", "2.5", "1e9"]:
        refuse("roc", DB, "--descriptor", "extent", "--windows", v)
    refuse("roc", DB, "--descriptor", "extent", "--window", "2", "--windows", "0,2")
    refuse("roc", DB, "--descriptor", "extent", "--motions", "")
    refuse("roc", DB, "--descriptor", "extent", "--motions", "walk,,run")
    refuse("roc", DB, "--descriptor", "extent", "--motions", "fly")
    refuse("roc", DB, "--descriptor", "extent", "--gt-threshold", "0.2", "--gt-distance", "0.1")
    refuse("roc", DB, "--descriptor", "extent", "--csv", os.path.join(d, "missing_dir", "r.csv"))
    ok("roc", DB, "--descriptor", "extent", "--json")
    ok("roc", DB, "--descriptor", "extent", "--windows", "0,1", "--points", "11", "--json")
    ok("roc", DB, "--descriptor", "extent", "--gt-distance", "0.01", "--exclude-band", "-1", "--people", "1",
       "--motions", "walk", "--csv", os.path.join(OUT, "roc.csv"), "--json")
    ok("roc", DB, "--descriptor", "shvr", "--dry-run")
    ok("roc", DB, "--descriptor", "shvr", "--windows", "0,2", "--dry-run", "--json")
    # --people as indices and ranges (the database has 2 people), ground-truth sweeps, pair sets
    for v in ["1-0", "0,,1", "0,0", "0-1,1", "2-3", "0-99999999999", "a-b", "0-", "-0", "1e-1", ",0", "0,"]:
        refuse("roc", DB, "--descriptor", "extent", "--people", v)
    for v in ["", "0", "1.5", "nan", "0.1,", "0.1,,0.2", "-0.1", "inf"]:
        refuse("roc", DB, "--descriptor", "extent", "--gt-thresholds", v)
    for v in ["", "0", "-1", "inf", "0.01,nan"]:
        refuse("roc", DB, "--descriptor", "extent", "--gt-distances", v)
    refuse("roc", DB, "--descriptor", "extent", "--pairs", "sideways")
    refuse("roc", DB, "--descriptor", "extent", "--pairs", "cross", "--motions", "walk")
    ok("roc", DB, "--descriptor", "extent", "--people", "1-1", "--gt-thresholds", "0.02,0.2,1",
       "--gt-distances", "0.0001,0.05", "--windows", "0,1", "--json")
    ok("roc", DB, "--descriptor", "extent", "--people", "0,1", "--pairs", "cross", "--gt-threshold", "0.9", "--json")
    ok("roc", DB, "--descriptor", "extent", "--pairs", "all", "--gt-distances", "0.05", "--gt-threshold", "0.9",
       "--exclude-window", "--window", "1")
    ok("roc", DB, "--descriptor", "shvr", "--pairs", "all", "--gt-thresholds", "0.1,0.2", "--dry-run", "--json")
    # --- retrieve
    ok("retrieve", SH, "--descriptor", "extent", "--json")
    refuse("retrieve", SH, "--descriptor", "extent", "--matrix", os.path.join(d, "missing_dir", "d.npy"))
    refuse("retrieve", F, "--descriptor", "extent")
    # --- transitions
    for r in ["5:2", "100:200", "-3:", ":-3", "1:1", "a:b", "1", "1:2:3", "", "2147483648:", "0:2147483648"]:
        refuse("transitions", S, S2, "--descriptor", "extent", "--a-range", r)
        refuse("transitions", S, S2, "--descriptor", "extent", "--b-range", r)
    for flag in ["--count", "--margin", "--separation", "--exclude-band"]:
        for v in non_finite + ["-5", "1e9", "2.5"]:
            refuse("transitions", S, S2, "--descriptor", "extent", flag, v)
    refuse("transitions", S, S2, "--descriptor", "extent", "--count", "0")
    refuse("transitions", S, S2, "--descriptor", "extent", "--margin", "100")
    ok("transitions", S, S2, "--descriptor", "extent", "--a-range", "0:3", "--b-range", "1:", "--json")
    ok("transitions", S, S, "--descriptor", "extent", "--count", "2", "--json")
    # --- keyframes
    for v in non_finite + ["0", "-1", "1e9", "2.5"]:
        refuse("keyframes", S, "--descriptor", "extent", "--count", v)
    for v in non_finite + ["-1", "0"]:
        refuse("keyframes", S, "--descriptor", "extent", "--max-distortion", v)
    for v in non_finite + ["-1"]:
        refuse("keyframes", S, "--descriptor", "extent", "--lambda", v)
    for v in non_finite + ["0", "-1", "1e9"]:
        refuse("keyframes", S, "--descriptor", "extent", "--max-count", v)
    for v in non_finite + ["-1", "1e9"]:
        refuse("keyframes", S, "--descriptor", "extent", "--max-segment", v)
    refuse("keyframes", S, "--descriptor", "extent", "--count", "5", "--max-count", "2")
    refuse("keyframes", S, "--descriptor", "extent", "--count", "2", "--lambda", "0.1")
    refuse("keyframes", S, "--descriptor", "extent", "--count", "100")
    refuse("keyframes", S, "--descriptor", "extent", "--csv", os.path.join(d, "missing_dir", "k.csv"))
    ok("keyframes", S, "--descriptor", "extent", "--json")
    ok("keyframes", S, "--descriptor", "extent", "--count", "2", "--json")
    ok("keyframes", S, "--descriptor", "extent", "--lambda", "0", "--json")
    ok("keyframes", S, "--descriptor", "extent", "--max-distortion", "0.5", "--csv", os.path.join(OUT, "k.csv"))
    # --- query
    for v in non_finite + ["-1", "6", "1e9", "2.5", "2147483648"]:
        refuse("query", S, "--frame", v, "--descriptor", "extent")
    for v in non_finite + ["-0.1", "1.5"]:
        refuse("query", S, "--frame", "0", "--descriptor", "extent", "--threshold", v)
    for v in non_finite + ["-5", "-2", "2.5", "1e9"]:
        refuse("query", S, "--frame", "0", "--descriptor", "extent", "--max-matches", v)
    for v in non_finite + ["-1", "1e9"]:
        refuse("query", S, "--frame", "0", "--descriptor", "extent", "--separation", v)
    refuse("query", S, "--frame", "0", "--descriptor", "extent", "--gaussian", "1e9")
    ok("query", S, "--frame", "1", "--descriptor", "extent", "--threshold", "0.5", "--max-matches", "-1", "--json")
    ok("query", S, "--frame", "1", "--target", S2, "--descriptor", "extent", "--gaussian", "1", "--json")
    # --- synth
    for v in non_finite + ["0", "-1", "2.5"]:
        refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", v, "-o", os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "1000000000", "--vertices", "200",
           "-o", os.path.join(OUT, "s"), budget=True)
    for v in non_finite + ["-1", "1e300", "1000"]:
        refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--unstructured",
               "--noise", v, "-o", os.path.join(OUT, "s"))
    for v in non_finite + ["0", "99", "-1", "2.5", "1e12"]:
        refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--vertices", v, "-o",
               os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--vertices", "1000000000",
           "-o", os.path.join(OUT, "s"), budget=True)
    for v in ["-1", "14", "nan", "nobody", ""]:
        refuse("synth", "sequence", "--person", v, "--motion", "walk", "--frames", "2", "-o", os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "fly", "--frames", "2", "-o", os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--format", "stl", "-o",
           os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--seed", "-1", "-o",
           os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "--noise", "0.01", "-o",
           os.path.join(OUT, "s"))
    refuse("synth", "sequence", "--person", "0", "--motion", "walk", "--frames", "2", "-o", F)
    for v in non_finite + ["0", "-1", "15"]:
        refuse("synth", "database", "--people", v, "--frames", "2", "-o", os.path.join(OUT, "d"))
    for v in ["", ",", "walk,", "walk,,run", "fly"]:
        refuse("synth", "database", "--people", "1", "--motions", v, "--frames", "2", "-o", os.path.join(OUT, "d"))
    refuse("synth", "database", "--frames", "1000000000", "-o", os.path.join(OUT, "d"), budget=True)
    refuse("synth", "database", "--people", "1", "--motions", "walk", "--frames", "2", "--threads", "-1", "-o",
           os.path.join(OUT, "d"))
    for v in non_finite + ["0", "-1", "2.5"]:
        refuse("synth", "shapes", "--per-class", v, "-o", os.path.join(OUT, "h"))
    refuse("synth", "shapes", "--per-class", "1000000000", "-o", os.path.join(OUT, "h"), budget=True)
    refuse("synth", "shapes", "--classes", "", "-o", os.path.join(OUT, "h"))
    refuse("synth", "shapes", "--classes", "human,,hand", "-o", os.path.join(OUT, "h"))
    refuse("synth", "shapes", "--classes", "dragon", "-o", os.path.join(OUT, "h"))
    for v in non_finite + ["0", "99", "-1"]:
        refuse("synth", "shapes", "--per-class", "1", "--vertices", v, "-o", os.path.join(OUT, "h"))
    refuse("synth", "bogus")
    refuse("synth")
    ok("synth", "people", "--json")
    ok("synth", "sequence", "--person", "1", "--motion", "run", "--frames", "2", "--vertices", "150", "-o",
       os.path.join(OUT, "s_ok"), "--json")
    ok("synth", "database", "--people", "1", "--motions", "walk", "--frames", "2", "--vertices", "150", "-o",
       os.path.join(OUT, "d_ok"), "--json")
    ok("synth", "database", "--people", "2", "--frames", "3", "-o", os.path.join(OUT, "d_dry"), "--dry-run")
    ok("synth", "database", "--people", "2", "--frames", "3", "-o", os.path.join(OUT, "d_dry"), "--dry-run",
       "--json")
    ok("synth", "shapes", "--per-class", "1", "--classes", "ant", "--vertices", "150", "-o",
       os.path.join(OUT, "h_ok"), "--json")
    return [c for c in cases if c]


def folder_cases(d, files):
    """Broken sequence folders, databases and shape collections, for every sequence subcommand."""
    cases = []
    seqs = []
    # folders: empty, non-mesh files only, a broken frame among good ones, differing vertex counts
    base = os.path.join(d, "folders")
    empty = os.path.join(base, "empty")
    os.makedirs(empty, exist_ok=True)
    seqs.append(empty)
    junk = os.path.join(base, "junk")
    write(os.path.join(junk, "readme.txt"), "not a mesh\n")
    write(os.path.join(junk, "data.bin"), b"\x00\x01")
    seqs.append(junk)
    good_frames = sorted(os.listdir(os.path.join(d, "good")))
    for bad in files:
        folder = os.path.join(base, "broken_" + bad.replace(".", "_"))
        shutil.copytree(os.path.join(d, "good"), folder)
        ext = os.path.splitext(bad)[1] or ".off"
        if ext != ".off":
            os.remove(os.path.join(folder, "frame_0001.off"))
        shutil.copy(os.path.join(d, "meshes", bad), os.path.join(folder, "frame_0001" + ext))
        seqs.append(folder)
    mixed = os.path.join(base, "mixed_counts")
    shutil.copytree(os.path.join(d, "good"), mixed)
    shutil.copy(os.path.join(d, "meshes", "two_components.off"), os.path.join(mixed, "frame_0002.off"))
    seqs.append(mixed)
    seqs.append(os.path.join(base, "does_not_exist"))
    seqs.append(os.path.join(d, "good", "frame_0000.off"))  # a file, not a folder
    for s in seqs:
        for args in (["matrix", s, "--descriptor", "extent", "--json"],
                     ["matrix", s, "--descriptor", "shvr", "--set", "grid=24", "--json"],
                     ["keyframes", s, "--descriptor", "extent", "--json"],
                     ["transitions", s, s, "--descriptor", "extent", "--json"],
                     ["query", s, "--frame", "0", "--descriptor", "extent", "--json"],
                     ["matrix", s, "--descriptor", "extent", "--dry-run", "--json"]):
            cases.append({"name": os.path.basename(s), "args": args})
    # databases: empty, sequence.json corrupt / wrong size / non-square / non-finite / constant
    dbs = os.path.join(d, "dbs")
    good_seq = os.path.join(d, "db", "person_00", "walk")

    def db_with(name, manifest=None, frames_from=good_seq, drop_manifest=False):
        root = os.path.join(dbs, name)
        seq = os.path.join(root, "person_00", "walk")
        shutil.copytree(frames_from, seq)
        if drop_manifest and os.path.exists(os.path.join(seq, "sequence.json")):
            os.remove(os.path.join(seq, "sequence.json"))
        if manifest is not None:
            write(os.path.join(seq, "sequence.json"), manifest)
        return root

    n = len([f for f in os.listdir(good_seq) if f.endswith(".off")])
    row = lambda v: "[" + ", ".join([v] * n) + "]"
    db_list = [
        db_with("corrupt_json", "{not json"),
        db_with("wrong_size", '{"ground_truth": {"distance": [[0, 1], [1, 0]]}}'),
        db_with("not_square", '{"ground_truth": {"distance": [[0, 1, 2], [1, 0]]}}'),
        db_with("not_numbers", '{"ground_truth": {"distance": [' + ", ".join([row('"x"')] * n) + ']}}'),
        db_with("overflowing", '{"ground_truth": {"distance": [' + ", ".join([row("1e999")] * n) + ']}}'),
        db_with("negative", '{"ground_truth": {"distance": [' + ", ".join([row("-1")] * n) + ']}}'),
        db_with("zero", '{"ground_truth": {"distance": [' + ", ".join([row("0")] * n) + ']}}'),
        db_with("huge", '{"ground_truth": {"distance": [' + ", ".join([row("1e308")] * n) + ']}}'),
        db_with("distance_object", '{"ground_truth": {"distance": {"a": 1}}}'),
        db_with("no_manifest_mixed", None, os.path.join(base, "mixed_counts"), drop_manifest=True),
        db_with("broken_frame", None, os.path.join(base, "broken_nan_off"), drop_manifest=True),
        os.path.join(base, "empty"),
        os.path.join(d, "dbs", "does_not_exist"),
    ]
    for db in db_list:
        cases.append({"name": os.path.basename(db), "args": ["roc", db, "--descriptor", "extent", "--json"]})
        cases.append({"name": os.path.basename(db), "args": ["roc", db, "--descriptor", "extent", "--dry-run"]})
    # shape collections
    shp = os.path.join(d, "shapesets")
    good_shape = os.path.join(d, "good", "frame_0000.off")

    def shapes_with(name, files_content):
        root = os.path.join(shp, name)
        for rel, content in files_content.items():
            if content is None:
                os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
                shutil.copy(good_shape, os.path.join(root, rel))
            else:
                write(os.path.join(root, rel), content)
        return root

    shape_sets = [
        shapes_with("bad_json", {"labels.json": "[{"}),
        shapes_with("json_no_class", {"labels.json": '{"shapes": [{"file": "a.off"}]}', "a.off": None}),
        shapes_with("json_file_not_string", {"labels.json": '{"shapes": [{"file": 3, "class": "a"}]}'}),
        shapes_with("json_missing_file", {"labels.json": '{"shapes": [{"file": "nope.off", "class": "a"}]}'}),
        shapes_with("json_empty", {"labels.json": '{"shapes": []}'}),
        shapes_with("json_not_object", {"labels.json": '42'}),
        shapes_with("csv_no_comma", {"labels.csv": "a.off\n", "a.off": None}),
        shapes_with("csv_missing_file", {"labels.csv": "file,class\nnope.off,a\n"}),
        shapes_with("single_class", {"a/x.off": None, "a/y.off": None}),
        shapes_with("single_shape", {"a/x.off": None}),
        shapes_with("broken_member", {"a/x.off": None, "a/y.off": None, "b/x.off": None,
                                      "b/y.off": off_text([(0, 0, 0), (1, 0, 0), ("nan", 1, 0), (0, 0, 1)], TETRA_F)}),
        shapes_with("no_classes", {"readme.txt": "x"}),
    ]
    for s in shape_sets:
        cases.append({"name": os.path.basename(s), "args": ["retrieve", s, "--descriptor", "extent", "--json"]})
    return cases


def make_fixtures(cli, d, quick):
    """Good sequences, a small database and shapes made by `descry synth` itself, and the files."""
    def synth(*args):
        r = subprocess.run([cli, "synth"] + list(args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           timeout=120)
        if r.returncode != 0:
            sys.exit("hostile.py: could not make fixtures: descry synth %s: %s" % (" ".join(args), r.stderr.decode()))

    synth("sequence", "--person", "0", "--motion", "walk", "--frames", "6", "--vertices", "150", "-o",
          os.path.join(d, "good"))
    synth("sequence", "--person", "3", "--motion", "run", "--frames", "5", "--vertices", "150", "-o",
          os.path.join(d, "good2"))
    synth("database", "--people", "2", "--motions", "walk,run", "--frames", "4", "--vertices", "150", "-o",
          os.path.join(d, "db"))
    synth("shapes", "--per-class", "2", "--classes", "human,ant", "--vertices", "150", "-o", os.path.join(d, "shapes"))
    os.makedirs(os.path.join(d, "out"), exist_ok=True)
    files = hostile_meshes(quick)
    for name, content in files.items():
        write(os.path.join(d, "meshes", name), content)
    # Big but honest: a 1M-corner polygon and a 2M-vertex declared-and-present file are only for info.
    return sorted(files)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.environ.get("DESCRY_CLI"), help="the built descry (default: $DESCRY_CLI)")
    ap.add_argument("--quick", action="store_true", help="a subset, for sanitizer builds")
    ap.add_argument("--sanitized", action="store_true", help="also fail on sanitizer reports on stderr")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--rss-limit-mb", type=float, default=2048.0, help="peak RSS allowed per run (default 2 GB)")
    ap.add_argument("--keep", help="work in this folder and keep it (default: a temporary folder)")
    ap.add_argument("--filter", help="only cases whose command line contains this text")
    ap.add_argument("--list", action="store_true", help="print every case and its outcome")
    opts = ap.parse_args()
    if not opts.cli or not os.path.exists(opts.cli):
        sys.exit("hostile.py: no descry executable (--cli or DESCRY_CLI): %r" % opts.cli)
    cli = os.path.abspath(opts.cli)
    global RSS_LIMIT_KB
    RSS_LIMIT_KB = int(opts.rss_limit_mb * 1024)
    d = opts.keep or tempfile.mkdtemp(prefix="descry-hostile-")
    if opts.keep:
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
    t0 = time.monotonic()
    try:
        files = make_fixtures(cli, d, opts.quick)
        broken = [f for f in files if f in ("nan.off", "truncated.off", "oob_index.obj", "huge_counts.ply",
                                            "coords_1e308.off", "degenerate_face.off", "empty.stl")]
        cases = mesh_cases(files, d) + argument_cases(d) + folder_cases(d, broken)
        if opts.quick:
            # Every refusal that must come from the budget, every 12th other argument case, and the
            # hostile files through info only: the sanitizers look for memory errors on each code
            # path once (the Release run covers every case, the fuzzers the readers).
            cases = [c for i, c in enumerate(cases)
                     if c.get("budget") or (c.get("expect", "any") != "any" and i % 12 == 0)
                     or (c.get("expect", "any") == "any" and c["args"][0] == "info")]
        if opts.filter:
            cases = [c for c in cases if opts.filter in " ".join(c["args"])]
        with ThreadPoolExecutor(max_workers=opts.jobs) as pool:
            results = list(pool.map(lambda c: run_child(cli, c, opts.timeout, d), cases))
        failures = 0
        for r in results:
            probs = check(r, opts.sanitized)
            shown = " ".join(a if a and " " not in a else repr(a) for a in r.case["args"]).replace(d + "/", "")
            if probs:
                failures += 1
                print("FAIL descry %s\n     %s" % (shown, "\n     ".join(probs)))
            elif opts.list:
                print("ok   descry %s -> %d %s" % (shown, r.status, r.stderr.strip()[:160]))
        slowest = max(results, key=lambda r: r.seconds) if results else None
        peak = max(results, key=lambda r: r.rss_kb) if results else None
        print("hostile corpus: %d runs, %d failed, %.1f s (slowest %.1f s, peak RSS %.0f MB)" % (
            len(results), failures, time.monotonic() - t0, slowest.seconds if slowest else 0,
            (peak.rss_kb / 1024.0) if peak else 0))
        return 1 if failures else 0
    finally:
        if not opts.keep:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
