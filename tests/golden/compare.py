#!/usr/bin/env python3
"""Compares a run's JSON with its stored copy: every number stored must come out bit for bit
(a refactor or a speed-up changes no number; docs/reliability.md). Values added since the copy was
stored are allowed; values missing or different are listed, and the exit status is 1. A list of
named entries (a sweep's summaries) is a table of rows by name: a new metric adds rows, and the
stored rows must all be there, in their stored order, each the same.

Usage: compare.py STORED.json NEW.json"""
import json
import math
import sys


def named_rows(value):
    return isinstance(value, list) and len(value) > 0 and all(
        isinstance(row, dict) and isinstance(row.get("name"), str) for row in value)


def walk_rows(stored, new, path, problems):
    where = {row["name"]: k for k, row in enumerate(new)}
    last = -1
    for row in stored:
        name = row["name"]
        if name not in where:
            problems.append(f"{path}[{name}]: missing")
            continue
        if where[name] < last:
            problems.append(f"{path}[{name}]: out of its stored order")
        last = where[name]
        walk(row, new[where[name]], f"{path}[{name}]", problems)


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
    elif named_rows(stored) and named_rows(new):
        walk_rows(stored, new, path, problems)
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
