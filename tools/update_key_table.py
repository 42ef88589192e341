#!/usr/bin/python3
"""Regenerate the key table of cases/README.md from the schema (engine/case/schema.cpp).

Usage: tools/update_key_table.py [BIN]   (BIN: the dambreak_dry executable, default
                                           build/release/apps/dambreak_dry)

Replaces the lines between the two marker comments of cases/README.md with the output of
`BIN --list-keys=markdown`. The test CaseSchema.CasesReadmeHoldsTheGeneratedKeyTable fails
until this is run after a change of the schema.
"""
import os
import subprocess
import sys

BEGIN = "<!-- key table: generated from engine/case/schema.cpp by tools/update_key_table.py -->"
END = "<!-- end of the generated key table -->"


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build/release/apps/dambreak_dry")
    table = subprocess.run([exe, "--list-keys=markdown"], check=True, capture_output=True,
                           text=True).stdout
    path = os.path.join(root, "cases/README.md")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        sys.exit(f"{path}: expected one '{BEGIN}' line before one '{END}' line")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = head + BEGIN + "\n" + table + END + tail
    if new != text:
        with open(path, "w", encoding="utf-8") as f:
            f.write(new)
        print(f"{path}: key table updated")
    else:
        print(f"{path}: key table already up to date")


if __name__ == "__main__":
    main()
