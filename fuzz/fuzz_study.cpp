// Fuzzes the study definition (parse_study_text), as `alad study` reads it from a file and the
// API from a request body: the JSON text, its variants, grid and compare, and the expansion into
// arms and jobs with their seeds. What it accepts prints back to the same study.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Small limits: the expansion is what is fuzzed, not how long 10000 runs take to list.
  const ala::study::StudyLimits limits{50, 500};
  try {
    const ala::study::Study s = ala::study::parse_study_text(text, limits);
    (void)ala::study::study_plan_to_json(s);
    for (int i = 0; i < int(s.jobs.size()); ++i) (void)ala::study::job_tag(s, i);
    const nlohmann::ordered_json printed = ala::study::study_to_json(s);
    if (ala::study::study_to_json(ala::study::parse_study(printed, limits)) != printed)
      std::abort();
  } catch (const ala::InputError&) {
  }
  return 0;
}
