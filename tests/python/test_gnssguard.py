"""The Python module scores exactly as the C++ API does (bit for bit, on the real comma2k19
segment), raises gnssguard.Error with the C++ message, and runs every detector of the registry.

Run by ctest (label python) with PYTHONPATH at build/python and the environment of
tests/python/CMakeLists.txt; write_api_scores (tests/python/write_api_scores.cpp) writes the C++
API's scores that these compare with.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gnssguard

SEGMENT = os.environ.get("GNSSGUARD_EXAMPLE_SEGMENT", "")


def bits(values):
    """float64 values as their bit patterns: equal means the same doubles, NaN and -0.0 included."""
    return np.ascontiguousarray(values, dtype=np.float64).view(np.uint64)


@pytest.fixture(scope="session")
def drive():
    if not os.path.isdir(SEGMENT):
        pytest.skip(f"the example segment is missing: {SEGMENT!r} (GNSSGUARD_EXAMPLE_SEGMENT)")
    return gnssguard.read_segment_drive(SEGMENT)


@pytest.fixture(scope="session")
def cpp(drive, tmp_path_factory):
    """The C++ API's scores on the segment (name -> float64 array) and its error messages (name -> str)."""
    out = tmp_path_factory.mktemp("cpp-scores")
    subprocess.run([os.environ["GNSSGUARD_WRITE_API_SCORES"], SEGMENT, str(out)], check=True)
    scores = {p.name[: -len(".f64")]: np.fromfile(p, dtype="<f8") for p in out.glob("*.f64")}
    scores.update({p.stem: p.read_text() for p in out.glob("*.txt")})
    return scores


def designed_options():
    options = gnssguard.MonitorOptions()
    options.thresholds = gnssguard.monitor_thresholds_for_rate(options, 1.0, 10.0)
    return options


def test_streaming_monitor_scores_equal_the_cpp_apis_bit_for_bit(drive, cpp):
    monitor = gnssguard.Monitor(designed_options())
    dt, speed, gyro = drive.dt_s, drive.can_speed_mps, drive.gyro_down_radps
    lat, lon = drive.lat_deg, drive.lon_deg
    scores, t = [], 0.0
    for i in range(drive.fix_count):
        if i > 0:
            t += dt[i - 1]
        monitor.push_speed(t, speed[i])
        monitor.push_heading_rate(t, gyro[i])
        result = monitor.push_fix(t, lat[i], lon[i])
        assert result.alarm == (result.score > 1.0)
        scores.append(result.score)
    assert np.array_equal(bits(scores), bits(cpp["monitor_stream"]))
    assert np.count_nonzero(cpp["monitor_stream"]) > drive.fix_count // 2  # it scored the drive


def test_monitor_over_the_whole_drive_equals_the_cpp_apis_bit_for_bit(drive, cpp):
    scores = gnssguard.monitor_scores(drive, designed_options())
    assert set(scores) >= {"evaluated", "nis", "windowed_nis", "cusum", "score", "alarm"}
    assert np.array_equal(bits(scores["score"]), bits(cpp["monitor_batch"]))
    assert np.array_equal(scores["alarm"], scores["score"] > 1.0)


@pytest.mark.parametrize("detector", gnssguard.detector_names())
def test_every_registry_detector_scores_as_the_cpp_api_bit_for_bit(drive, cpp, detector):
    extra = {"threshold": 5.0, "cusum_drift": 2.0} if detector == "cusum" else {}
    result = gnssguard.score_drive(drive, detector, false_alarms_per_hour=1.0,
                                   predicted_step_m=cpp["predicted_step_m"], **extra)
    assert result.detector == detector
    assert result.score.dtype == np.float64 and result.alarm.dtype == np.bool_
    assert len(result.score) == len(result.alarm) == drive.fix_count
    assert np.array_equal(bits(result.score), bits(cpp[detector]))
    assert bits([result.threshold])[0] == bits(cpp[detector + ".threshold"])[0]
    assert np.isfinite(result.score).sum() > drive.fix_count // 2, "it scored most of the drive"
    with np.errstate(invalid="ignore"):
        assert np.array_equal(result.alarm, result.score > result.threshold)


def test_the_registrys_monitor_is_the_monitor_with_thresholds_designed_at_the_drives_fix_rate(drive):
    seconds, steps = 0.0, 0
    for dt in drive.dt_s[:-1]:  # in order, as the C++ sums them
        if np.isfinite(dt):
            seconds, steps = seconds + float(dt), steps + 1
    options = gnssguard.MonitorOptions()
    options.thresholds = gnssguard.monitor_thresholds_for_rate(options, 1.0, steps / seconds)
    expected = gnssguard.monitor_scores(drive, options)
    result = gnssguard.score_drive(drive, "monitor", false_alarms_per_hour=1.0)
    assert result.threshold == 1.0
    evaluated_scores = np.where(expected["evaluated"], expected["score"], np.nan)
    assert np.array_equal(bits(result.score), bits(evaluated_scores))


