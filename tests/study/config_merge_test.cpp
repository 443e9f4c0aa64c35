// Laying a variant over the base: objects merge, arrays and other values replace.
#include "study/config_merge.hpp"

#include <gtest/gtest.h>

#include "ala/input/input_error.hpp"

namespace ala::study {
namespace {

using nlohmann::json;

TEST(MergeConfig, ObjectsMergeMemberByMember) {
  const json base = {{"ga", {{"population", 60}, {"elitism", 1}}}, {"runs", 3}};
  const json patch = {{"ga", {{"population", 80}}}, {"world", {{"topology", "bounded"}}}};
  EXPECT_EQ(merge_config(base, patch), (json{{"ga", {{"population", 80}, {"elitism", 1}}},
                                             {"runs", 3},
                                             {"world", {{"topology", "bounded"}}}}));
}

TEST(MergeConfig, ArraysAreReplacedNotMerged) {
  const json base = {{"world", {{"layout", {"H000", "0000", "000E", "0E00"}}}}};
  const json patch = {{"world", {{"layout", {"HE"}}}}};
  EXPECT_EQ(merge_config(base, patch)["world"]["layout"], json({"HE"}));
}

TEST(MergeConfig, AScalarReplacesAnObjectAndTheOtherWayRound) {
  EXPECT_EQ(merge_config(json{{"ga", {{"population", 60}}}}, json{{"ga", 3}}), (json{{"ga", 3}}));
  EXPECT_EQ(merge_config(json{{"ga", 3}}, json{{"ga", {{"population", 60}}}}),
            (json{{"ga", {{"population", 60}}}}));
}

TEST(SetField, CreatesTheObjectsOnTheWay) {
  json j = {{"ga", {{"population", 60}}}};
  set_field(j, "ga.gene_mutation_probability", 0.05, "grid.x");
  set_field(j, "world.topology", "bounded", "grid.y");
  EXPECT_EQ(j, (json{{"ga", {{"population", 60}, {"gene_mutation_probability", 0.05}}},
                     {"world", {{"topology", "bounded"}}}}));
}

TEST(SetField, RefusesEmptySegmentsAndNonObjects) {
  json j = {{"ga", 3}};
  try {
    set_field(j, "ga.population", 60, "grid.ga.population");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "grid.ga.population");
  }
  EXPECT_THROW(set_field(j, "ga..population", 60, "grid.ga..population"), InputError);
  EXPECT_THROW(set_field(j, "", 60, "grid."), InputError);
}

}  // namespace
}  // namespace ala::study
