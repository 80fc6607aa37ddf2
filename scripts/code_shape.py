#!/usr/bin/env python3
"""The code's shape, as docs/architecture.md promises it: source files of at most 800 lines,
functions of at most 150 lines (both outside tests), and no import loops between the modules
of a crate. Exceptions are named, with their reason, in docs/architecture.md's table
"Exceptions to the shape rules" (a line `| path | ... |` or `| path::function | ... |`).

  scripts/code_shape.py          report
  scripts/code_shape.py --check  report and exit 1 on a breach that is not an exception
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAX_FILE = 800
MAX_FN = 150


def rust_files():
    for top in ("crates",):
        for dirpath, _, names in os.walk(os.path.join(ROOT, top)):
            if "/target" in dirpath:
                continue
            for n in sorted(names):
                if n.endswith(".rs"):
                    yield os.path.join(dirpath, n)


def is_test_file(rel):
    parts = rel.split("/")
    name = parts[-1]
    return ("tests" in parts[:-1] or name == "tests.rs" or name.endswith("_tests.rs")
            or "benches" in parts[:-1])


def strip_test_modules(lines):
    """Lines outside `#[cfg(test)]` items (a module or a function)."""
    out = []
    i = 0
    while i < len(lines):
        if lines[i].strip().startswith("#[cfg(test)]"):
            # skip the attributed item: to the end of its braces, or a `mod x;` line
            j = i + 1
            depth = 0
            started = False
            while j < len(lines):
                code = strip_strings(lines[j])
                if not started and code.rstrip().endswith(";") and "{" not in code:
                    j += 1
                    break
                depth += code.count("{") - code.count("}")
                if "{" in code:
                    started = True
                j += 1
                if started and depth <= 0:
                    break
            i = j
            continue
        out.append((i + 1, lines[i]))
        i += 1
    return out


STR = re.compile(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])\'')


def strip_strings(line):
    line = STR.sub('""', line)
    k = line.find("//")
    return line if k < 0 else line[:k]


FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)")


def long_functions(numbered):
    found = []
    n = len(numbered)
    i = 0
    while i < n:
        lineno, line = numbered[i]
        m = FN.match(line)
        if not m:
            i += 1
            continue
        name = m.group(6)
        depth = 0
        started = False
        j = i
        while j < n:
            code = strip_strings(numbered[j][1])
            if not started and "{" not in code and code.rstrip().endswith(";"):
                break  # a declaration without a body
            depth += code.count("{") - code.count("}")
            if "{" in code:
                started = True
            if started and depth <= 0:
                break
            j += 1
        length = numbered[min(j, n - 1)][0] - lineno + 1
        if started and length > MAX_FN:
            found.append((name, lineno, length))
        i += 1
    return found


def module_of(crate_src, path):
    rel = os.path.relpath(path, crate_src)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return tuple(rel)


USE = re.compile(r"\b(crate|super)((?:::\w+)+)")


def import_graph(crate_src):
    """Edges between top-level modules of one crate: a file in module A naming crate::B."""
    edges = {}
    for dirpath, _, names in os.walk(crate_src):
        for n in names:
            if not n.endswith(".rs"):
                continue
            path = os.path.join(dirpath, n)
            rel = os.path.relpath(path, os.path.dirname(crate_src))
            if is_test_file(rel):
                continue
            mod = module_of(crate_src, path)
            if not mod:
                continue  # lib.rs / main.rs: the crate root may name every module
            lines = open(path, encoding="utf-8").read().split("\n")
            for _, line in strip_test_modules(lines):
                code = strip_strings(line)
                for m in USE.finditer(code):
                    kind, tail = m.group(1), m.group(2).split("::")[1:]
                    if kind == "crate":
                        target = tail[:1]
                    else:
                        base = list(mod) if n in ("mod.rs",) else list(mod[:-1])
                        ups = 1
                        rest = tail
                        while rest and rest[0] == "super":
                            ups += 1
                            rest = rest[1:]
                        base = list(mod)[: max(0, len(mod) - ups)] if n != "mod.rs" else list(mod)[: max(0, len(mod) - ups)]
                        target = (base + rest[:1])[:1] if base else rest[:1]
                    if not target:
                        continue
                    a, b = mod[0], target[0]
                    if a != b:
                        edges.setdefault(a, set()).add(b)
    return edges


def cycles(edges):
    found = []
    state = {}
    stack = []

    def visit(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(edges.get(v, ())):
            if state.get(w) == 1:
                cyc = stack[stack.index(w):] + [w]
                found.append(cyc)
            elif w not in state:
                visit(w)
        stack.pop()
        state[v] = 2

    for v in sorted(edges):
        if v not in state:
            visit(v)
    return found


def exceptions():
    path = os.path.join(ROOT, "docs", "architecture.md")
    names = set()
    try:
        text = open(path, encoding="utf-8").read()
    except OSError:
        return names
    if "Exceptions to the shape rules" not in text:
        return names
    section = text.split("Exceptions to the shape rules", 1)[1]
    for line in section.split("\n"):
        m = re.match(r"\|\s*`([^`]+)`\s*\|", line)
        if m:
            names.add(m.group(1))
        elif line.startswith("#"):
            break
    return names


def main():
    check = "--check" in sys.argv
    allowed = exceptions()
    breaches = []
    for path in rust_files():
        rel = os.path.relpath(path, ROOT)
        if is_test_file(os.path.relpath(path, os.path.join(ROOT, "crates"))):
            continue
        lines = open(path, encoding="utf-8").read().split("\n")
        numbered = strip_test_modules(lines)
        if len(numbered) > MAX_FILE:
            tag = "" if rel not in allowed else " (named exception)"
            print(f"file {rel}: {len(numbered)} lines outside tests{tag}")
            if rel not in allowed:
                breaches.append(rel)
        for name, lineno, length in long_functions(numbered):
            key = f"{rel}::{name}"
            tag = "" if key not in allowed else " (named exception)"
            print(f"function {key} (line {lineno}): {length} lines{tag}")
            if key not in allowed:
                breaches.append(key)
    for crate in sorted(os.listdir(os.path.join(ROOT, "crates"))):
        src = os.path.join(ROOT, "crates", crate, "src")
        if not os.path.isdir(src):
            continue
        for cyc in cycles(import_graph(src)):
            text = " -> ".join(cyc)
            print(f"import loop in {crate}: {text}")
            breaches.append(text)
    print(f"{len(breaches)} breaches of the shape rules")
    if check and breaches:
        sys.exit(1)


if __name__ == "__main__":
    main()
