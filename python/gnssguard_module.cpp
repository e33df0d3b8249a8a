// The Python module `gnssguard`: the public API of include/gnssguard/ (namespace gnssguard::api)
// as Python values, NumPy arrays in and out. It adds no behaviour: every number is the C++ API's
// (docs/python.md). Errors the API throws become gnssguard.Error with the same one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <gnssguard/gnssguard.hpp>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;
namespace api = gnssguard::api;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// gnssguard.Error, a subclass of both RuntimeError and ValueError (a bad setting is either), held
// by the module for the module's lifetime.
PyObject* error_type = nullptr;

std::vector<double> to_vector(const DoubleArray& values, const char* name) {
  if (values.ndim() != 1) throw py::value_error(std::string(name) + ": expected a one-dimensional array");
  return {values.data(), values.data() + values.size()};
}

std::vector<double> to_vector(const std::optional<DoubleArray>& values, const char* name) {
  return values ? to_vector(*values, name) : std::vector<double>{};
}

py::array_t<double> to_numpy(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array_t<bool> to_bool_numpy(const std::vector<std::uint8_t>& values) {
  py::array_t<bool> array(static_cast<py::ssize_t>(values.size()));
  bool* out = array.mutable_data();
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = values[i] != 0;
  return array;
}

// The series the drive's fixes share, from NumPy arrays; the API checks their lengths.
api::Drive make_drive(const DoubleArray& t_boot_s, const DoubleArray& dt_s, const DoubleArray& lat_deg,
                      const DoubleArray& lon_deg, const DoubleArray& can_speed_mps,
                      const DoubleArray& steering_deg, const std::optional<DoubleArray>& gyro_down_radps,
                      const std::optional<ByteArray>& gap, const std::string& source) {
  api::Drive drive;
  drive.source = source;
  drive.lat_deg = to_vector(lat_deg, "lat_deg");
  drive.lon_deg = to_vector(lon_deg, "lon_deg");
  drive.dt_s = to_vector(dt_s, "dt_s");
  drive.can_speed_mps = to_vector(can_speed_mps, "can_speed_mps");
  drive.steering_deg = to_vector(steering_deg, "steering_deg");
  drive.gyro_down_radps = to_vector(gyro_down_radps, "gyro_down_radps");  // none: the steering model
  drive.t_boot_s = to_vector(t_boot_s, "t_boot_s");
  if (gap) {  // none: no dropped epoch
    drive.gap.assign(gap->data(), gap->data() + gap->size());
  } else {
    drive.gap.assign(drive.fix_count(), 0);
  }
  return drive;
}

// Every MonitorScore field of a whole drive as one NumPy array each.
py::dict monitor_score_arrays(const std::vector<api::MonitorScore>& scores) {
  const auto n = static_cast<py::ssize_t>(scores.size());
  py::array_t<bool> evaluated(n), alarm(n);
  py::array_t<double> nis(n), log_likelihood(n), whitened_along(n), whitened_cross(n), windowed_nis(n),
      cusum(n), score(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const api::MonitorScore& s = scores[static_cast<std::size_t>(i)];
    evaluated.mutable_at(i) = s.evaluated;
    alarm.mutable_at(i) = s.alarm;
    nis.mutable_at(i) = s.nis;
    log_likelihood.mutable_at(i) = s.log_likelihood;
    whitened_along.mutable_at(i) = s.whitened_along;
    whitened_cross.mutable_at(i) = s.whitened_cross;
    windowed_nis.mutable_at(i) = s.windowed_nis;
    cusum.mutable_at(i) = s.cusum;
    score.mutable_at(i) = s.score;
  }
  py::dict out;
  out["evaluated"] = evaluated;
  out["nis"] = nis;
  out["log_likelihood"] = log_likelihood;
  out["whitened_along"] = whitened_along;
  out["whitened_cross"] = whitened_cross;
  out["windowed_nis"] = windowed_nis;
  out["cusum"] = cusum;
  out["score"] = score;
  out["alarm"] = alarm;
  return out;
}

std::string score_repr(const api::MonitorScore& s) {
  return "MonitorScore(evaluated=" + std::string(s.evaluated ? "True" : "False") +
         ", score=" + std::to_string(s.score) + ", alarm=" + (s.alarm ? "True" : "False") + ")";
}

}  // namespace

