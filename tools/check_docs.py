#!/usr/bin/python3
"""Fail on a citation or a link that points nowhere.

Usage: tools/check_docs.py [ROOT]

1. Every `method.md §N` or `method.md §N.M` in the sources, tools, tests, cases and documents
   names a section of docs/method.md (a heading "## N." or "### N.M").
2. Every relative Markdown link `[text](path)` in a tracked .md file (docs/notebook/ included)
   points at a file or folder that exists.
Prints each problem as file:line: what, and exits 1 if there is one.
"""
import os
import re
import sys

CITE = re.compile(r"method\.md §(\d+(?:\.\d+)?)")
LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")
SKIP_DIRS = {".git", "build", "out", "corpus", "data", "docs_bad", "layers_bad"}  # fixtures


def sections(method):
    have = set()
    with open(method, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^#{2,3} (\d+(?:\.\d+)?)[. ]", line)
            if m:
                have.add(m.group(1).rstrip("."))
    return have


def files(root):
    for top in ("engine", "kernels", "apps", "bench", "tests", "tools", "cases", "docs", "."):
        base = os.path.join(root, top)
        for dirpath, dirs, names in os.walk(base):
            dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
            if top == ".":
                dirs[:] = []  # the top level only
            for n in names:
                if n.endswith((".cpp", ".hpp", ".py", ".sh", ".toml", ".md", ".txt", ".in")):
                    yield os.path.join(dirpath, n)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    have = sections(os.path.join(root, "docs", "method.md"))
    bad = []
    seen = set()
    for path in files(root):
        if path in seen:
            continue
        seen.add(path)
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                for m in CITE.finditer(line):
                    if m.group(1) not in have:
                        bad.append(f"{rel}:{n}: method.md §{m.group(1)} is not a section of "
                                   "docs/method.md")
                if path.endswith(".md"):
                    for m in LINK.finditer(line):
                        target = m.group(1)
                        if re.match(r"^[a-z]+:", target):
                            continue
                        if not os.path.exists(os.path.join(os.path.dirname(path), target)):
                            bad.append(f"{rel}:{n}: link to {target}, which does not exist")
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print(f"docs: every method.md citation and every relative link resolves ({len(seen)} files)")


if __name__ == "__main__":
    main()
