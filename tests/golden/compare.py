#!/usr/bin/env python3
"""Compares a run's JSON with its stored copy: every number stored must come out bit for bit
(a refactor or a speed-up changes no number; docs/reliability.md). Values added since the copy was
stored are allowed; values missing or different are listed, and the exit status is 1.

Usage: compare.py STORED.json NEW.json"""
import json
import math
import sys


def walk(stored, new, path, problems):
    if isinstance(stored, dict):
        if not isinstance(new, dict):
            problems.append(f"{path}: stored a map, got {type(new).__name__}")
            return
        for key, value in stored.items():
            if key not in new:
                problems.append(f"{path}/{key}: missing")
            else:
                walk(value, new[key], f"{path}/{key}", problems)
    elif isinstance(stored, list):
        if not isinstance(new, list) or len(new) != len(stored):
            problems.append(f"{path}: stored a list of {len(stored)}, got {new!r:.80}")
            return
        for i, (a, b) in enumerate(zip(stored, new)):
            walk(a, b, f"{path}[{i}]", problems)
    elif isinstance(stored, float) or isinstance(new, float):
        same = (stored == new) or (
            isinstance(stored, float) and isinstance(new, float) and math.isnan(stored) and math.isnan(new))
        if not same:
            problems.append(f"{path}: stored {stored!r}, got {new!r}")
    elif stored != new:
        problems.append(f"{path}: stored {stored!r}, got {new!r}")


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        stored = json.load(f)
    with open(sys.argv[2]) as f:
        new = json.load(f)
    problems = []
    walk(stored, new, "", problems)
    for p in problems:
        print(f"{sys.argv[2]}: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
