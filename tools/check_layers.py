#!/usr/bin/python3
"""Fail when an #include crosses a layer the wrong way (ARCHITECTURE.md, "Layers").

Usage: tools/check_layers.py [ROOT]   (default: the repository this script is in)

The layers, lowest first; each may include only itself and the layers below it:
  engine/core/      (header-only)    -> engine/core/
  kernels/          (wcmps_kernels)  -> kernels/, engine/core/
  engine/ (the rest: the simulation, engine/io/; wcmps_engine)
                                     -> engine/, kernels/, engine/core/
  engine/analysis/  (wcmps_analysis) -> engine/analysis/, engine/, kernels/, engine/core/
  engine/driver/    (wcmps_driver)   -> engine/driver/, engine/analysis/, engine/, kernels/,
                                        engine/core/
  apps/             (the programs)   -> everything above
Only project headers ("engine/...", "kernels/...", "apps/...") are checked; system and
third-party headers are anyone's. Prints every offending line as file:line: include, and exits 1
if there is one.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:engine|kernels|apps)/[^"]+)"')


LAYERS = ("core", "kernels", "engine", "analysis", "driver", "apps")  # lowest first


def layer(path):
    """The layer of a file or include target by its path relative to the root."""
    for prefix, name in (("engine/core/", "core"), ("engine/analysis/", "analysis"),
                         ("engine/driver/", "driver"), ("engine/", "engine"),
                         ("kernels/", "kernels"), ("apps/", "apps")):
        if path.startswith(prefix):
            return name
    return None


# Each layer may include itself and every layer below it.
ALLOWED = {name: set(LAYERS[:k + 1]) for k, name in enumerate(LAYERS)}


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
