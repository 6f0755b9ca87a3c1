#!/usr/bin/env python3
"""Lists the functions longer than a limit (default 80 lines) in C++ sources: a function is a
top-level (or namespace-level) brace block whose opening line looks like a definition.  Rough but
deterministic; used by issue 20's "no function over 80 lines in planner/, campaign/ and cli/".
  scripts/long_functions.py [--limit N] DIR...   (exit 1 if any is found)"""
import re
import sys
from pathlib import Path


def functions(path):
    lines = Path(path).read_text().splitlines()
    depth = 0
    start = None
    name = None
    in_block_comment = False
    namespace_depths = set()
    for i, raw in enumerate(lines):
        line = re.sub(r'"(\\.|[^"\\])*"', '""', raw)
        line = re.sub(r"'(\\.|[^'\\])'", "''", line)
        line = line.split("//")[0]
        if in_block_comment:
            if "*/" in line:
                in_block_comment = False
                line = line.split("*/", 1)[1]
            else:
                continue
        for ch_index, ch in enumerate(line):
            if ch == "{":
                if depth == len(namespace_depths) and start is None:
                    head = line[:ch_index]
                    if re.match(r"\s*(namespace\b|extern\b)", head) or re.match(r"^namespace\b", raw.strip()):
                        namespace_depths.add(depth)
                    elif re.search(r"\)\s*(const)?\s*(override|noexcept|final)?\s*(->\s*[\w:<>]+\s*)?$", head) or (
                            head.strip() == "" and i > 0 and re.search(r"\)\s*(const)?\s*$", lines[i - 1].split("//")[0])):
                        start = i
                        m = re.search(r"([\w:~]+)\s*\(", head if head.strip() else lines[i - 1])
                        name = m.group(1) if m else "?"
                depth += 1
            elif ch == "}":
                depth -= 1
                if depth in namespace_depths:
                    namespace_depths.discard(depth)
                elif start is not None and depth == len(namespace_depths):
                    yield name, start + 1, i - start + 1
                    start = None


def main(argv):
    limit = 80
    if len(argv) > 1 and argv[0] == "--limit":
        limit = int(argv[1])
        argv = argv[2:]
    found = []
    for d in argv:
        for p in sorted(Path(d).rglob("*.cpp")) + sorted(Path(d).rglob("*.hpp")):
            for name, line, length in functions(p):
                if length > limit:
                    found.append((length, f"{p}:{line}: {name} is {length} lines (limit {limit})"))
    for _, text in sorted(found, reverse=True):
        print(text)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
