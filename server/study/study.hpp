// A Study asks one question of many runs: a base job configuration, named variants laid over it
// (config_merge.hpp: objects merge, arrays and other values replace), an optional grid of values
// for one or two fields, and a number of seeds (runs) per variant. Each variant at each grid
// point is an *arm*: its runs are the samples of one solve rate. The study's plan is a list of
// ordinary jobs (SPEC section 9), each tagged with the study and its arm.
//
// parse_study() checks everything before anything runs: unknown fields, every arm's merged job
// through ala::parse_job_config, the limits on jobs and runs. Every refusal is an InputError
// naming the study field, e.g. "variants.bounded.world.topology: must be one of ...".
// `tags` and `metadata` are checked by the job configuration's rules (labels.hpp), and are absent
// from study_to_json() when not given, so an earlier study's definition reads as it always did.
//
// Seeding rule: no two runs of a study share a random stream. The arms take consecutive blocks
// of run seeds in their order (variants as written, then grid points with the first grid field
// outermost), so the study's N runs have the seeds seed, seed + 1, ..., seed + N - 1, each
// exactly once. An arm with more seeds than runs_per_job is split into jobs of runs_per_job
// runs (the last may be smaller); job j of an arm has the job seed first_seed + j * runs_per_job,
// and the core's rule (run i of a job has seed + i) then gives replicate r of the arm the seed
// first_seed + r. Appending a variant keeps every earlier run's seed; inserting one shifts the
// later arms.
//
// Plain values: safe to share between threads once built.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"

namespace ala::study {

struct StudyLimits {
  int max_jobs = 1000;
  int max_runs = 10000;
};

struct Variant {
  std::string name;
  nlohmann::json patch;  // a partial job configuration
  int seeds = 0;         // runs of each of its arms
};

struct GridField {
  std::string path;  // dotted, e.g. "ga.gene_mutation_probability"
  std::vector<nlohmann::json> values;
};

struct Arm {
  std::string label;  // "bounded", or "bounded/ga.gene_mutation_probability=0.01"
  int variant = 0;    // index in Study::variants
  std::vector<nlohmann::json> grid_values;  // one per grid field
  int seeds = 0;
  std::uint64_t first_seed = 0;  // its runs have the seeds first_seed .. first_seed + seeds - 1
  int first_job = 0;             // its jobs are first_job .. first_job + jobs - 1
  int jobs = 0;
};

struct StudyJob {
  int arm = 0;
  int first_replicate = 0;  // the replicate of the arm that is this job's run 0
  JobConfig config;         // named "<study>/<arm label>"; seed and runs set by the rule above
};

struct Study {
  std::string name = "study";
  // The study's own labels (ala/config/labels.hpp): tags to find it by, and a small JSON object
  // (compact; empty: none). Every job of the study carries the study's tags first, then its own
  // (from the base and the variant) not among them; at most kMaxTags in all. The metadata stays
  // with the study.
  std::vector<std::string> tags;
  std::string metadata;
  std::uint64_t seed = 1;
  int runs_per_job = 100;
  nlohmann::json base = nlohmann::json::object();
  std::vector<Variant> variants;
  std::vector<GridField> grid;
  std::pair<int, int> compare{-1, -1};  // the arms of the verdict; -1 when there is one arm
  std::vector<Arm> arms;
  std::vector<StudyJob> jobs;

  int total_runs() const;
  // The arm with this label, or -1.
  int find_arm(const std::string& label) const;
};

// Throws InputError naming the field. `j` must be the study object; ordered_json keeps the
// variants in the order they were written (their order fixes their seeds).
Study parse_study(const nlohmann::ordered_json& j, const StudyLimits& limits = {});
// The same from JSON text; a syntax error is an InputError with an empty field.
Study parse_study_text(const std::string& text, const StudyLimits& limits = {});

// The definition with defaults filled in; parse_study(study_to_json(s)) gives the same study.
nlohmann::ordered_json study_to_json(const Study& s);
// Arms and jobs with their seeds, for people and for the daemon's listing.
nlohmann::ordered_json study_plan_to_json(const Study& s);
// The tag job `job` carries: study name, variant, arm label and index, grid values, job index,
// replicates and seeds. REQUIRES: 0 <= job < jobs.size().
nlohmann::ordered_json job_tag(const Study& s, int job);

}  // namespace ala::study
