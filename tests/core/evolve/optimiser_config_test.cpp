// The optional `optimiser` section: defaults per kind, the round trip, and one refusal per
// rule, each naming the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"

namespace ala {
namespace {

using nlohmann::json;

TEST(optimiser_config, absent_is_the_papers_ga_and_is_not_written_back) {
  const JobConfig c = parse_job_config(json::object());
  EXPECT_EQ(c.optimiser.kind, OptimiserKind::ga);
  EXPECT_FALSE(job_config_to_json(c).contains("optimiser"));
  const JobConfig same = parse_job_config(json::parse(R"({"optimiser": {"kind": "ga"}})"));
  EXPECT_EQ(job_config_to_json(same), job_config_to_json(c));
  EXPECT_EQ(population_size(c), 500u);
}

TEST(optimiser_config, defaults_of_each_kind) {
  auto parse = [](const char* o) {
    return parse_job_config(json::parse(std::string(R"({"optimiser": )") + o + "}"));
  };
  const JobConfig plus = parse(R"({"kind": "ga_plus"})");
  EXPECT_EQ(plus.optimiser.mutation, MutationKind::gaussian);
  EXPECT_EQ(plus.optimiser.sigma, 0.5);
  EXPECT_EQ(population_size(plus), 500u);
  for (const char* kind : {"cma_es", "sep_cma_es", "snes"}) {
    const JobConfig es = parse((std::string(R"({"kind": ")") + kind + "\"}").c_str());
    EXPECT_EQ(es.optimiser.population, 22) << kind;  // 4 + floor(3 ln 540)
    EXPECT_EQ(es.optimiser.sigma, 0.5) << kind;
    EXPECT_EQ(population_size(es), 22u) << kind;
  }
}

TEST(optimiser_config, round_trips) {
  for (const char* o :
       {R"({"kind": "ga_plus", "mutation": "replace"})", R"({"kind": "ga_plus", "sigma": 0.05})",
        R"({"kind": "cma_es", "population": 40, "sigma": 0.25})", R"({"kind": "sep_cma_es"})",
        R"({"kind": "snes", "sigma": 1})"}) {
    const json full = job_config_to_json(
        parse_job_config(json::parse(std::string(R"({"optimiser": )") + o + "}")));
    ASSERT_TRUE(full.contains("optimiser")) << o;
    EXPECT_EQ(job_config_to_json(parse_job_config(full)), full) << o;
  }
  const json es =
      job_config_to_json(parse_job_config(json::parse(R"({"optimiser": {"kind": "snes"}})")));
  EXPECT_EQ(es["optimiser"], json::parse(R"({"kind": "snes", "population": 22, "sigma": 0.5})"));
}

struct Refusal {
  const char* name;
  const char* body;
  const char* field;
};

constexpr Refusal kRefusals[] = {
    {"not_an_object", R"({"optimiser": "cma_es"})", "optimiser"},
    {"unknown_kind", R"({"optimiser": {"kind": "pso"}})", "optimiser.kind"},
    {"kind_not_a_string", R"({"optimiser": {"kind": 1}})", "optimiser.kind"},
    {"unknown_field", R"({"optimiser": {"kind": "snes", "eta": 1}})", "optimiser.eta"},
    {"field_of_the_paper_ga", R"({"optimiser": {"sigma": 0.1}})", "optimiser.sigma"},
    {"population_of_ga_plus", R"({"optimiser": {"kind": "ga_plus", "population": 10}})",
     "optimiser.population"},
    {"mutation_of_cma_es", R"({"optimiser": {"kind": "cma_es", "mutation": "replace"}})",
     "optimiser.mutation"},
    {"unknown_mutation", R"({"optimiser": {"kind": "ga_plus", "mutation": "flip"}})",
     "optimiser.mutation"},
    {"sigma_with_replace",
     R"({"optimiser": {"kind": "ga_plus", "mutation": "replace", "sigma": 1}})", "optimiser.sigma"},
    {"sigma_zero", R"({"optimiser": {"kind": "snes", "sigma": 0}})", "optimiser.sigma"},
    {"sigma_not_a_number", R"({"optimiser": {"kind": "snes", "sigma": "big"}})", "optimiser.sigma"},
    {"population_too_small", R"({"optimiser": {"kind": "cma_es", "population": 3}})",
     "optimiser.population"},
    {"population_not_an_integer", R"({"optimiser": {"kind": "snes", "population": 30.5}})",
     "optimiser.population"},
    {"cma_es_too_many_genes",
     R"({"network": {"hidden": 60, "context": 60}, "optimiser": {"kind": "cma_es"}})",
     "optimiser.kind"},
    {"memory_bound", R"({"runs": 100, "optimiser": {"kind": "snes", "population": 100000}})",
     "optimiser.population"},
};

class optimiser_config_refusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(optimiser_config_refusal, names_the_field) {
  const Refusal& r = GetParam();
  try {
    parse_job_config(json::parse(r.body));
    FAIL() << "accepted " << r.body;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), r.field) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(every_rule, optimiser_config_refusal, ::testing::ValuesIn(kRefusals),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(optimiser_config_messages, name_the_value_received) {
  try {
    parse_job_config(json::parse(R"({"optimiser": {"kind": "snes", "sigma": -2}})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "optimiser.sigma: must be a number greater than 0 and at most 1000000 (got -2)");
  }
  try {
    parse_job_config(json::parse(R"({"optimiser": {"kind": "pso"}})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "optimiser.kind: must be one of \"ga\", \"ga_plus\", \"cma_es\", "
                 "\"sep_cma_es\", \"snes\" (got \"pso\")");
  }
}

}  // namespace
}  // namespace ala
