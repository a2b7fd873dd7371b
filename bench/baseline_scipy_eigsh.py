#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""Baseline for bench_spectral: the second Laplace-Beltrami eigenpair with scipy.

Usage: baseline_scipy_eigsh.py MESH.off [K]

Builds the cotangent stiffness C and the barycentric lumped mass R with numpy (not timed), then
times scipy.sparse.linalg.eigsh(C, k=K, M=R, sigma=-1e-6 / area, which='LM') -- shift-invert
Lanczos (ARPACK) over a sparse LU (SuperLU) of C - sigma R, the same problem descry solves.
Prints one JSON line: {"seconds": ..., "cpu_seconds": ..., "eigenvalues": [...], "vertices": N}
(cpu_seconds: process CPU time of the same call, less sensitive to a loaded machine).
Needs python3-numpy and python3-scipy (Debian).
"""
import json
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla


def read_off(path):
    with open(path) as f:
        tokens = []
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                tokens.extend(line.split())
    if tokens[0].upper().startswith("OFF"):
        head = tokens[0][3:]
        tokens = ([head] if head else []) + tokens[1:]
    nv, nf = int(tokens[0]), int(tokens[1])
    pos = 3
    V = np.array(tokens[pos:pos + 3 * nv], dtype=float).reshape(nv, 3)
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tokens[pos])
        idx = [int(t) for t in tokens[pos + 1:pos + 1 + n]]
        pos += 1 + n
        for k in range(1, n - 1):  # fan triangulation of polygons
            faces.append((idx[0], idx[k], idx[k + 1]))
    return V, np.array(faces, dtype=np.int64)


def cotan_and_mass(V, F):
    n = V.shape[0]
    I, J, W = [], [], []
    for k in range(3):
        a, b, c = F[:, k], F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        u, v = V[b] - V[a], V[c] - V[a]
        cross = np.linalg.norm(np.cross(u, v), axis=1)
        cot = (u * v).sum(1) / np.maximum(cross, 1e-300)
        I.append(b)
        J.append(c)
        W.append(0.5 * cot)
    I, J, W = np.concatenate(I), np.concatenate(J), np.concatenate(W)
    off = sp.coo_matrix((-W, (I, J)), shape=(n, n))
    off = off + off.T
    C = (off - sp.diags(np.asarray(off.sum(axis=1)).ravel())).tocsc()
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    a = np.zeros(n)
    for k in range(3):
        np.add.at(a, F[:, k], area / 3.0)
    return C, sp.diags(a).tocsc(), area.sum()


def main():
    path = sys.argv[1]
    k = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    V, F = read_off(path)
    C, R, total = cotan_and_mass(V, F)
    t0 = time.perf_counter()
    c0 = time.process_time()
    vals, _ = sla.eigsh(C, k=k, M=R, sigma=-1e-6 / total, which="LM")
    t1 = time.perf_counter()
    c1 = time.process_time()
    print(json.dumps({"seconds": t1 - t0, "cpu_seconds": c1 - c0, "eigenvalues": sorted(vals.tolist()), "vertices": int(V.shape[0])}))


if __name__ == "__main__":
    main()
