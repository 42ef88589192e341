#!/usr/bin/python3
"""Fail when a source file or a function grows too long: the project's rule is no source file over
about 500 lines and no function over about 80, apart from data tables, so that each reads at once.

Usage: tools/check_lengths.py [ROOT]          (default: the repository this script is in)
       tools/check_lengths.py --list FILE...  (every definition found in FILE: line, length, name)

Walks ROOT/engine/, ROOT/kernels/ and ROOT/apps/ (.cpp and .hpp) and reports
  - every file longer than MAX_FILE_LINES lines, and
  - every definition longer than MAX_FUNCTION_LINES lines: a function defined at namespace level
    or a member function defined in a class (lambdas and local classes inside a function count
    towards that function), and a variable at namespace or class level with a braced initialiser
    (a data table), from the first line of its declaration to its closing brace.
Definitions are found by brace matching on the text with comments, string and character literals
and preprocessor lines blanked out. A class, namespace or enum body is not itself a definition that
is measured; the member functions defined in a class are.

Data tables that are long because they list data (one row per key, per case) are allowed by name in
ALLOWED below, each with its reason. Prints every offender as file:line: name (N lines) and exits 1
if there is one.
"""
import os
import re
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 80

# (file relative to the root, name of the definition): why it may be long. Tables only.
ALLOWED = {
    ("engine/case/schema.cpp", "kSchema"):
        "the case-file key table: one row per key (type, unit, default, range, help)",
    ("engine/core/fields.hpp", "kRealFieldInfo"):
        "the particle-field table: one row per real field (name, unit, role)",
    ("engine/core/fields.hpp", "kIntFieldInfo"):
        "the particle-field table: one row per integer field (name, unit, role)",
    ("engine/case/schema.cpp", "kProbeKeyUses"):
        "which probe kinds read each probe key: one row per key",
}

TOPS = ("engine", "kernels", "apps")


