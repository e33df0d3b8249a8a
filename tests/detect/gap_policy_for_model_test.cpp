// detect resolves its options against the model it runs (issue 12, items 2 and 3): the gap policy
// follows from whether dt_s is a feature, a contradictory manifest setting is refused naming the
// key, and a model that reads GNSS speed (what the spoofer controls) is refused naming the feature
// and the model file, before any other input is read.
#include "detection/evaluation/gap_policy_for_model.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "schema/model_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::vector<std::string> kPaperFeatures = {"can_speed_mps", "steering_deg", "accel_forward_mps2"};
const std::vector<std::string> kWithDt = {"can_speed_mps", "steering_deg", "accel_forward_mps2", "dt_s"};

ModelSettingsSource source(const std::string& key) { return {"m.toml", key, "runs/x/model.h5"}; }

TEST(GapPolicyForModel, UnsetIsDerivedFromTheModelsFeatures) {
  EXPECT_EQ(gap_policy_for_model(GapPolicy::scale_prediction, kWithDt, source("")), GapPolicy::as_is);
  EXPECT_EQ(gap_policy_for_model(GapPolicy::scale_prediction, kPaperFeatures, source("")),
            GapPolicy::scale_prediction);
}

TEST(GapPolicyForModel, ASettingThatFitsTheModelIsKept) {
  EXPECT_EQ(gap_policy_for_model(GapPolicy::as_is, kWithDt, source("detect.gap_policy (line 2)")),
            GapPolicy::as_is);
  EXPECT_EQ(gap_policy_for_model(GapPolicy::skip, kWithDt, source("detect.gap_policy (line 2)")),
            GapPolicy::skip);
  EXPECT_EQ(
      gap_policy_for_model(GapPolicy::scale_prediction, kPaperFeatures, source("detect.gap_policy (line 2)")),
      GapPolicy::scale_prediction);
  EXPECT_EQ(gap_policy_for_model(GapPolicy::skip, kPaperFeatures, source("detect.gap_policy (line 2)")),
            GapPolicy::skip);
}

TEST(GapPolicyForModel, AContradictorySettingIsAConfigErrorNamingTheKeyAndModel) {
  EXPECT_THAT(
      [] {
        gap_policy_for_model(GapPolicy::scale_prediction, kWithDt, source("detect.gap_policy (line 2)"));
      },
      ThrowsMessage<ConfigError>(
          HasSubstr("m.toml: detect.gap_policy (line 2): \"scale_prediction\" contradicts "
                    "model runs/x/model.h5, which has dt_s among its features")));
  EXPECT_THAT(
      [] { gap_policy_for_model(GapPolicy::as_is, kPaperFeatures, source("detect.gap_policy (line 2)")); },
      ThrowsMessage<ConfigError>(HasSubstr("m.toml: detect.gap_policy (line 2): \"as_is\" contradicts model "
                                           "runs/x/model.h5, which has no dt_s feature")));
}

// A model.h5 with these features; the other inputs of detect do not exist, so a test passes only
// when detect looks at the model before anything else.
std::filesystem::path write_model(const testing::ScratchDir& dir, const std::vector<std::string>& features) {
  TrainedModel trained;
  trained.model.config.input_features = static_cast<int>(features.size());
  trained.model.config.hidden_units = {2};
  trained.model = initialise_lstm<float>(trained.model.config, 1);
  trained.feature_names = features;
  trained.normalization_min = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(features.size()));
  trained.normalization_max = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(features.size()));
  trained.train_loss = {1.0};
  trained.validation_loss = {1.0};
  write_model_file(dir / "model.h5", trained, Provenance{});
  return dir / "model.h5";
}

void run_detect_with(const std::filesystem::path& model, const std::string& detect_section) {
  const Manifest manifest = Manifest::parse(detect_section, "m.toml");
  const DetectOptions options = DetectOptions::from_manifest(manifest.section("detect"));
  const std::filesystem::path missing = model.parent_path() / "missing.h5";
  run_detect({model, missing, missing, missing, missing}, model.parent_path() / "detect.h5", options,
             Provenance{}, "m.toml");
}

TEST(DetectModelCheck, RefusesAModelWithGnssSpeedAmongItsFeaturesNamingTheFeatureAndModel) {
  const testing::ScratchDir dir("detect-gnss-speed-feature");
  const auto model = write_model(dir, {"can_speed_mps", "gnss_speed_mps"});
  EXPECT_THAT([&] { run_detect_with(model, "[detect]\n"); },
              ThrowsMessage<ConfigError>(
                  HasSubstr(fmt::format("m.toml: label.features: model {} has gnss_speed_mps among "
                                        "its features, which the spoofer controls",
                                        model.string()))));
}

TEST(DetectModelCheck, RefusesScalePredictionOnAModelWithDtAmongItsFeaturesNamingTheKey) {
  const testing::ScratchDir dir("detect-gap-policy-dt");
  const auto model = write_model(dir, kWithDt);
  EXPECT_THAT([&] { run_detect_with(model, "[detect]\ngap_policy = \"scale_prediction\"\n"); },
              ThrowsMessage<ConfigError>(
                  HasSubstr("m.toml: detect.gap_policy (line 2): \"scale_prediction\" contradicts model")));
}

}  // namespace
}  // namespace gnssguard
