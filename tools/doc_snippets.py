#!/usr/bin/env python3
"""Turns the ```cpp blocks of one Markdown file into one C++ program that compiles and runs every block.

    doc_snippets.py DOC.md OUT.cpp [--without-sundials]

Rules (the test `docs.<file>` of tests/doc_snippets builds and runs the program):

- A block whose info string starts with `cpp` or `c++` is C++; every other block (```cmake, ```json, ```python,
  ```text, an untagged block, an indented one) is skipped.
- Its `#include` lines go to the top of the program; <rpr/rpr.hpp>, <cmath>, <cstdio>, <iostream> and <vector> are
  always there (a block that uses rpr::Simulator includes <rpr/simulation.hpp> itself).
- A block with an `int main(` is a whole program: its main is renamed and called, and must return 0. Any other
  block is the body of a function of its own: it must compile and run by itself (define what it uses).
- Every block runs in the order of the file; what it prints goes to the test's output; an exception or a non-zero
  return fails the test, naming the block's file and line.
- `cpp excerpt=PATH` marks a quotation of PATH (relative to the repository): it is not compiled, but its text
  (whitespace aside) must occur in PATH, else the program fails to compile, naming the block.
- With --without-sundials the blocks that include rpr/simulation.hpp are skipped (rpr built without SUNDIALS).

Compile errors point at the Markdown lines (#line directives). The number of compiled blocks is printed on the
first line of stdout, then the files the program depends on besides DOC.md, one per line. OUT.cpp is rewritten only
when its content changes.
"""

import argparse
import os
import re
import sys

ALWAYS_INCLUDED = ["<cmath>", "<cstdio>", "<iostream>", "<vector>", "<rpr/rpr.hpp>"]
FENCE = re.compile(r"^( {0,3})(`{3,})(.*)$")
INCLUDE = re.compile(r"^\s*#\s*include\s*([<\"][^>\"]+[>\"])")
MAIN = re.compile(r"\bint\s+main\s*\(")


def blocks(lines):
    """(first line number of the body, info string, body lines) of every fenced block."""
    k = 0
    while k < len(lines):
        m = FENCE.match(lines[k])
        if not m:
            k += 1
            continue
        indent, fence, info = len(m.group(1)), m.group(2), m.group(3).strip()
        body, start = [], k + 2  # 1-based number of the first body line
        k += 1
        while k < len(lines):
            close = FENCE.match(lines[k])
            if close and close.group(2).startswith(fence) and not close.group(3).strip():
                break
            body.append(lines[k][indent:] if lines[k][:indent].strip() == "" else lines[k])
            k += 1
        k += 1
        yield start, info, body


def normalised(text):
    return " ".join(text.split())


def c_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("doc")
    parser.add_argument("out")
    parser.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    parser.add_argument("--without-sundials", action="store_true")
    args = parser.parse_args()

    doc = os.path.abspath(args.doc)
    root = os.path.abspath(args.root)
    name = os.path.relpath(doc, root)
    with open(doc, encoding="utf-8") as f:
        lines = f.read().splitlines()

    includes = list(ALWAYS_INCLUDED)
    functions, calls, errors, depends = [], [], [], []
    for start, info, body in blocks(lines):
        words = info.split()
        if not words or words[0].lower() not in ("cpp", "c++"):
            continue
        where = f"{name}:{start}"
        options = dict(w.split("=", 1) for w in words[1:] if "=" in w)
        if "excerpt" in options:
            path = os.path.join(root, options["excerpt"])
            depends.append(path)
            try:
                with open(path, encoding="utf-8") as f:
                    found = normalised("\n".join(body)) in normalised(f.read())
            except OSError:
                found = False
            if found:
                calls.append(f'  std::printf("== %s: the excerpt is in %s\\n", {c_string(where)}, '
                             f'{c_string(options["excerpt"])});')
            else:
                errors.append(f'#line {start} {c_string(doc)}\n'
                              f'#error "this excerpt is not (or no longer) in {options["excerpt"]}"')
            continue
        text = "\n".join(body)
        if args.without_sundials and "rpr/simulation.hpp" in text:
            calls.append(f'  std::printf("== %s: skipped (rpr built without SUNDIALS)\\n", {c_string(where)});')
            continue
        k = len(calls)
        code = []
        for line in body:
            m = INCLUDE.match(line)
            if m:
                if m.group(1) not in includes:
                    includes.append(m.group(1))
                code.append("")  # keeps the line numbers
            else:
                code.append(line)
        if any(MAIN.search(line) for line in code):
            code = [MAIN.sub(f"int snippet_main_{k}(", line) for line in code]
            functions.append(f"#line {start} {c_string(doc)}\n" + "\n".join(code) + "\n")
            calls.append(f"  failures += run({c_string(where)}, [] {{ return snippet_main_{k}(); }});")
        else:
            functions.append(f"void snippet_{k}() {{\n#line {start} {c_string(doc)}\n" + "\n".join(code) + "\n}\n")
            calls.append(f"  failures += run({c_string(where)}, [] {{ snippet_{k}(); return 0; }});")

    compiled = sum(1 for c in calls if "skipped" not in c)
    out = [f"// Generated by tools/doc_snippets.py from {name}: every ```cpp block, compiled and run. Do not edit."]
    out += [f"#include {i}" for i in includes]
    out += ["#include <exception>", "", "namespace {", ""]
    out += errors
    out += functions
    out += [
        "/// Runs one block; 1 if it threw or returned non-zero.",
        "template <typename F> int run(const char* where, F&& f) {",
        '  std::printf("== %s\\n", where);',
        "  std::fflush(stdout);",
        "  try {",
        "    const int status = f();",
        "    std::cout.flush();",
        '    if (status != 0) std::fprintf(stderr, "%s: returned %d\\n", where, status);',
        "    return status != 0 ? 1 : 0;",
        "  } catch (const std::exception& e) {",
        '    std::fprintf(stderr, "%s: threw: %s\\n", where, e.what());',
        "  } catch (...) {",
        '    std::fprintf(stderr, "%s: threw an exception not derived from std::exception\\n", where);',
        "  }",
        "  return 1;",
        "}",
        "",
        "}  // namespace",
        "",
        "int main() {",
        "  int failures = 0;",
    ]
    out += calls
    out += ["  return failures == 0 ? 0 : 1;", "}", ""]
    content = "\n".join(out)

    try:
        with open(args.out, encoding="utf-8") as f:
            unchanged = f.read() == content
    except OSError:
        unchanged = False
    if not unchanged:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(content)
    print(compiled + len(errors))
    for d in depends:
        print(d)
    return 0


if __name__ == "__main__":
    sys.exit(main())
