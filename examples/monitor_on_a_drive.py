#!/usr/bin/env python3
"""Runs gnssguard's streaming consistency monitor on one drive of an ingest.h5 and draws its score
against time.

The ingest.h5 is what `gnssguard ingest` writes (docs/hdf5-schema.md): per segment, CAN speed, the
IMU's gyro and the u-blox fixes, each with its own t_boot_s (the device's boot clock). They are
pushed into gnssguard.Monitor in time order, as they would arrive in the car, on the GNSS clock:
each fix at its own GNSS time (utc_timestamp_ms), since its boot time is when it was received,
late by an amount that scatters by about 10 ms, and each CAN and gyro sample at its boot time less
the fixes' median reception delay. The monitor's thresholds are designed for a false-alarm rate
at the drive's fix rate.

    gnssguard ingest --data data/comma2k19-example --out /tmp/ingest.h5
    PYTHONPATH=build/python python3 examples/monitor_on_a_drive.py /tmp/ingest.h5 --out monitor.png
"""

import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")  # a PNG file, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gnssguard  # noqa: E402


def column(group, name):
    """One column of a stream's value matrix, found by its `names` attribute."""
    names = [n.decode() if isinstance(n, bytes) else str(n) for n in group["value"].attrs["names"]]
    if name not in names:
        raise SystemExit(f"{group.file.filename}: {group.name}/value: no column {name!r} (has {names})")
    return group["value"][:, names.index(name)]


def read_drive(ingest_h5, segment):
    """Times and values of the three streams the monitor reads, from one segment of ingest.h5."""
    with h5py.File(ingest_h5, "r") as f:
        path = f"segments/{segment}"
        if path not in f:
            raise SystemExit(f"{ingest_h5}: no /{path} (segments: {sorted(f['segments'].keys(), key=int)})")
        seg = f[path]
        if "imu_gyro" not in seg:
            raise SystemExit(f"{ingest_h5}: /{path} has no imu_gyro: the monitor needs the heading rate")
        return {
            "source": seg.attrs.get("source", path),
            "speed_t": seg["can_speed/t_boot_s"][:],
            "speed": column(seg["can_speed"], "speed_mps"),
            "gyro_t": seg["imu_gyro/t_boot_s"][:],
            "gyro": column(seg["imu_gyro"], "gyro_down_radps"),
            "fix_boot_t": seg["gnss_ublox/t_boot_s"][:],
            "fix_t": column(seg["gnss_ublox"], "utc_timestamp_ms") / 1000.0,
            "lat": column(seg["gnss_ublox"], "lat_deg"),
            "lon": column(seg["gnss_ublox"], "lon_deg"),
        }


def run_monitor(drive, false_alarms_per_hour):
    """The monitor's score and alarm at every fix, samples pushed in time order on the GNSS clock
    (at equal times the speed and the heading rate before the fix)."""
    fix_rate_hz = 1.0 / float(np.median(np.diff(drive["fix_t"])))
    boot_to_gnss_s = float(np.median(drive["fix_t"] - drive["fix_boot_t"]))
    options = gnssguard.MonitorOptions()
    options.thresholds = gnssguard.monitor_thresholds_for_rate(options, false_alarms_per_hour, fix_rate_hz)
    monitor = gnssguard.Monitor(options)

    t0 = drive["fix_t"][0]  # seconds from the first fix, not since 1970
    times = np.concatenate([drive["speed_t"] + boot_to_gnss_s, drive["gyro_t"] + boot_to_gnss_s,
                            drive["fix_t"]]) - t0
    kinds = np.concatenate([np.zeros(len(drive["speed_t"]), int), np.ones(len(drive["gyro_t"]), int),
                            np.full(len(drive["fix_t"]), 2)])
    indices = np.concatenate([np.arange(len(drive["speed_t"])), np.arange(len(drive["gyro_t"])),
                              np.arange(len(drive["fix_t"]))])
    order = np.lexsort((kinds, times))
    score = np.full(len(drive["fix_t"]), np.nan)
    alarm = np.zeros(len(drive["fix_t"]), bool)
    for k in order:
        t, i = float(times[k]), int(indices[k])
        if kinds[k] == 0:
            monitor.push_speed(t, float(drive["speed"][i]))
        elif kinds[k] == 1:
            monitor.push_heading_rate(t, float(drive["gyro"][i]))
        else:
            result = monitor.push_fix(t, float(drive["lat"][i]), float(drive["lon"][i]))
            if result.evaluated:
                score[i] = result.score
            alarm[i] = result.alarm
    return score, alarm, fix_rate_hz


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n\n", 1)[1])
    parser.add_argument("ingest_h5", help="an ingest.h5 written by `gnssguard ingest`")
    parser.add_argument("--segment", type=int, default=0, help="segment index k of /segments/<k> (default 0)")
    parser.add_argument("--false-alarms-per-hour", type=float, default=1.0,
                        help="the designed false-alarm rate the thresholds are set for (default 1)")
    parser.add_argument("--out", default="monitor.png", help="the PNG written (default monitor.png)")
    args = parser.parse_args(argv)

    drive = read_drive(args.ingest_h5, args.segment)
    try:
        score, alarm, fix_rate_hz = run_monitor(drive, args.false_alarms_per_hour)
    except gnssguard.Error as error:
        raise SystemExit(f"{args.ingest_h5}: segment {args.segment}: {error}")

    t = drive["fix_t"] - drive["fix_t"][0]
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, score, lw=1, label="score (max of windowed NIS and CUSUM, each / its threshold)")
    ax.axhline(1.0, color="crimson", lw=1, ls="--", label="alarm threshold (1)")
    if alarm.any():
        ax.plot(t[alarm], score[alarm], "o", color="crimson", ms=3, label="alarm")
    ax.set_xlabel("time since the first fix, s")
    ax.set_ylabel("monitor score")
    ax.set_title(f"{drive['source']}\ndesigned {args.false_alarms_per_hour:g} false alarms/h at "
                 f"{fix_rate_hz:.3g} fixes/s", fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    scored = np.isfinite(score)
    print(f"{args.out}: {scored.sum()} of {len(score)} fixes scored, max score "
          f"{np.nanmax(score) if scored.any() else float('nan'):.3g}, {int(alarm.sum())} alarms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