def test_a_drive_from_numpy_arrays_scores_as_the_drive_read_from_the_segment(drive):
    rebuilt = gnssguard.Drive(t_boot_s=drive.t_boot_s, dt_s=drive.dt_s, lat_deg=drive.lat_deg,
                              lon_deg=drive.lon_deg, can_speed_mps=drive.can_speed_mps,
                              steering_deg=drive.steering_deg, gyro_down_radps=drive.gyro_down_radps,
                              gap=drive.gap, source=drive.source)
    assert len(rebuilt) == drive.fix_count
    for detector in ("heading", "monitor"):
        ours = gnssguard.score_drive(rebuilt, detector, false_alarms_per_hour=2.0)
        theirs = gnssguard.score_drive(drive, detector, false_alarms_per_hour=2.0)
        assert np.array_equal(bits(ours.score), bits(theirs.score))


def test_a_lower_designed_rate_raises_the_threshold(drive):
    low = gnssguard.score_drive(drive, "heading", false_alarms_per_hour=0.1)
    high = gnssguard.score_drive(drive, "heading", false_alarms_per_hour=10.0)
    assert low.threshold > high.threshold
    assert "designed 0.1/h" in low.threshold_rule


def test_the_detector_names_are_the_registrys_and_include_the_monitor():
    names = gnssguard.detector_names()
    assert "monitor" in names and "paper" in names
    assert len(set(names)) == len(names)


def test_the_error_type_is_a_runtime_and_a_value_error():
    assert issubclass(gnssguard.Error, RuntimeError) and issubclass(gnssguard.Error, ValueError)


def test_an_unknown_detector_raises_gnssguard_error_listing_the_registry(drive):
    with pytest.raises(gnssguard.Error) as raised:
        gnssguard.score_drive(drive, "no-such-detector")
    message = str(raised.value)
    assert message.startswith("detector: 'no-such-detector' is not a detector of the registry (")
    assert all(name in message for name in gnssguard.detector_names())


def test_a_bad_rate_raises_gnssguard_error_with_the_cpp_message(cpp):
    with pytest.raises(gnssguard.Error) as raised:
        gnssguard.monitor_thresholds_for_rate(gnssguard.MonitorOptions(), 0.0, 10.0)
    assert str(raised.value) == cpp["bad_rate"]
    assert "\n" not in str(raised.value)


def test_bad_monitor_options_raise_gnssguard_error_with_the_cpp_message(cpp):
    options = designed_options()
    options.nis_window_fixes = 0
    with pytest.raises(gnssguard.Error) as raised:
        gnssguard.Monitor(options)
    assert str(raised.value) == cpp["bad_monitor_options"]
    assert "nis_window_fixes" in str(raised.value)


def test_a_step_detector_without_a_predicted_step_raises(drive):
    with pytest.raises(gnssguard.Error, match="predicted_step_m: detector 'paper' scores the GNSS step"):
        gnssguard.score_drive(drive, "paper")


def test_series_of_different_lengths_raise_naming_the_column():
    n = 5
    message = r"^mine: can_speed_mps: expected 5 values \(one per fix\), got 4$"
    with pytest.raises(gnssguard.Error, match=message):
        gnssguard.score_drive(gnssguard.Drive(t_boot_s=np.arange(n, dtype=float), dt_s=np.full(n, 0.1),
                                              lat_deg=np.zeros(n), lon_deg=np.zeros(n),
                                              can_speed_mps=np.zeros(n - 1), steering_deg=np.zeros(n),
                                              source="mine"), "heading")


def test_the_example_draws_the_monitor_score_of_an_ingested_drive(tmp_path):
    if not os.path.isdir(SEGMENT):
        pytest.skip(f"the example segment is missing: {SEGMENT!r}")
    ingest_h5, png = tmp_path / "ingest.h5", tmp_path / "monitor.png"
    subprocess.run([os.path.join(os.environ["GNSSGUARD_BIN_DIR"], "gnssguard"), "ingest", "--data", SEGMENT,
                    "--out", str(ingest_h5)], check=True, capture_output=True)
    example = Path(os.environ["GNSSGUARD_SOURCE_DIR"], "examples", "monitor_on_a_drive.py")
    run = subprocess.run([sys.executable, str(example), str(ingest_h5), "--out", str(png)],
                         check=True, capture_output=True, text=True)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "fixes scored" in run.stdout
    assert run.stdout.rstrip().endswith(", 0 alarms"), "the clean segment on the GNSS clock raises none"
