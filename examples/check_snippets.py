"""Checks that every code block of a guide marked `<!-- snippet: FILE REGION -->` is, character for
character, the region `[REGION]` ... `[end]` of examples/FILE (its common indentation removed).
Usage: check_snippets.py GUIDE.md EXAMPLES_DIR"""
import re
import sys
import textwrap


def region(path, name):
    lines = open(path, encoding="utf-8").read().splitlines()
    start = next((i for i, l in enumerate(lines) if l.strip().endswith("[" + name + "]")), None)
    if start is None:
        raise SystemExit(f"{path}: no region [{name}]")
    end = next(i for i in range(start + 1, len(lines)) if lines[i].strip().endswith("[end]"))
    return textwrap.dedent("\n".join(lines[start + 1:end])).strip("\n")


def main(guide, examples):
    text = open(guide, encoding="utf-8").read()
    blocks = re.findall(r"<!-- snippet: (\S+) (.+?) -->\n```\w*\n(.*?)```", text, re.S)
    if not blocks:
        raise SystemExit(f"{guide}: no snippets")
    bad = 0
    for file, name, code in blocks:
        want = region(f"{examples}/{file}", name)
        if code.strip("\n") != want:
            bad += 1
            print(f"{guide}: the snippet {file} [{name}] differs from the example:\n{want}\n---\n{code}")
    print(f"{len(blocks)} snippets, {bad} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
