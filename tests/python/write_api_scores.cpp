// write_api_scores SEGMENT_DIR OUT_DIR: the C++ API's scores on one comma2k19 segment, as raw
// little-endian float64 files the pytest suite (test_gnssguard.py) compares the module's with, bit
// for bit: the streaming monitor fed fix by fix, the monitor over the whole drive, and every
// registry detector at a designed rate of 1 per hour (the step detectors against a dead-reckoned
// step, speed x dt, which the suite reads from predicted_step_m.f64), and the messages of two
// errors (*.txt).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <gnssguard/gnssguard.hpp>
#include <iostream>
#include <string>
#include <vector>

namespace {

void write(const std::filesystem::path& file, const std::vector<double>& values) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(values.size() * sizeof(double)));
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

// The one line `call` throws, which the module must raise unchanged.
template <typename Call>
std::string message_of(Call call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "(no error)";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: write_api_scores SEGMENT_DIR OUT_DIR\n";
    return 2;
  }
  try {
    namespace api = gnssguard::api;
    const api::Drive drive = api::read_segment_drive(argv[1]);
    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    api::MonitorOptions options;
    options.thresholds = api::monitor_thresholds_for_rate(options, 1.0, 10.0);

    api::StreamingMonitor monitor(options);
    std::vector<double> streamed;
    double t_s = 0.0;
    for (std::size_t i = 0; i < drive.fix_count(); ++i) {
      if (i > 0) t_s += drive.dt_s[i - 1];
      monitor.push_speed(t_s, drive.can_speed_mps[i]);
      monitor.push_heading_rate(t_s, drive.gyro_down_radps[i]);
      streamed.push_back(monitor.push_fix(t_s, drive.lat_deg[i], drive.lon_deg[i]).score);
    }
    write(out / "monitor_stream.f64", streamed);
    std::vector<double> batch;
    for (const api::MonitorScore& score : api::score_drive(drive, options)) batch.push_back(score.score);
    write(out / "monitor_batch.f64", batch);

    api::DetectorScoringOptions scoring;
    for (std::size_t i = 0; i < drive.fix_count(); ++i)
      scoring.predicted_step_m.push_back(drive.can_speed_mps[i] * drive.dt_s[i]);
    write(out / "predicted_step_m.f64", scoring.predicted_step_m);
    for (const std::string& detector : api::detector_names()) {
      api::DetectorScoringOptions these = scoring;
      if (detector == "cusum") these.threshold = 5.0, these.cusum_drift = 2.0;  // it has no closed-form null
      const api::DetectorScores scores = api::score_drive_with(drive, detector, these);
      write(out / (detector + ".f64"), scores.score);
      write(out / (detector + ".threshold.f64"), {scores.threshold});
    }

    write_text(out / "bad_rate.txt",
               message_of([&] { api::monitor_thresholds_for_rate(options, 0.0, 10.0); }));
    api::MonitorOptions bad = options;
    bad.nis_window_fixes = 0;
    write_text(out / "bad_monitor_options.txt", message_of([&] { api::StreamingMonitor refused(bad); }));
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "write_api_scores: " << error.what() << "\n";
    return 1;
  }
}
