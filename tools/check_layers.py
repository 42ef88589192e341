#!/usr/bin/python3
"""Fail when an #include crosses a layer the wrong way (ARCHITECTURE.md, "Layers").

Usage: tools/check_layers.py [ROOT]   (default: the repository this script is in)

The layers, each allowed to include only itself and those after it:
  apps/          -> engine/, kernels/, engine/core/
  engine/ (not core/) -> engine/, kernels/, engine/core/
  kernels/       -> kernels/, engine/core/
  engine/core/   -> engine/core/
Only project headers ("engine/...", "kernels/...", "apps/...") are checked; system and
third-party headers are anyone's. Prints every offending line as file:line: include, and exits 1
if there is one.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:engine|kernels|apps)/[^"]+)"')


def layer(path):
    """The layer of a file or include target by its path relative to the root."""
    if path.startswith("engine/core/"):
        return "core"
    for top in ("engine", "kernels", "apps"):
        if path.startswith(top + "/"):
            return top
    return None


ALLOWED = {
    "core": {"core"},
    "kernels": {"kernels", "core"},
    "engine": {"engine", "kernels", "core"},
    "apps": {"apps", "engine", "kernels", "core"},
}


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    bad = []
    for top in ("engine", "kernels", "apps"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                if not name.endswith((".hpp", ".cpp", ".h", ".in")):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root).replace(os.sep, "/")
                own = layer(rel)
                with open(full, encoding="utf-8") as f:
                    for n, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m and layer(m.group(1)) not in ALLOWED[own]:
                            bad.append(f"{rel}:{n}: {m.group(1)} ({own} may not include "
                                       f"{layer(m.group(1))})")
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print("layers: every include points the allowed way")


if __name__ == "__main__":
    main()
