// The study model: parsing and validation (every refusal names its field), expansion into
// tagged jobs, and the seeding rule (no two runs of a study share a seed).
#include "study/study.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "ala/input/input_error.hpp"
#include "ala/random/random.hpp"

namespace ala::study {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

Study parse(const std::string& text, const StudyLimits& limits = {}) {
  return parse_study_text(text, limits);
}

// The field an invalid study is refused with, and the message.
std::pair<std::string, std::string> refusal(const std::string& text,
                                            const StudyLimits& limits = {}) {
  try {
    parse(text, limits);
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {"(accepted)", ""};
}

// Every run's seed, by the core's own rule (run i of a job has the job's seed + i).
std::vector<std::uint64_t> run_seeds(const Study& s) {
  std::vector<std::uint64_t> seeds;
  for (const StudyJob& j : s.jobs)
    for (int r = 0; r < j.config.runs; ++r) seeds.push_back(run_seed(j.config, r));
  return seeds;
}

TEST(StudyParse, AnEmptyStudyIsOneJobOfTenRunsWithTheDefaults) {
  const Study s = parse("{}");
  ASSERT_EQ(s.arms.size(), 1u);
  ASSERT_EQ(s.jobs.size(), 1u);
  EXPECT_EQ(s.arms[0].label, "base");
  EXPECT_EQ(s.jobs[0].config.name, "study/base");
  EXPECT_EQ(s.jobs[0].config.seed, 1u);
  EXPECT_EQ(s.jobs[0].config.runs, 10);
  JobConfig expected;
  expected.name = "study/base";
  EXPECT_EQ(job_config_to_json(s.jobs[0].config), job_config_to_json(expected));
  EXPECT_EQ(s.compare.first, -1);
}

TEST(StudyParse, VariantsAreLaidOverTheBaseInTheirWrittenOrder) {
  const Study s = parse(R"({"name": "topology", "seeds": 4,
      "base": {"ga": {"population": 60}},
      "variants": {"torus": {}, "bounded": {"world": {"topology": "bounded"}},
                   "tiny": {"world": {"layout": ["HE"]}, "agent": {"max_age": 30}}}})");
  ASSERT_EQ(s.arms.size(), 3u);
  EXPECT_EQ(s.arms[0].label, "torus");
  EXPECT_EQ(s.arms[1].label, "bounded");
  EXPECT_EQ(s.arms[2].label, "tiny");
  EXPECT_EQ(s.jobs[0].config.world.topology, Topology::torus);
  EXPECT_EQ(s.jobs[1].config.world.topology, Topology::bounded);
  for (const StudyJob& j : s.jobs) EXPECT_EQ(j.config.ga.population, 60);
  // The layout is the variant's whole array, not a merge with the default's four rows.
  EXPECT_EQ(s.jobs[2].config.world.layout, std::vector<std::string>{"HE"});
  EXPECT_EQ(s.jobs[2].config.agent.max_age, 30);
  EXPECT_EQ(s.jobs[1].config.name, "topology/bounded");
  EXPECT_EQ(s.compare, (std::pair<int, int>{0, 1}));
}

TEST(StudySeeding, ArmsTakeConsecutiveBlocksAndBigArmsSplitIntoJobs) {
  const Study s = parse(R"({"seed": 7, "runs_per_job": 10,
      "variants": {"a": {}, "b": {"ga": {"elitism": 1}}}, "seeds": {"a": 25, "b": 10}})");
  ASSERT_EQ(s.jobs.size(), 4u);
  EXPECT_EQ(s.jobs[0].config.seed, 7u);
  EXPECT_EQ(s.jobs[0].config.runs, 10);
  EXPECT_EQ(s.jobs[1].config.seed, 17u);
  EXPECT_EQ(s.jobs[1].first_replicate, 10);
  EXPECT_EQ(s.jobs[2].config.seed, 27u);
  EXPECT_EQ(s.jobs[2].config.runs, 5);
  EXPECT_EQ(s.jobs[3].config.seed, 32u);
  EXPECT_EQ(s.jobs[3].arm, 1);
  EXPECT_EQ(s.arms[0].first_seed, 7u);
  EXPECT_EQ(s.arms[0].jobs, 3);
  EXPECT_EQ(s.arms[1].first_seed, 32u);
  EXPECT_EQ(s.total_runs(), 35);
}

