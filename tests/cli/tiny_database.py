# SPDX-License-Identifier: MPL-2.0
"""Shared by the script tests of tests/cli (roc_flags.py, tune_protocol.py): the --cli argument, a
tiny generated database in a temporary folder, and the failure message."""
import argparse
import os
import subprocess
import sys
import tempfile


def check(name, cond, msg):
    if not cond:
        sys.exit(f"{name}: FAILED: {msg}")


def with_tiny_database(people, motions, frames, vertices, body):
    """Parses --cli, generates `descry synth database` with these sizes and calls
    body(cli, db, tmp) with the database folder inside the temporary folder tmp."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True, help="the built descry")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "db")
        subprocess.run([a.cli, "synth", "database", "--people", str(people), "--motions", motions, "--frames",
                        str(frames), "--vertices", str(vertices), "--output", db, "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
        body(a.cli, db, tmp)
