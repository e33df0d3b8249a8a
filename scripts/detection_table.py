#!/usr/bin/python3
"""Prints the detection table of a detect.h5 as Markdown: per scenario and detector the time to
detect (s) or "miss", then each detector's threshold, false alarms per hour on the clean test
drives and ROC AUC. Usage: scripts/detection_table.py runs/<experiment>/detect.h5"""
import sys

import h5py

with h5py.File(sys.argv[1], "r") as detect:
    detectors = [name.decode() if isinstance(name, bytes) else name for name in detect["detectors"].attrs["names"]]
    scenarios = [s.decode() if isinstance(s, bytes) else s for s in detect["results/scenario"][:]]
    rows = [d.decode() if isinstance(d, bytes) else d for d in detect["results/detector"][:]]
    table = detect["results/table"][:]
    cells = {}
    for scenario, detector, row in zip(scenarios, rows, table):
        cells[(scenario, detector)] = f"{row[1]:.1f}" if row[0] else "miss"
    print("| scenario | " + " | ".join(detectors) + " |")
    print("|---|" + "---|" * len(detectors))
    for scenario in dict.fromkeys(scenarios):
        print(f"| {scenario} | " + " | ".join(cells[(scenario, d)] for d in detectors) + " |")
    print()
    print("| detector | threshold | false alarms / h (clean test) | ROC AUC |")
    print("|---|---|---|---|")
    for d in detectors:
        clean = detect["clean"][d].attrs
        auc = detect["roc"][d].attrs["auc"] if d in detect.get("roc", {}) else float("nan")
        print(f"| {d} | {detect['detectors'][d].attrs['threshold']:.4g} {detect['detectors'][d].attrs['units']} | "
              f"{clean['false_alarms_per_hour']:.1f} (over {clean['clean_hours'] * 60:.1f} min) | {auc:.3f} |")