TEST(StudySeeding, NoTwoRunsOfAStudyShareASeed) {
  // Shapes that would share runs under "one job per variant, same seed" or "seeds 1 apart".
  const char* studies[] = {
      R"({"seeds": 10, "variants": {"a": {}, "b": {}, "c": {}}})",
      R"({"seed": 0, "seeds": 3, "runs_per_job": 1, "variants": {"a": {}, "b": {}}})",
      R"({"seed": 100, "seeds": {"a": 250, "b": 1, "c": 99}, "runs_per_job": 100,
          "variants": {"a": {}, "b": {}, "c": {}}})",
      R"({"seeds": 7, "runs_per_job": 3, "variants": {"x": {}, "y": {"ga": {"elitism": 2}}},
          "grid": {"ga.gene_mutation_probability": [0.01, 0.02, 0.05],
                   "world.topology": ["torus", "bounded"]}})",
  };
  for (const char* text : studies) {
    const Study s = parse(text);
    const auto seeds = run_seeds(s);
    const std::set<std::uint64_t> distinct(seeds.begin(), seeds.end());
    EXPECT_EQ(distinct.size(), seeds.size()) << text;
    EXPECT_EQ(int(seeds.size()), s.total_runs()) << text;
    // And they are exactly seed .. seed + N - 1, replicate r of an arm at first_seed + r.
    EXPECT_EQ(*distinct.begin(), s.seed) << text;
    EXPECT_EQ(*distinct.rbegin(), s.seed + std::uint64_t(seeds.size()) - 1) << text;
    for (const StudyJob& j : s.jobs)
      EXPECT_EQ(j.config.seed,
                s.arms[std::size_t(j.arm)].first_seed + std::uint64_t(j.first_replicate));
    // Distinct seeds give distinct generators: the runs' initial states all differ.
    std::set<Random::State> states;
    for (std::uint64_t seed : seeds) states.insert(Random(seed).state());
    EXPECT_EQ(states.size(), seeds.size()) << text;
  }
}

TEST(StudySeeding, AppendingAVariantKeepsTheEarlierSeeds) {
  const Study two = parse(R"({"seeds": 5, "variants": {"a": {}, "b": {}}})");
  const Study three = parse(R"({"seeds": 5, "variants": {"a": {}, "b": {}, "c": {}}})");
  for (std::size_t j = 0; j < two.jobs.size(); ++j)
    EXPECT_EQ(job_config_to_json(two.jobs[j].config), job_config_to_json(three.jobs[j].config));
}

TEST(StudyGrid, OneArmPerVariantAndGridPointFirstFieldOutermost) {
  const Study s = parse(R"({"seeds": 2, "variants": {"v": {}},
      "grid": {"ga.gene_mutation_probability": [0.01, 0.05],
               "world.topology": ["torus", "bounded"]}})");
  ASSERT_EQ(s.arms.size(), 4u);
  EXPECT_EQ(s.arms[0].label, "v/ga.gene_mutation_probability=0.01,world.topology=torus");
  EXPECT_EQ(s.arms[1].label, "v/ga.gene_mutation_probability=0.01,world.topology=bounded");
  EXPECT_EQ(s.arms[2].label, "v/ga.gene_mutation_probability=0.05,world.topology=torus");
  EXPECT_EQ(s.jobs[1].config.world.topology, Topology::bounded);
  EXPECT_DOUBLE_EQ(s.jobs[2].config.ga.gene_mutation_probability, 0.05);
  EXPECT_EQ(s.jobs[3].config.name,
            "study/v/ga.gene_mutation_probability=0.05,world.topology=bounded");
}

TEST(StudyTags, EachJobCarriesItsStudyVariantAndArm) {
  const Study s = parse(R"({"name": "mut", "seed": 3, "seeds": 4, "runs_per_job": 2,
      "variants": {"d": {}}, "grid": {"ga.gene_mutation_probability": [0.01, 0.05]}})");
  ASSERT_EQ(s.jobs.size(), 4u);
  const ordered_json tag = job_tag(s, 3);
  EXPECT_EQ(tag["study"], "mut");
  EXPECT_EQ(tag["variant"], "d");
  EXPECT_EQ(tag["arm"], "d/ga.gene_mutation_probability=0.05");
  EXPECT_EQ(tag["arm_index"], 1);
  EXPECT_EQ(tag["grid"]["ga.gene_mutation_probability"], 0.05);
  EXPECT_EQ(tag["job"], 3);
  EXPECT_EQ(tag["replicates"], ordered_json({2, 3}));
  EXPECT_EQ(tag["seeds"], ordered_json({9, 10}));
  // The job's own configuration stays an ordinary one: the tag is not in it.
  EXPECT_EQ(job_config_to_json(s.jobs[3].config).size(), job_config_to_json(JobConfig{}).size());
}

