// The report's rate tables: every clean rate beside its upper 95 % bound, events and hours, the
// designed rate beside it, and the no-attack control not counted as a detected attack.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "report/report_tables.hpp"

namespace gnssguard::report {
namespace {

DetectData two_scenarios_one_control() {
  DetectData detect;
  DetectorInfo info;
  info.name = "heading";
  info.threshold = 1.2;
  info.threshold_rule = "designed 1/h";
  info.units = "deg";
  info.designed_false_alarms_per_hour = 1.0;
  info.false_alarms_per_hour = 11.4;
  info.false_alarms_per_hour_upper95 = 53.9;
  info.alarm_events = 1.0;
  info.clean_hours = 0.0879;
  detect.detectors = {info};
  detect.results.values = (Eigen::MatrixXd(2, 5) << 1, 0.3, 2.0, 1.0, 0, 1, 22.0, 0.0, 0.0, 0).finished();
  detect.results.column_names = {"detected", "time_to_detect_s", "offset_at_detection_m",
                                 "max_undetected_offset_m", "false_alarms_before_onset"};
  detect.result_scenarios = {"rotate", "no_attack_control"};
  detect.result_detectors = {"heading", "heading"};
  detect.control_scenarios = {"no_attack_control"};
  return detect;
}

std::string cell(const Table& table, const std::string& column) {
  const auto at = std::find(table.header.begin(), table.header.end(), column);
  if (at == table.header.end() || table.rows.empty()) return "(no column " + column + ")";
  return table.rows.front()[static_cast<std::size_t>(at - table.header.begin())];
}

TEST(ThresholdTable, EveryCleanRateStandsBesideItsBoundEventsHoursAndDesignedRate) {
  const Table table = threshold_ablation_table(two_scenarios_one_control(), 2);
  EXPECT_EQ(cell(table, "designed false alarms / h"), "1");
  EXPECT_EQ(cell(table, "clean false alarms / h"), "11.4");
  EXPECT_EQ(cell(table, "upper 95 % / h"), "53.9");
  EXPECT_EQ(cell(table, "alarm events"), "1");
  EXPECT_EQ(cell(table, "clean hours"), "0.0879");
}

TEST(ThresholdTable, TheNoAttackControlIsNotADetectedAttack) {
  const Table table = threshold_ablation_table(two_scenarios_one_control(), 2);
  EXPECT_EQ(cell(table, "attacks detected"), "1 of 1");  // the control's alarm at 22 s is a false alarm
  EXPECT_THAT(table.notes, ::testing::Contains(::testing::HasSubstr("no_attack_control")));
}

}  // namespace
}  // namespace gnssguard::report
