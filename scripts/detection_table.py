#!/usr/bin/python3
"""Prints the detection tables of a detect.h5 as Markdown.

1. Per scenario and detector, at each detector's own threshold rule: time to detect (s) or "miss".
2. Each detector's threshold, false alarms per hour on the clean test drives and ROC AUC.
3. With /equal_far: each detector at each common false-alarm budget (threshold set on the clean
   test drives), attacks detected and median time to detect; then, per budget, the per-scenario
   table at that budget.
External traces (--trace, [[detect.trace]]) appear as scenarios named as given (default trace:<file>).
Usage: scripts/detection_table.py runs/<experiment>/detect.h5"""
import math
import sys

import h5py


def text(values):
    return [v.decode() if isinstance(v, bytes) else v for v in values]


def time_cell(detected, seconds):
    return f"{seconds:.1f}" if detected else "miss"


def scenario_table(scenarios, detectors, cells):
    print("| scenario | " + " | ".join(detectors) + " |")
    print("|---|" + "---|" * len(detectors))
    for scenario in dict.fromkeys(scenarios):
        print(f"| {scenario} | " + " | ".join(cells.get((scenario, d), "—") for d in detectors) + " |")


with h5py.File(sys.argv[1], "r") as detect:
    detectors = text(detect["detectors"].attrs["names"])
    scenarios = text(detect["results/scenario"][:])
    rows = text(detect["results/detector"][:])
    table = detect["results/table"][:]
    cells = {(scenario, detector): time_cell(row[0], row[1]) for scenario, detector, row in zip(scenarios, rows, table)}
    scenario_table(scenarios, detectors, cells)
    print()
    print("| detector | threshold | false alarms / h (clean test) | ROC AUC |")
    print("|---|---|---|---|")
    for d in detectors:
        clean = detect["clean"][d].attrs
        auc = detect["roc"][d].attrs["auc"] if d in detect.get("roc", {}) else float("nan")
        print(f"| {d} | {detect['detectors'][d].attrs['threshold']:.4g} {detect['detectors'][d].attrs['units']} | "
              f"{clean['false_alarms_per_hour']:.1f} (over {clean['clean_hours'] * 60:.1f} min) | {auc:.3f} |")

    if "equal_far" in detect:
        equal = detect["equal_far"]
        hours = equal.attrs["clean_hours"]
        columns = text(equal["summary"].attrs["names"])
        summary = equal["summary"][:]
        at = {name: columns.index(name) for name in columns}
        print()
        print(f"Equal false-alarm rates: thresholds set on {hours * 60:.1f} min of clean test driving "
              f"(a rate moves in steps of {equal.attrs['resolution_per_hour']:.1f} per hour).")
        print()
        print("| detector | target / h | threshold | achieved / h | attacks detected | median time to detect (s) |")
        print("|---|---|---|---|---|---|")
        for name, row in zip(text(equal["summary_detector"][:]), summary):
            detected = int(row[at["detected_scenarios"]])
            total = round(detected / row[at["detection_rate"]]) if row[at["detection_rate"]] > 0 else len(set(scenarios))
            median = row[at["median_time_to_detect_s"]]
            units = detect["detectors"][name].attrs["units"]
            print(f"| {name} | {row[at['target_per_hour']]:g} | {row[at['threshold']]:.4g} {units} | "
                  f"{row[at['false_alarms_per_hour']]:.1f} | {detected} of {total} | "
                  f"{'—' if math.isnan(median) else f'{median:.1f}'} |")
        rows_table = equal["table"][:]
        equal_scenarios = text(equal["scenario"][:])
        equal_detectors = text(equal["detector"][:])
        for target in equal["targets_per_hour"][:]:
            cells = {(s, d): time_cell(row[2], row[3])
                     for s, d, row in zip(equal_scenarios, equal_detectors, rows_table) if row[0] == target}
            print()
            print(f"Time to detect (s) at {target:g} false alarms per clean hour:")
            print()
            scenario_table(equal_scenarios, detectors, cells)
