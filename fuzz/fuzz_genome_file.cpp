// Fuzzes the genome file (genome_file_from_json, SPEC section 10), as `alad evaluate` reads it
// and the API takes it in a body: network, genes, where it was found and its origin job. What it
// accepts prints (to_json) to a file that, read and printed again, reaches a fixed point by the
// second print. (Not the first: a file with an agent but no worlds prints its origin as a list
// of one world, which reads back with that world's start and agent.slip_probability written
// out; the same genome and job, one step short of canonical. docs/testing.md.)
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/run/genome_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    const ala::GenomeFile g = ala::genome_file_from_json(j);
    (void)ala::network_config(g.network);
    const nlohmann::json printed = ala::to_json(ala::genome_file_from_json(ala::to_json(g)));
    if (ala::to_json(ala::genome_file_from_json(printed)) != printed) std::abort();
  } catch (const ala::InputError&) {
  }
  return 0;
}
