#!/usr/bin/python3
"""Compare two run folders dataset by dataset, provenance aside.

    scripts/compare-runs.py runs/paper /tmp/before/paper

Every .h5 file below the first folder is matched by relative path in the second. Datasets must have
the same shape, dtype and bytes (NaN equal to NaN); the attributes of every dataset and group must be
equal. Left out, because they differ between two identical runs by construction:
  - the root attributes (the provenance: tool commit, creation time, input paths and hashes);
  - wall-clock timings: `seconds` (training time) and `*_step_us_median` (detect's latency);
  - `source` attributes that hold a path inside the run folder.
Exits 0 when everything matches, 1 otherwise, listing each difference. Run it with Debian's python3,
which has h5py and numpy (scripts/install-deps.sh installs them).
"""
import pathlib
import sys

import h5py
import numpy as np


def objects(group, prefix=""):
    """Every dataset and group below `group` (not the root itself), by path."""
    for name, item in group.items():
        path = f"{prefix}/{name}"
        yield path, item
        if isinstance(item, h5py.Group):
            yield from objects(item, path)


def timing_or_path(key, value, run_folders):
    if key == "seconds" or key.endswith("_step_us_median"):
        return True
    if key == "source":
        text = value.decode() if isinstance(value, bytes) else str(value)
        return any(str(folder) in text for folder in run_folders)
    return False


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True)
    return np.array_equal(a, b)


def compare_file(left_path, right_path, run_folders):
    problems = []
    with h5py.File(left_path, "r") as left, h5py.File(right_path, "r") as right:
        left_objects = dict(objects(left))
        right_objects = dict(objects(right))
        for path in sorted(set(left_objects) ^ set(right_objects)):
            problems.append(f"{path}: only in {'first' if path in left_objects else 'second'}")
        for path in sorted(set(left_objects) & set(right_objects)):
            a, b = left_objects[path], right_objects[path]
            if isinstance(a, h5py.Dataset) != isinstance(b, h5py.Dataset):
                problems.append(f"{path}: a dataset in one file, a group in the other")
                continue
            if isinstance(a, h5py.Dataset) and not same_value(a[()], b[()]):
                problems.append(f"{path}: values differ (shape {a.shape} {a.dtype} vs {b.shape} {b.dtype})")
            for key in sorted(set(a.attrs) | set(b.attrs)):
                if key in a.attrs and key in b.attrs and timing_or_path(key, a.attrs[key], run_folders):
                    continue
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
        problems = compare_file(first / relative, other, (first.resolve(), second.resolve()))
        print(f"{relative}: {'identical' if not problems else f'{len(problems)} difference(s)'}")
        for problem in problems[:20]:
            print(f"  {problem}")
        failed = failed or bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
