#!/usr/bin/env python3
"""Pairs two runs of the same campaign flight by flight: the optimised plans' J, B - A, with its
standard error, per plant model and per controller, over the flights both completed; and how many
flights each run did not complete.  How a change to the model or the optimiser is judged
(docs/optimizer.md: "the robustness suite's pairing decides").
  scripts/pair_flights.py A_DIR B_DIR [--spacing optimized]
A_DIR and B_DIR are `tetherplan bench --suite robustness --out DIR` (or `--campaign
robustness-dynamic`) outputs of the two builds; the flights are matched by path, controller,
plant and trial, which the same campaign and seed give both."""
import argparse
import collections
import csv
import math
import sys
from pathlib import Path


def load(directory, spacing):
    rows = {}
    with open(Path(directory) / "flights.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["spacing"] != spacing:
                continue
            rows[(row["path"], row["controller"], row["plant"], row["plant_model"], row["trial"])] = row
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--spacing", default="optimized")
    args = parser.parse_args()
    campaigns = [Path(d) / "campaign.json" for d in (args.a, args.b)]
    if all(c.exists() for c in campaigns) and campaigns[0].read_text() != campaigns[1].read_text():
        sys.exit(f"error: {campaigns[0]} and {campaigns[1]} differ: not two runs of the same campaign")
    a, b = load(args.a, args.spacing), load(args.b, args.spacing)
    common = sorted(set(a) & set(b))
    if not common:
        sys.exit(f"error: {args.a} and {args.b} have no {args.spacing} flight in common (the same campaign and seed?)")
    groups = collections.defaultdict(list)
    not_completed = [0, 0]
    for key in common:
        x, y = a[key], b[key]
        not_completed[0] += x["status"] != "completed"
        not_completed[1] += y["status"] != "completed"
        if x["status"] == "completed" and y["status"] == "completed":
            d = float(y["objective"]) - float(x["objective"])
            groups[(key[3], "all")].append(d)
            groups[(key[3], key[1])].append(d)
    print(f"{len(common)} flights in common; not completed: A {not_completed[0]}, B {not_completed[1]}")
    for (plant_model, controller), v in sorted(groups.items()):
        n = len(v)
        mean = sum(v) / n
        se = math.sqrt(sum((t - mean) ** 2 for t in v) / (n - 1) / n) if n > 1 else float("nan")
        print(f"{plant_model:9s} {controller:9s} n {n:6d}  J B - A {mean:+.5f} +- {se:.5f} (standard error)")


if __name__ == "__main__":
    main()
