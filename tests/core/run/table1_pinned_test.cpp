// The paper's Table 1 job (its runs cut at 300 generations, to keep the test short: runs 0, 1, 7
// and 8 solve before that, the others plateau) gives exactly the outcome it gave before several
// worlds, test worlds and stochastic lives existed: every generation's statistics as JSON
// (elapsed_ms left out) and every run's best genome, hashed, against the hash recorded from the
// implementation of commit f3453c1 (before issue 13). Any change to a default life, to breeding's
// draws or to the statistics' JSON changes the hash.
#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/run/job.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala {
namespace {

struct Hasher : JobObserver {
  std::uint64_t h = 0xcbf29ce484222325ull;
  int generations = 0;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  void on_generation(const GenerationStats& s) override {
    nlohmann::json j = to_json(s);
    j.erase("elapsed_ms");
    // The pin predates whole medians written as integers (issue 26): the values are pinned, in
    // the text they were hashed as then.
    j["median"] = s.median;
    const std::string text = j.dump();
    add(text.data(), text.size());
    ++generations;
  }
};

TEST(table1_pinned, the_default_job_is_bit_identical_to_before) {
  auto c = std::make_shared<JobConfig>();  // every default: Table 1
  c->ga.max_generations = 300;
  std::shared_ptr<const JobConfig> config = c;
  ThreadPool pool(2);
  Job job(config);
  Hasher hasher;
  job.run_to_end(pool, hasher);
  for (const ala::Run& r : job.runs()) {
    const int fitness = r.best().fitness, generation = r.best().generation;
    hasher.add(&fitness, sizeof fitness);
    hasher.add(&generation, sizeof generation);
    hasher.add(r.best().genes.data(), r.best().genes.size() * sizeof(double));
  }
  const std::string canonical = job_config_to_json(*config).dump();
  hasher.add(canonical.data(), canonical.size());
  EXPECT_EQ(hasher.generations, 2157) << hasher.generations;
  EXPECT_EQ(hasher.h, 9992769319607016709ull) << std::hex << hasher.h;
}

}  // namespace
}  // namespace ala