// The study's tags first, then the job's own (base, or a variant's in their place) not among
// them; the metadata stays with the study.
TEST(StudyLabels, EveryJobCarriesTheStudysTagsThenItsOwn) {
  const Study s = parse(R"({"tags": ["senses", "v2"], "metadata": {"by": "ana"},
      "base": {"tags": ["v2", "small"], "metadata": {"job": 1}},
      "variants": {"a": {}, "b": {"tags": ["b-only"]}}})");
  ASSERT_EQ(s.jobs.size(), 2u);
  EXPECT_EQ(s.jobs[0].config.tags, (std::vector<std::string>{"senses", "v2", "small"}));
  EXPECT_EQ(s.jobs[1].config.tags, (std::vector<std::string>{"senses", "v2", "b-only"}));
  EXPECT_EQ(s.jobs[0].config.metadata, R"({"job":1})");
  EXPECT_EQ(s.tags, (std::vector<std::string>{"senses", "v2"}));
  EXPECT_EQ(s.metadata, R"({"by":"ana"})");
  const ordered_json j = study_to_json(s);
  EXPECT_EQ(j["tags"], ordered_json({"senses", "v2"}));
  EXPECT_EQ(j["metadata"], ordered_json::parse(R"({"by": "ana"})"));
  const Study again = parse_study(j);
  EXPECT_EQ(study_to_json(again).dump(), j.dump());
  EXPECT_EQ(again.jobs[1].config.tags, s.jobs[1].config.tags);
}

// Absent when not given: an earlier study's definition and its jobs' configurations read as they
// always did.
TEST(StudyLabels, AbsentWhenNotGiven) {
  const Study s = parse(R"({"seeds": 2, "metadata": {}})");
  EXPECT_FALSE(study_to_json(s).contains("tags"));
  EXPECT_FALSE(study_to_json(s).contains("metadata"));
  EXPECT_FALSE(job_config_to_json(s.jobs[0].config).contains("tags"));
  EXPECT_EQ(study_to_json(s).dump(),
            R"({"name":"study","seed":1,"seeds":{"base":2},"runs_per_job":100,"base":{},)"
            R"("variants":{"base":{}}})");
}

// Twenty tags of the study's and twenty of the base's, `shared` of them the same.
std::string labelled_study(int shared) {
  json study_tags = json::array(), base_tags = json::array();
  for (int i = 0; i < 20; ++i) {
    const std::string n = std::to_string(i);
    study_tags.push_back("s" + n);
    base_tags.push_back(i < shared ? "s" + n : "b" + n);
  }
  return json{{"tags", study_tags}, {"base", {{"tags", base_tags}}}}.dump();
}

TEST(StudyLabels, AUnionPastTheLimitIsRefusedNamingTags) {
  EXPECT_EQ(parse(labelled_study(8)).jobs[0].config.tags.size(), 32u);
  const auto [field, message] = refusal(labelled_study(7));
  EXPECT_EQ(field, "tags");
  EXPECT_NE(message.find("33 tags"), std::string::npos) << message;
  EXPECT_NE(message.find("limit of 32"), std::string::npos) << message;
}

TEST(StudyJson, TheNormalisedDefinitionParsesToTheSameStudy) {
  const Study s = parse(R"({"name": "n", "seed": 5, "seeds": {"b": 3, "a": 4},
      "base": {"ga": {"population": 50}},
      "variants": {"b": {"world": {"topology": "bounded"}}, "a": {}},
      "grid": {"ga.elitism": [0, 1]}, "compare": ["a/ga.elitism=1", "b/ga.elitism=0"]})");
  const Study again = parse_study(study_to_json(s));
  ASSERT_EQ(again.jobs.size(), s.jobs.size());
  for (std::size_t j = 0; j < s.jobs.size(); ++j)
    EXPECT_EQ(job_config_to_json(again.jobs[j].config), job_config_to_json(s.jobs[j].config));
  EXPECT_EQ(again.compare, s.compare);
  EXPECT_EQ(s.arms[s.compare.first].label, "a/ga.elitism=1");
  EXPECT_EQ(study_to_json(again).dump(), study_to_json(s).dump());
}

struct BadStudy {
  const char* text;
  const char* field;
  const char* says;  // a piece of the message
};

