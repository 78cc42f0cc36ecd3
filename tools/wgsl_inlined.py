#!/usr/bin/env python3
"""How large the megakernel is once every call is inlined, as a driver inlines it.

Counts the statements (semicolons) of each WGSL function in shaders/, follows the calls from
the entry point `render`, and prints the inlined total and the functions that weigh most
(copies x own statements). Every call site makes a copy: a function called from two places
is compiled twice. The count takes every override as true (the kernel with every feature);
a scene's variant compiles less, but its dead arms are still inlined before they are folded.

    python3 tools/wgsl_inlined.py [FUNCTION ...]   # also: inlined size and copies of each
"""
import collections
import pathlib
import re
import signal
import sys

SHADERS = pathlib.Path(__file__).resolve().parent.parent / "shaders"


def functions(source):
    """Each function's body, by name."""
    bodies = {}
    for m in re.finditer(r"\bfn\s+(\w+)\s*\(", source):
        start = source.index("{", m.end())
        depth = 0
        for end in range(start, len(source)):
            depth += {"{": 1, "}": -1}.get(source[end], 0)
            if depth == 0:
                break
        bodies[m.group(1)] = source[start : end + 1]
    return bodies


def main(names):
    source = "\n".join(p.read_text() for p in sorted(SHADERS.glob("*.wgsl")))
    bodies = functions(re.sub(r"//[^\n]*", "", source))
    own = {n: b.count(";") for n, b in bodies.items()}
    calls = {
        n: collections.Counter(c for c in re.findall(r"\b(\w+)\s*\(", b) if c in bodies and c != n)
        for n, b in bodies.items()
    }
    sizes = {}

    def size(n):
        if n not in sizes:
            sizes[n] = own[n] + sum(k * size(c) for c, k in calls[n].items())
        return sizes[n]

    copies = collections.Counter()

    def visit(n, times):
        copies[n] += times
        for c, k in calls[n].items():
            visit(c, times * k)

    visit("render", 1)
    total = size("render")
    print(f"inlined statements of `render`: {total}")
    for weight, n in sorted(((copies[n] * own[n], n) for n in copies), reverse=True)[:25]:
        print(f"{weight:6d} {100 * weight / total:5.1f}%  {n:28s} {copies[n]:3d} copies of {own[n]}")
    for n in names:
        print(f"{n}: {size(n)} inlined statements, {copies[n]} copies, {size(n) * copies[n]} in all")


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet under `| head`
    main(sys.argv[1:])
