// Fuzzes the world lists of a job configuration: `worlds` and `test_worlds`, whose entries are
// world objects (layout, start, variables) or generator entries ({"generate": {...}, ...},
// expanded in order, resample_every). The input is the JSON of one list; the harness puts
// it under one of those members of an otherwise default job, so that the fuzzer spends its
// time on the lists.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool test = data[0] & 1;  // the list as test_worlds (beside one plain world) or worlds
  nlohmann::json list = nlohmann::json::parse(data + 1, data + size, nullptr, false);
  if (list.is_discarded()) return 0;
  nlohmann::json job = nlohmann::json::object();
  job[test ? "test_worlds" : "worlds"] = std::move(list);
  // Bit 1: senses that see further (smell); bit 2: a variable "water" on W cells, which layouts
  // and generators may then place.
  if (data[0] & 2) job["agent"]["senses"] = {"cell", "neighbours", "smell"};
  if (data[0] & 4)
    job["agent"]["variables"] = nlohmann::json::array(
        {nlohmann::json{{"name", "water"}, {"cell", "W"}, {"initial", 1}, {"max", 1}}});
  try {
    const ala::JobConfig c = ala::parse_job_config(job);
    const nlohmann::json printed = ala::job_config_to_json(c);
    if (ala::job_config_to_json(ala::parse_job_config(printed)) != printed) std::abort();
  } catch (const ala::InputError&) {
  }
  return 0;
}