TEST(StudyValidation, EveryRefusalNamesTheField) {
  const BadStudy cases[] = {
      {R"({"budget": 3})", "budget", "unknown field"},
      {R"({"variants": {"bounded": {"world": {"topolgy": "bounded"}}}})",
       "variants.bounded.world.topolgy", "unknown field"},
      {R"({"variants": {"bounded": {"world": {"topology": "klein"}}}})",
       "variants.bounded.world.topology", "must be one of"},
      {R"({"variants": {"small": {"ga": {"population": 3}}}})", "variants.small.ga.tournament_size",
       "at most ga.population"},
      {R"({"variants": {"a b": {}}})", "variants.a b", "name"},
      {R"({"variants": {"x": 3}})", "variants.x", "must be an object"},
      {R"({"variants": {}})", "variants", "1 to 100"},
      {R"({"variants": {"x": {"runs": 4}}})", "variants.x.runs", "use seeds"},
      {R"({"variants": {"x": {"name": "y"}}})", "variants.x.name", "names its jobs"},
      {R"({"base": {"seed": 4}})", "base.seed", "seeding rule"},
      {R"({"base": {"ga": {"population": 1}}})", "base.ga.population", "between 2 and 100000"},
      {R"({"base": []})", "base", "must be an object"},
      {R"({"seeds": 0})", "seeds", "between 1 and"},
      {R"({"seeds": {"a": 3}, "variants": {"a": {}, "b": {}}})", "seeds.b", "missing"},
      {R"({"seeds": {"a": 3, "c": 2}, "variants": {"a": {}}})", "seeds.c", "not one of"},
      {R"({"grid": {"ga.gene_mutation_probability": [0.01, 2]}})",
       "grid.ga.gene_mutation_probability[1]", "between 0 and 1"},
      {R"({"grid": {"ga.nope": [1]}})", "grid.ga.nope[0]", "unknown field"},
      {R"({"grid": {"ga.elitism": [1, 1]}})", "grid.ga.elitism[1]", "repeats"},
      {R"({"grid": {"ga.elitism": []}})", "grid.ga.elitism", "1 to 100 values"},
      {R"({"grid": {"seed": [1, 2]}})", "grid.seed", "seeding rule"},
      {R"({"grid": {"a": [1], "b": [1], "c": [1]}})", "grid", "one or two"},
      {R"({"grid": {"ga.population": [2, 60], "ga.elitism": [0]}})", "grid.ga.elitism[0]",
       "ga.tournament_size: must be at most ga.population (2)"},
      {R"({"compare": ["base", "other"]})", "compare[1]", "not an arm"},
      {R"({"compare": "base"})", "compare", "two arm names"},
      {R"({"seed": 9007199254740990, "seeds": 5})", "seed", "largest seed"},
      {R"({"seed": -1})", "seed", "between 0 and"},
      {R"({"runs_per_job": 101})", "runs_per_job", "between 1 and 100"},
      {R"({"name": ""})", "name", "1 to 100 characters"},
      {R"([1])", "", "JSON object"},
      {R"({"seeds": )", "", "not valid JSON"},
      // Found by fuzz_study: a number past a double's range escaped as nlohmann's out_of_range.
      {R"(11e308)", "", "not valid JSON"},
      {R"({"seed": 1e400})", "", "not valid JSON"},
      // The study's own labels, by the job configuration's rules.
      {R"({"tags": "a"})", "tags", "list of strings"},
      {R"({"tags": ["a", 3]})", "tags[1]", "must be a string"},
      {R"({"tags": ["two words"]})", "tags[0]", "letters, digits"},
      {R"({"tags": ["a", "a"]})", "tags[1]", "repeats"},
      {R"({"metadata": [1]})", "metadata", "JSON object"},
      {R"({"base": {"tags": [""]}})", "base.tags[0]", "letters, digits"},
  };
  for (const BadStudy& c : cases) {
    const auto [field, message] = refusal(c.text);
    EXPECT_EQ(field, c.field) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.text << " -> " << message;
    if (*c.field) {
      EXPECT_EQ(message.rfind(std::string(c.field) + ": ", 0), 0u) << message;
    }
  }
}

TEST(StudyValidation, AJobNameLongerThanAJobMayHaveIsRefused) {
  const std::string name(100, 'x');
  const auto [field, message] = refusal(R"({"name": ")" + name + R"(", "grid": {"world.layout":
          [["H0000000000000000000", "E0000000000000000000"]],
          "ga.gene_mutation_probability": [0.0123456789012345]}})");
  EXPECT_EQ(field, "grid.ga.gene_mutation_probability");
  EXPECT_NE(message.find("longer than 200 characters"), std::string::npos) << message;
}

TEST(StudyValidation, LimitsOnRunsAndJobs) {
  StudyLimits limits;
  limits.max_runs = 20;
  limits.max_jobs = 3;
  auto [field, message] =
      refusal(R"({"seeds": 7, "variants": {"a": {}, "b": {}, "c": {}}})", limits);
  EXPECT_EQ(field, "seeds");
  EXPECT_NE(message.find("21 runs"), std::string::npos) << message;
  EXPECT_NE(message.find("limit of 20"), std::string::npos) << message;
  std::tie(field, message) =
      refusal(R"({"seeds": 6, "runs_per_job": 2, "variants": {"a": {}, "b": {}}})", limits);
  EXPECT_EQ(field, "runs_per_job");
  EXPECT_NE(message.find("6 jobs"), std::string::npos) << message;
  // A grid multiplies both.
  std::tie(field, message) =
      refusal(R"({"seeds": 5, "grid": {"ga.elitism": [0, 1, 2, 3, 4]}})", limits);
  EXPECT_EQ(field, "seeds");
  EXPECT_NO_THROW(parse(R"({"seeds": 20})", limits));
}

}  // namespace
}  // namespace ala::study
