#!/usr/bin/env python3
"""Functions a reader can hold: no function body in include/descry longer than LIMIT lines.

    scripts/check_function_length.py [--root DIR] [--limit 120] [--top N]

A function is a brace block opened at namespace or class scope after a parameter list; nested
lambdas and blocks count towards the function that holds them. Exits 1 for a function above the
limit that is not in KNOWN (today's long functions, each with the reason it remains) or for a
KNOWN entry that is now short enough (so the list only shrinks). --top N also prints the N
longest functions.
"""
import argparse
import os
import re
import sys

LIMIT = 120
# "header:function" -> why it is still one function. Each is to be split into named stages.
KNOWN = {
}

CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else|try)\b\s*(\(|\{|$)")
SCOPE = re.compile(r"\b(namespace|struct|class|union|enum)\b")


def strip(line):
    """The line without comments and string/char literals (braces inside them do not count)."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//", 1)[0]


def untemplated(header):
    """The header without `template <...>` parameter lists (their defaults hold '=' and '(')."""
    out, depth, i = "", 0, 0
    while i < len(header):
        if depth == 0 and header.startswith("template", i):
            j = header.find("<", i)
            if j >= 0 and header[i + 8:j].strip() == "":
                depth, i = 1, j + 1
                while i < len(header) and depth:
                    depth += {"<": 1, ">": -1}.get(header[i], 0)
                    i += 1
                continue
        out += header[i]
        i += 1
    return out


def functions(path):
    """(name, first line, length) of every function body in the file."""
    out = []
    stack = []  # per open brace: 'scope' (namespace/class/enum/other) or ('fn', name, start)
    header = ""  # text since the last ; { or } at scope level
    in_block_comment = False
    with open(path, encoding="utf-8") as fh:
        lines = fh.readlines()
    for no, raw in enumerate(lines, 1):
        line = raw
        if in_block_comment:
            if "*/" not in line:
                continue
            line = line.split("*/", 1)[1]
            in_block_comment = False
        while "/*" in line:
            a, _, rest = line.partition("/*")
            if "*/" in rest:
                line = a + rest.split("*/", 1)[1]
            else:
                line, in_block_comment = a, True
        line = strip(line).replace("{}", "")  # empty braces (default arguments, {} initialisers)
        if line.lstrip().startswith("#"):
            continue
        for ch in line:
            inside_fn = any(isinstance(s, tuple) for s in stack)
            if ch == "{":
                if inside_fn:
                    stack.append("block")
                elif SCOPE.search(header) and "(" not in header.split(SCOPE.search(header).group(0))[0][-1:]:
                    stack.append("scope")
                elif ")" in header and not CONTROL.search(header.strip()) and "=" not in untemplated(header).split("(")[0]:
                    name = re.findall(r"([~\w:]+|operator\S+)\s*\(", untemplated(header))
                    stack.append(("fn", name[0] if name else "?", no))
                else:
                    stack.append("scope")
                header = ""
            elif ch == "}":
                if stack:
                    top = stack.pop()
                    if isinstance(top, tuple):
                        out.append((top[1], top[2], no - top[2] + 1))
                header = ""
            elif ch == ";":
                if not inside_fn:
                    header = ""
            else:
                if not inside_fn:
                    header += ch
        if not any(isinstance(s, tuple) for s in stack):
            header += " "
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--limit", type=int, default=LIMIT)
    ap.add_argument("--top", type=int, default=0)
    args = ap.parse_args()
    base = os.path.join(args.root, "include", "descry")
    found = []
    for d, _, files in os.walk(base):
        for f in sorted(files):
            if f.endswith(".hpp"):
                p = os.path.join(d, f)
                rel = os.path.relpath(p, base).replace(os.sep, "/")
                found += [(n, rel, name, line) for name, line, n in functions(p)]
    found.sort(reverse=True)
    errors, seen = [], set()
    for n, rel, name, line in found:
        if n <= args.limit:
            break
        key = "%s:%s" % (rel, name)
        if key in KNOWN:
            seen.add(key)
            print("note: known: %s:%d %s, %d lines (%s)" % (rel, line, name, n, KNOWN[key]))
        else:
            errors.append("%s:%d %s is %d lines (limit %d)" % (rel, line, name, n, args.limit))
    for k in sorted(set(KNOWN) - seen):
        errors.append("%s is listed in KNOWN but is now within the limit: remove it from the list" % k)
    for n, rel, name, line in found[: args.top]:
        print("%5d  %s:%d %s" % (n, rel, line, name))
    for e in errors:
        print("error: " + e)
    print("functions: %d checked, %d above %d lines (%d known)" % (len(found), len([f for f in found if f[0] > args.limit]),
                                                                 args.limit, len(seen)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
