#!/usr/bin/env python3
"""Compare two run folders dataset by dataset, provenance aside.

    scripts/compare-runs.py runs/paper /tmp/before/paper

Every .h5 file below the first folder is matched by relative path in the second. Datasets must have
the same shape, dtype and bytes (NaN equal to NaN); dataset attributes must be equal. Root attributes
(the provenance: tool commit, creation time, input hashes) are left out, since a refactor changes
them by construction. Exits 0 when everything matches, 1 otherwise, listing each difference.
"""
import pathlib
import sys

import h5py
import numpy as np


def datasets(group, prefix=""):
    for name, item in group.items():
        path = f"{prefix}/{name}"
        if isinstance(item, h5py.Dataset):
            yield path, item
        else:
            yield from datasets(item, path)


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True)
    return np.array_equal(a, b)


def compare_file(left_path, right_path):
    problems = []
    with h5py.File(left_path, "r") as left, h5py.File(right_path, "r") as right:
        left_sets = dict(datasets(left))
        right_sets = dict(datasets(right))
        for path in sorted(set(left_sets) ^ set(right_sets)):
            problems.append(f"{path}: only in {'first' if path in left_sets else 'second'}")
        for path in sorted(set(left_sets) & set(right_sets)):
            a, b = left_sets[path], right_sets[path]
            if not same_value(a[()], b[()]):
                problems.append(f"{path}: values differ (shape {a.shape} {a.dtype} vs {b.shape} {b.dtype})")
            for key in sorted(set(a.attrs) | set(b.attrs)):
                if key not in a.attrs or key not in b.attrs or not same_value(a.attrs[key], b.attrs[key]):
                    problems.append(f"{path}@{key}: attribute differs")
    return problems


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    first, second = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    files = sorted(p.relative_to(first) for p in first.rglob("*.h5"))
    if not files:
        print(f"{first}: no .h5 files", file=sys.stderr)
        return 2
    failed = False
    for relative in files:
        other = second / relative
        if not other.exists():
            print(f"{relative}: missing in {second}")
            failed = True
            continue
        problems = compare_file(first / relative, other)
        print(f"{relative}: {'identical' if not problems else f'{len(problems)} difference(s)'}")
        for problem in problems[:20]:
            print(f"  {problem}")
        failed = failed or bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
