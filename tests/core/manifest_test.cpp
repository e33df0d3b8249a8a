// Manifest reading: defaults, types, ranges, unknown keys and syntax errors, each named by key and line.
#include "core/manifest.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gnssguard {
namespace {

std::string config_error_text(const std::function<void()>& action) {
  try {
    action();
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ManifestSection, ReturnsDefaultsForAbsentKeys) {
  const Manifest manifest = Manifest::parse("[label]\n", "m.toml");
  ManifestSection section = manifest.section("label");
  EXPECT_EQ(section.integer("train_count", 4500), 4500);
  EXPECT_DOUBLE_EQ(section.number("earth_radius_m", 6371008.8), 6371008.8);
  EXPECT_EQ(section.string("split", "counts"), "counts");
  EXPECT_NO_THROW(section.finish());
}

TEST(ManifestSection, ReadsGivenValuesAndAcceptsIntegersAsNumbers) {
  const Manifest manifest = Manifest::parse(
      "[train]\nlearning_rate = 0.01\nepochs = 100\ngamma = 2\nfeatures = [\"a\", \"b\"]\n", "m.toml");
  ManifestSection section = manifest.section("train");
  EXPECT_DOUBLE_EQ(section.number("learning_rate", 0.1), 0.01);
  EXPECT_EQ(section.integer("epochs", 1), 100);
  EXPECT_DOUBLE_EQ(section.number("gamma", 0.0), 2.0);
  EXPECT_EQ(section.strings("features", {}), (std::vector<std::string>{"a", "b"}));
}

TEST(ManifestSection, UnknownKeyIsAnErrorNamingKeyAndLine) {
  const Manifest manifest =
      Manifest::parse("[label]\nsplit = \"counts\"\ntrain_cuont = 4500\n", "paper.toml");
  ManifestSection section = manifest.section("label");
  section.string("split", "counts");
  EXPECT_EQ(config_error_text([&] { section.finish(); }),
            "paper.toml: label.train_cuont (line 3): unknown key");
}

TEST(ManifestSection, WrongTypeNamesExpectedAndFound) {
  const Manifest manifest = Manifest::parse("[train]\nepochs = \"many\"\n", "m.toml");
  ManifestSection section = manifest.section("train");
  EXPECT_EQ(config_error_text([&] { section.integer("epochs", 100); }),
            "m.toml: train.epochs (line 2): expected an integer, found a string");
}

TEST(ManifestSection, OutOfRangeNamesValueAndBounds) {
  const Manifest manifest = Manifest::parse("[train]\nepochs = 0\n", "m.toml");
  ManifestSection section = manifest.section("train");
  EXPECT_EQ(config_error_text([&] { section.integer("epochs", 100, 1, 100000); }),
            "m.toml: train.epochs (line 2): 0 is outside [1, 100000]");
}

TEST(ManifestSection, StringOutsideAllowedListsTheChoices) {
  const Manifest manifest = Manifest::parse("[ingest]\non_bad_segment = \"ignore\"\n", "m.toml");
  ManifestSection section = manifest.section("ingest");
  EXPECT_EQ(config_error_text([&] {
              section.string("on_bad_segment", "fail", {"fail", "skip"});
            }),
            "m.toml: ingest.on_bad_segment (line 2): \"ignore\" is not one of \"fail\", \"skip\"");
}

TEST(Manifest, SyntaxErrorNamesLineAndColumn) {
  const std::string text = config_error_text([] { Manifest::parse("[label]\nsplit = \n", "bad.toml"); });
  EXPECT_NE(text.find("bad.toml: line 2, column"), std::string::npos) << text;
}

TEST(Manifest, MissingFileIsAConfigErrorNamingIt) {
  EXPECT_EQ(config_error_text([] { Manifest::load("/nonexistent/x.toml"); }),
            "/nonexistent/x.toml: cannot open manifest (no such file)");
}

TEST(ManifestSection, CanonicalTextIgnoresKeyOrderAndComments) {
  const Manifest a = Manifest::parse("[label]\nsplit = \"counts\"\ntrain_count = 10 # c\n", "a.toml");
  const Manifest b = Manifest::parse("[label]\ntrain_count = 10\nsplit = \"counts\"\n", "b.toml");
  EXPECT_EQ(a.section("label").canonical_text(), b.section("label").canonical_text());
  const Manifest c = Manifest::parse("[label]\ntrain_count = 11\nsplit = \"counts\"\n", "c.toml");
  EXPECT_NE(a.section("label").canonical_text(), c.section("label").canonical_text());
}

TEST(ManifestSection, ArrayOfTablesGivesOneSectionEach) {
  const Manifest manifest = Manifest::parse(
      "[attack-inject]\n[[attack-inject.scenario]]\ntype = \"jump\"\n[[attack-inject.scenario]]\ntype = "
      "\"drift\"\n",
      "m.toml");
  ManifestSection section = manifest.section("attack-inject");
  auto scenarios = section.tables("scenario");
  ASSERT_EQ(scenarios.size(), 2u);
  EXPECT_EQ(scenarios[1].string("type", ""), "drift");
  EXPECT_EQ(scenarios[1].key_name("type"), "attack-inject.scenario[1].type (line 5)");
}

}  // namespace
}  // namespace gnssguard
