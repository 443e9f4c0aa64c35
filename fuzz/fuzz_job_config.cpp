// Fuzzes the job configuration (parse_job_config), as `alad train` reads it from a file and the
// API from a request body: JSON text, then every rule of SPEC sections 1-6 and 9. What it
// accepts must print back (job_config_to_json) to a configuration that reads back the same, and
// must have a checkpoint size.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/run/run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return 0;
  ala::JobConfig c;
  try {
    c = ala::parse_job_config(j);
  } catch (const ala::InputError&) {
    return 0;
  }
  (void)ala::Run::checkpoint_size(c);
  (void)ala::lives_per_genome(c);
  const nlohmann::json printed = ala::job_config_to_json(c);
  // The printed form is complete: reading it and printing again changes nothing.
  if (ala::job_config_to_json(ala::parse_job_config(printed)) != printed) std::abort();
  return 0;
}