PYBIND11_MODULE(gnssguard, m) {
  m.doc() =
      "gnssguard's public API from Python: the streaming consistency monitor (Monitor), drives "
      "(Drive, read_segment_drive, read_align_file) and a whole drive scored by any detector of the "
      "registry (score_drive, detector_names). See docs/python.md.";

  py::object bases = py::make_tuple(py::handle(PyExc_RuntimeError), py::handle(PyExc_ValueError));
  py::object error =
      py::reinterpret_steal<py::object>(PyErr_NewException("gnssguard.Error", bases.ptr(), nullptr));
  error.attr("__doc__") = "An error of gnssguard's C++ API; its message is the C++ exception's one line.";
  m.attr("Error") = error;
  error_type = error.ptr();
  py::register_exception_translator([](std::exception_ptr raised) {
    try {
      if (raised) std::rethrow_exception(raised);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (an argument of the wrong type): its Python type stays
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const std::exception& failure) {
      // What the API throws: gnssguard's errors (std::runtime_error) and, for a MonitorOptions
      // field out of range, std::logic_error; either is one line naming what is at fault.
      PyErr_SetString(error_type, failure.what());
    }
  });

  py::class_<api::NoiseModel>(m, "NoiseModel", "Sensor noise (1 sigma); the library's defaults.")
      .def(py::init<>())
      .def_readwrite("position_white_m", &api::NoiseModel::position_white_m)
      .def_readwrite("position_walk_m2ps", &api::NoiseModel::position_walk_m2ps)
      .def_readwrite("position_drift_mps", &api::NoiseModel::position_drift_mps)
      .def_readwrite("speed_scale_error", &api::NoiseModel::speed_scale_error)
      .def_readwrite("gyro_noise_rad_per_sqrt_s", &api::NoiseModel::gyro_noise_rad_per_sqrt_s)
      .def_readwrite("gyro_bias_error_radps", &api::NoiseModel::gyro_bias_error_radps)
      .def_readwrite("gyro_scale_error", &api::NoiseModel::gyro_scale_error)
      .def_readwrite("timing_error_s", &api::NoiseModel::timing_error_s)
      .def_readwrite("hold_release_m", &api::NoiseModel::hold_release_m)
      .def_readwrite("standstill_speed_mps", &api::NoiseModel::standstill_speed_mps);

  py::class_<api::MonitorThresholds>(m, "MonitorThresholds", "The monitor's two alarm thresholds.")
      .def(py::init([](double windowed_nis, double cusum) {
             return api::MonitorThresholds{windowed_nis, cusum};
           }),
           py::arg("windowed_nis") = 1e300, py::arg("cusum") = 1e300)
      .def_readwrite("windowed_nis", &api::MonitorThresholds::windowed_nis)
      .def_readwrite("cusum", &api::MonitorThresholds::cusum)
      .def("__repr__", [](const api::MonitorThresholds& t) {
        return "MonitorThresholds(windowed_nis=" + std::to_string(t.windowed_nis) +
               ", cusum=" + std::to_string(t.cusum) + ")";
      });

  py::class_<api::MonitorOptions>(
      m, "MonitorOptions", "Every setting of the monitor; MonitorOptions() holds the library's defaults.")
      .def(py::init<>())
      .def_readwrite("noise", &api::MonitorOptions::noise)
      .def_readwrite("initial_speed_scale", &api::MonitorOptions::initial_speed_scale)
      .def_readwrite("initial_gyro_bias_radps", &api::MonitorOptions::initial_gyro_bias_radps)
      .def_readwrite("initial_heading_sigma_rad", &api::MonitorOptions::initial_heading_sigma_rad)
      .def_readwrite("speed_scale_prior_sigma", &api::MonitorOptions::speed_scale_prior_sigma)
      .def_readwrite("gyro_bias_prior_sigma_radps", &api::MonitorOptions::gyro_bias_prior_sigma_radps)
      .def_readwrite("gyro_scale_prior_sigma", &api::MonitorOptions::gyro_scale_prior_sigma)
      .def_readwrite("can_latency_prior_sigma_s", &api::MonitorOptions::can_latency_prior_sigma_s)
      .def_readwrite("speed_scale_walk_per_sqrt_s", &api::MonitorOptions::speed_scale_walk_per_sqrt_s)
      .def_readwrite("gyro_bias_walk_radps_per_sqrt_s", &api::MonitorOptions::gyro_bias_walk_radps_per_sqrt_s)
      .def_readwrite("gyro_scale_walk_per_sqrt_s", &api::MonitorOptions::gyro_scale_walk_per_sqrt_s)
      .def_readwrite("gyro_wobble_radps", &api::MonitorOptions::gyro_wobble_radps)
      .def_readwrite("gyro_wobble_correlation_s", &api::MonitorOptions::gyro_wobble_correlation_s)
      .def_readwrite("gyro_scale_correlation_s", &api::MonitorOptions::gyro_scale_correlation_s)
      .def_readwrite("gnss_error_rate_correlation_s", &api::MonitorOptions::gnss_error_rate_correlation_s)
      .def_readwrite("course_baseline_m", &api::MonitorOptions::course_baseline_m)
      .def_readwrite("unmoved_fix_slack_m", &api::MonitorOptions::unmoved_fix_slack_m)
      .def_readwrite("nis_window_fixes", &api::MonitorOptions::nis_window_fixes)
      .def_readwrite("cusum_drift_k", &api::MonitorOptions::cusum_drift_k)
      .def_readwrite("standstill_position_sigma_m", &api::MonitorOptions::standstill_position_sigma_m)
      .def_readwrite("warmup_fixes", &api::MonitorOptions::warmup_fixes)
      .def_readwrite("gyro_wobble_candidates_radps", &api::MonitorOptions::gyro_wobble_candidates_radps)
      .def_readwrite("gyro_wobble_correlation_candidates_s",
                     &api::MonitorOptions::gyro_wobble_correlation_candidates_s)
      .def_readwrite("gyro_scale_error_candidates", &api::MonitorOptions::gyro_scale_error_candidates)
      .def_readwrite("noise_selection_fixes", &api::MonitorOptions::noise_selection_fixes)
      .def_readwrite("thresholds", &api::MonitorOptions::thresholds);

  m.def("monitor_thresholds_for_rate", &api::monitor_thresholds_for_rate, py::arg("options"),
        py::arg("false_alarms_per_hour"), py::arg("fix_rate_hz"),
        "The monitor's thresholds for a designed false-alarm rate (> 0, per hour) at fix_rate_hz (> 0).");

  py::class_<api::MonitorScore>(m, "MonitorScore", "What the monitor says at one fix.")
      .def_readonly("evaluated", &api::MonitorScore::evaluated)
      .def_readonly("nis", &api::MonitorScore::nis)
      .def_readonly("log_likelihood", &api::MonitorScore::log_likelihood)
      .def_readonly("whitened_along", &api::MonitorScore::whitened_along)
      .def_readonly("whitened_cross", &api::MonitorScore::whitened_cross)
      .def_readonly("windowed_nis", &api::MonitorScore::windowed_nis)
      .def_readonly("cusum", &api::MonitorScore::cusum)
      .def_readonly("score", &api::MonitorScore::score)
      .def_readonly("alarm", &api::MonitorScore::alarm)
      .def("__repr__", &score_repr);

  py::class_<api::StreamingMonitor>(m, "Monitor",
                                    "The streaming consistency monitor of one drive, fed sample by sample on "
                                    "one clock (seconds).")
      .def(py::init<const api::MonitorOptions&>(), py::arg("options") = api::MonitorOptions())
      .def("push_speed", &api::StreamingMonitor::push_speed, py::arg("t_s"), py::arg("can_speed_mps"),
           "CAN speed at time t_s, m/s.")
      .def("push_heading_rate", &api::StreamingMonitor::push_heading_rate, py::arg("t_s"),
           py::arg("heading_rate_radps"), "Heading rate at time t_s, rad/s clockwise from north.")
      .def("push_fix", &api::StreamingMonitor::push_fix, py::arg("t_s"), py::arg("lat_deg"),
           py::arg("lon_deg"),
           "A GNSS fix at time t_s: updates the filter and returns its MonitorScore (score, alarm, ...).");

  py::class_<api::Drive>(m, "Drive",
                         "One drive's sensors at each GNSS fix (NumPy arrays, one value per fix).")
      .def(py::init(&make_drive), py::kw_only(), py::arg("t_boot_s"), py::arg("dt_s"), py::arg("lat_deg"),
           py::arg("lon_deg"), py::arg("can_speed_mps"), py::arg("steering_deg"),
           py::arg("gyro_down_radps") = py::none(), py::arg("gap") = py::none(), py::arg("source") = "python")
      .def_readonly("source", &api::Drive::source)
      .def_property_readonly("t_boot_s", [](const api::Drive& d) { return to_numpy(d.t_boot_s); })
      .def_property_readonly("dt_s", [](const api::Drive& d) { return to_numpy(d.dt_s); })
      .def_property_readonly("lat_deg", [](const api::Drive& d) { return to_numpy(d.lat_deg); })
      .def_property_readonly("lon_deg", [](const api::Drive& d) { return to_numpy(d.lon_deg); })
      .def_property_readonly("can_speed_mps", [](const api::Drive& d) { return to_numpy(d.can_speed_mps); })
      .def_property_readonly("steering_deg", [](const api::Drive& d) { return to_numpy(d.steering_deg); })
      .def_property_readonly("gyro_down_radps",
                             [](const api::Drive& d) { return to_numpy(d.gyro_down_radps); })
      .def_property_readonly("gap", [](const api::Drive& d) { return to_bool_numpy(d.gap); })
      .def_property_readonly("fix_count", &api::Drive::fix_count)
      .def("__len__", &api::Drive::fix_count);

  m.def(
      "read_segment_drive",
      [](const std::string& segment_dir) { return api::read_segment_drive(segment_dir); },
      py::arg("segment_dir"),
      "The drive of one comma2k19 segment folder, read and aligned as ingest and align do.");
  m.def(
      "read_align_file", [](const std::string& align_h5) { return api::read_align_file(align_h5); },
      py::arg("align_h5"), "Every segment of an align.h5, in file order.");

  m.def(
      "monitor_scores",
      [](const api::Drive& drive, const api::MonitorOptions& options) {
        return monitor_score_arrays(api::score_drive(drive, options));
      },
      py::arg("drive"), py::arg("options") = api::MonitorOptions(),
      "The monitor's score at every fix of a drive (every MonitorScore field as a NumPy array, in a dict).");

  m.def("detector_names", &api::detector_names, "The detectors of the registry, in detect.h5's order.");

  py::class_<api::DetectorScores>(m, "DetectorScores", "One detector on one drive.")
      .def_readonly("detector", &api::DetectorScores::detector)
      .def_property_readonly("score", [](const api::DetectorScores& s) { return to_numpy(s.score); })
      .def_property_readonly("alarm", [](const api::DetectorScores& s) { return to_bool_numpy(s.alarm); })
      .def_readonly("threshold", &api::DetectorScores::threshold)
      .def_readonly("threshold_rule", &api::DetectorScores::threshold_rule)
      .def_readonly("units", &api::DetectorScores::units)
      .def_readonly("first_scored_fix", &api::DetectorScores::first_scored_fix);

  m.def(
      "score_drive",
      [](const api::Drive& drive, const std::string& detector, double false_alarms_per_hour,
         const std::optional<DoubleArray>& predicted_step_m, std::optional<double> threshold,
         std::optional<double> cusum_drift, const std::optional<api::MonitorOptions>& monitor) {
        api::DetectorScoringOptions options;
        options.false_alarms_per_hour = false_alarms_per_hour;
        options.predicted_step_m = to_vector(predicted_step_m, "predicted_step_m");
        options.threshold = threshold.value_or(std::numeric_limits<double>::quiet_NaN());
        options.cusum_drift = cusum_drift.value_or(std::numeric_limits<double>::quiet_NaN());
        if (monitor) options.monitor = *monitor;
        return api::score_drive_with(drive, detector, options);
      },
      py::arg("drive"), py::arg("detector"), py::kw_only(), py::arg("false_alarms_per_hour") = 1.0,
      py::arg("predicted_step_m") = py::none(), py::arg("threshold") = py::none(),
      py::arg("cusum_drift") = py::none(), py::arg("monitor") = py::none(),
      "The drive scored by a registry detector at a designed false-alarm rate (DetectorScores).");
}