def blank(text):
    """The text with comments, string/character literals and preprocessor lines replaced by spaces
    (newlines kept, so positions and line numbers stay), quotes kept."""
    out = list(text)
    n = len(text)
    i = 0
    line_start = True  # only whitespace since the last newline

    def wipe(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if c == "\n":
            line_start = True
            i += 1
            continue
        if line_start and c == "#":
            j = i
            while j < n:  # to the end of the line, following backslash continuations
                e = text.find("\n", j)
                if e < 0:
                    e = n
                if text[j:e].rstrip().endswith("\\"):
                    j = e + 1
                    continue
                j = e
                break
            wipe(i, j)
            i = j
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            e = text.find("\n", i)
            e = n if e < 0 else e
            wipe(i, e)
            i = e
        elif text.startswith("/*", i):
            e = text.find("*/", i + 2)
            e = n if e < 0 else e + 2
            wipe(i, e)
            i = e
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum()
                                                                        or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                i += 1
                continue
            close = ")" + m.group(1) + '"'
            e = text.find(close, i + m.end())
            e = n if e < 0 else e + len(close)
            wipe(i + 2, e - 1)
            i = e
        elif c == '"' or c == "'":
            if c == "'":  # a digit separator (1'000) is not a character literal
                j = i - 1
                while j >= 0 and (text[j].isalnum() or text[j] in "_."):
                    j -= 1
                if j + 1 < i and text[j + 1].isdigit():
                    i += 1
                    continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            wipe(i + 1, min(j, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


def depth0(s, opening="(", closing=")"):
    """The characters of s outside any (...) (replaced by spaces inside)."""
    out, d = [], 0
    for ch in s:
        if ch == opening:
            d += 1
            out.append(" ")
        elif ch == closing:
            d = max(d - 1, 0)
            out.append(" ")
        else:
            out.append(ch if d == 0 else " ")
    return "".join(out)


def strip_template(h):
    """h without a leading `template <...>` (angle brackets matched)."""
    m = re.match(r"\s*template\s*<", h)
    if not m:
        return h
    d, k = 1, m.end()
    while k < len(h) and d:
        d += {"<": 1, ">": -1}.get(h[k], 0)
        k += 1
    return strip_template(h[k:])


ACCESS = re.compile(r"^\s*(?:(?:public|private|protected)\s*:(?!:)\s*)+")
NAME_BEFORE_PAREN = re.compile(
    r"((?:[A-Za-z_~]\w*\s*(?:<[^(){};]*>)?\s*::\s*)*"
    r"(?:operator\s*(?:\(\s*\)|\[\s*\]|[^\s(\w]+|\s\w[\w\s:<>*&]*)|~?[A-Za-z_]\w*))\s*(?:<[^(){};]*>)?\s*\(")


def classify(header, before):
    """The kind of the brace that follows `header` at namespace or class level: ("namespace"|"class"|
    "other"|"function"|"data"|"nested", name). `before` is the last non-space character before it."""
    h = ACCESS.sub("", header)
    if re.match(r"\s*(?:inline\s+)?namespace\b", h) or re.match(r'\s*extern\s*"\s*"\s*$', h):
        return "namespace", ""
    body = strip_template(h)
    body = re.sub(r"\[\[.*?\]\]|__attribute__\s*\(\(.*?\)\)|alignas\s*\([^)]*\)", " ", body)
    flat = " ".join(body.split())
    # A brace inside a parenthesis still open (a braced argument, a default argument) belongs to
    # the declaration.
    if flat.count("(") > flat.count(")"):
        return "nested", ""
    if re.match(r"(?:(?:typedef|static|inline|constexpr|const|alignas\s*\([^)]*\))\s+)*"
                r"(?:class|struct|union)\b", flat) and "=" not in depth0(flat):
        return "class", ""
    if re.match(r"(?:enum)\b", flat):
        return "other", ""
    top = depth0(re.sub(r"operator\s*[^\s(\w]*", "operator", flat))
    if "=" in top:
        name = re.search(r"([A-Za-z_]\w*)\s*(?:\[[^\]]*\]\s*)*=", top)
        name = name.group(1) if name else "?"
        after = flat[flat.index("=", top.index("=")) + 1:].lstrip() if "=" in flat else ""
        return ("function" if after.startswith("[") else "data"), name
    if "(" in flat:
        m = NAME_BEFORE_PAREN.search(flat)
        name = re.sub(r"\s+", "", m.group(1)) if m else "?"
        # A constructor's member-initialiser list: `A::A(int v) : a_(v), b_{v} {`; the braces of
        # b_{v} are part of the declaration, the body's brace follows a ) or a }.
        k, d = flat.index("("), 0
        for k in range(flat.index("("), len(flat)):
            d += {"(": 1, ")": -1}.get(flat[k], 0)
            if d == 0:
                break
        rest = flat[k + 1:]
        if re.match(r"\s*(?:noexcept\s*(?:\([^)]*\))?\s*)?:(?!:)", rest) and before not in ")}":
            return "nested", ""
        return "function", name
    m = re.search(r"([A-Za-z_]\w*)\s*$", flat)
    if m and m.group(1) not in ("else", "do", "try"):
        return "data", m.group(1)
    return "other", ""


def definitions(text):
    """(kind, name, first line, last line) of each function and braced data definition."""
    s = blank(text)
    found = []
    stack = []  # kinds of the open braces
    hstart = 0  # start of the declaration being read at namespace/class level
    nested = 0  # open braces inside that declaration (member initialisers, braced arguments)
    open_def = None  # (kind, name, first line) of the definition whose body is open
    line_of = [0] * (len(s) + 1)
    ln = 1
    for k, ch in enumerate(s):
        line_of[k] = ln
        if ch == "\n":
            ln += 1
    line_of[len(s)] = ln

    def at_scope():
        return all(k in ("namespace", "class") for k in stack)

    for i, ch in enumerate(s):
        if ch not in "{};":
            continue
        if at_scope() and nested == 0:
            if ch == ";":
                hstart = i + 1
            elif ch == "}":
                if stack:
                    stack.pop()
                hstart = i + 1
            else:
                header = s[hstart:i]
                before = header.rstrip()[-1:] or ";"
                kind, name = classify(header, before)
                if kind == "nested":
                    nested = 1
                    continue
                stack.append(kind)
                if kind in ("function", "data"):
                    h = ACCESS.sub("", header)
                    first = hstart + (len(header) - len(h)) + (len(h) - len(h.lstrip()))
                    open_def = (kind, name, line_of[first])
                else:
                    hstart = i + 1
            continue
        if nested:
            nested += {"{": 1, "}": -1}.get(ch, 0)
            continue
        if ch == "{":
            stack.append("other")
        elif ch == "}":
            stack.pop()
            if at_scope():
                if open_def:
                    found.append((open_def[0], open_def[1], open_def[2], line_of[i]))
                    open_def = None
                hstart = i + 1
    return found


def source_files(root):
    for top in TOPS:
        for dirpath, dirs, files in os.walk(os.path.join(root, top)):
            dirs.sort()
            for name in sorted(files):
                if name.endswith((".cpp", ".hpp")):
                    full = os.path.join(dirpath, name)
                    yield full, os.path.relpath(full, root).replace(os.sep, "/")


def main():
    if sys.argv[1:2] == ["--list"]:
        for path in sys.argv[2:]:
            with open(path, encoding="utf-8") as f:
                for kind, name, first, last in definitions(f.read()):
                    print(f"{path}:{first}: {kind} {name} ({last - first + 1} lines)")
        return
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    bad = []
    for full, rel in source_files(root):
        with open(full, encoding="utf-8") as f:
            text = f.read()
        lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
        if lines > MAX_FILE_LINES:
            bad.append(f"{rel}:1: the file ({lines} lines, at most {MAX_FILE_LINES})")
        for kind, name, first, last in definitions(text):
            n = last - first + 1
            if n > MAX_FUNCTION_LINES and (rel, name) not in ALLOWED:
                bad.append(f"{rel}:{first}: {name} ({n} lines, at most {MAX_FUNCTION_LINES})")
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print(f"lengths: every file at most {MAX_FILE_LINES} lines, every function at most "
          f"{MAX_FUNCTION_LINES}")


if __name__ == "__main__":
    main()
