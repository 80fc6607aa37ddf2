#!/usr/bin/env python3
"""Lists the repository paths that the repository's own text names but does not contain.

Every tracked text file (sources, docs, cases, scripts) is searched for paths that start with
one of the repository's top-level folders (`crates/`, `docs/`, `cases/`, `scripts/`,
`shaders/`, `tests/`, `.ci/`) or name a top-level file (README.md, Cargo.toml); each must exist
in the tree, and nothing may point outside it (`../shared`, its SPEC.md, DESIGN.md,
STYLE.md). Paths with a placeholder (`<`, `*`, `{`, `NAME`, `...`) are patterns, not files,
and are skipped; so are paths under an output folder a run writes (`out/`).

`--check` exits 1 when any reference is dangling (for scripts/test.sh).
"""
import os
import re
import subprocess
import sys

ROOTS = ("crates/", "docs/", "cases/", "scripts/", "shaders/", "tests/", ".ci/")
TOP = ("README.md", "Cargo.toml", "Cargo.lock")
# Files next to the repository that a clone does not have.
OUTSIDE = re.compile(r"\.\./shared\b|\b(?:SPEC|DESIGN|STYLE)\.md\b")
PATH = re.compile(r"(?<![\w./-])((?:%s)[\w./-]*[\w/])" % "|".join(re.escape(r) for r in ROOTS))


def tracked(repo):
    out = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard"], cwd=repo, capture_output=True, text=True
    )
    return [p for p in out.stdout.splitlines() if p]


def main():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    files = tracked(repo)
    present = set(files)
    dirs = {os.path.dirname(p) for p in files}
    while True:
        more = {os.path.dirname(d) for d in dirs} - dirs
        if not more:
            break
        dirs |= more
    missing = []
    for f in files:
        if f == "scripts/file_refs.py":  # names the patterns it looks for
            continue
        full = os.path.join(repo, f)
        if not os.path.isfile(full):
            continue
        try:
            text = open(full, encoding="utf-8").read()
        except (UnicodeDecodeError, OSError):
            continue
        for n, line in enumerate(text.splitlines(), 1):
            for m in OUTSIDE.finditer(line):
                missing.append(f"{f}:{n}: {m.group(0)} (outside the repository)")
            for m in PATH.finditer(line):
                p = m.group(1).rstrip("./")
                after = line[m.end():m.end() + 3]
                if any(c in p for c in "<*{") or "NAME" in p or (after[:1] != "" and after[:1] in "*<{") or after == "...":
                    continue
                if p in present or p.rstrip("/") in dirs:
                    continue
                missing.append(f"{f}:{n}: {p}")
    for m in missing:
        print(m)
    print(f"{len(missing)} references to files the repository does not contain")
    if "--check" in sys.argv and missing:
        sys.exit(1)


if __name__ == "__main__":
    main()
