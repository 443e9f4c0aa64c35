#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/random/random.hpp"
#include "ala/run/genome_file.hpp"

namespace ala {
namespace {

using nlohmann::json;

GenomeFile sample_genome() {
  GenomeFile g;
  g.network = NetworkShape::from(NetworkConfig{});
  Random rng(9);
  g.genes.resize(g.network.genome_length());
  for (double& x : g.genes) x = rng.gene();
  // Values that a careless printer would round.
  g.genes[0] = 0.1;
  g.genes[1] = 1.0 / 3.0;
  g.genes[2] = std::numeric_limits<double>::denorm_min();
  g.genes[3] = -std::numeric_limits<double>::max();
  g.genes[4] = std::nextafter(1.0, 2.0);
  g.fitness = 500;
  g.job = 7;
  g.run = 3;
  g.generation = 84;
  return g;
}

TEST(genome_file, genes_round_trip_exactly_through_text) {
  const GenomeFile g = sample_genome();
  const std::string text = to_json(g).dump();
  const GenomeFile back = genome_file_from_json(json::parse(text));
  ASSERT_EQ(back.genes.size(), g.genes.size());
  for (std::size_t i = 0; i < g.genes.size(); ++i)
    EXPECT_EQ(std::memcmp(&back.genes[i], &g.genes[i], sizeof(double)), 0) << "gene " << i;
  EXPECT_EQ(back.network, g.network);
  EXPECT_EQ(back.fitness, 500);
  EXPECT_EQ(back.job, 7);
  EXPECT_EQ(back.run, 3);
  EXPECT_EQ(back.generation, 84);
}

TEST(genome_file, writes_the_spec_layout) {
  const json j = to_json(sample_genome());
  EXPECT_EQ(j["format"], "ala-genome");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["network"]["inputs"], 5);
  EXPECT_EQ(j["network"]["outputs"], 5);
  EXPECT_EQ(j["layout"],
            json::parse(R"(["w_in","w_ctx","b_hidden","w_out","b_out","context_init"])"));
  EXPECT_EQ(j["genes"].size(), 540u);
}

TEST(genome_file, where_it_was_found_may_be_absent) {
  json j = to_json(sample_genome());
  for (const char* k : {"fitness", "job", "run", "generation"}) j.erase(k);
  const GenomeFile g = genome_file_from_json(j);
  EXPECT_FALSE(g.fitness);
  EXPECT_FALSE(g.job);
}

void expect_refused(json j, const std::string& field) {
  try {
    genome_file_from_json(j);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(genome_file, refuses_a_length_that_does_not_match_the_network) {
  json j = to_json(sample_genome());
  j["genes"].erase(j["genes"].size() - 1);
  expect_refused(j, "genes");
  j = to_json(sample_genome());
  j["network"]["hidden"] = 19;
  expect_refused(j, "genes");
}

TEST(genome_file, refuses_bad_fields) {
  const json good = to_json(sample_genome());
  json j = good;
  j["format"] = "other";
  expect_refused(j, "format");
  j = good;
  j["version"] = 2;
  expect_refused(j, "version");
  j = good;
  j["genes"][10] = "x";
  expect_refused(j, "genes[10]");
  j = good;
  j["network"]["activation"] = "step";
  expect_refused(j, "network.activation");
  j = good;
  j["network"]["context"] = 21;
  expect_refused(j, "network.context");
  j = good;
  j["network"]["inputs"] = 4;
  expect_refused(j, "network.inputs");
  j = good;
  j["colour"] = "red";
  expect_refused(j, "colour");
  j = good;
  j.erase("network");
  expect_refused(j, "network");
  expect_refused(json::array(), "genome");
}

}  // namespace
}  // namespace ala
