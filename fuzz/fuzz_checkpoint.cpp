// Fuzzes Run::restore(), the reader of a run's checkpoint as the store hands it back after a
// restart (checkpoint.cpp: header, population, best genome, an optimiser's state). The first
// byte picks the job (its bits 0-1: the paper's GA, ga_plus, cma_es or snes, so that each
// optimiser's load() is reached) and whether the harness rewrites the checksum (bit 2), without
// which the fuzzer would hardly get past it. A checkpoint that restores must restore again from
// what the restored run writes, to the same bytes.
//
// ALA_FUZZ_WRITE_SEEDS=DIR writes a fresh checkpoint of each job into DIR and exits: how
// corpus/checkpoint/ was made.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/run/run.hpp"

namespace {

std::shared_ptr<const ala::JobConfig> job(int kind) {
  static const char* const kinds[] = {"ga", "ga_plus", "cma_es", "snes"};
  nlohmann::json j = {{"runs", 1},
                      {"seed", 7},
                      {"network", {{"hidden", 2}, {"context", 2}}},
                      {"ga", {{"population", 6}, {"max_generations", 3}}}};
  if (kind != 0) j["optimiser"] = {{"kind", kinds[kind]}};
  return std::make_shared<const ala::JobConfig>(ala::parse_job_config(j));
}

const std::shared_ptr<const ala::JobConfig>& jobs(int kind) {
  static const std::shared_ptr<const ala::JobConfig> all[] = {job(0), job(1), job(2), job(3)};
  return all[kind];
}

// checkpoint.cpp's checksum: FNV-1a over every byte before it.
std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("ALA_FUZZ_WRITE_SEEDS")) {
    for (int kind = 0; kind < 4; ++kind) {
      const std::vector<std::uint8_t> bytes = ala::Run(jobs(kind), 0).checkpoint();
      std::ofstream out(std::string(dir) + "/fresh-" + std::to_string(kind), std::ios::binary);
      out.put(char(kind | 4));
      out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& config = jobs(data[0] & 3);
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if ((data[0] & 4) && bytes.size() >= sizeof(std::uint64_t)) {
    const std::uint64_t h = fnv1a(bytes.data(), bytes.size() - sizeof h);
    std::memcpy(bytes.data() + bytes.size() - sizeof h, &h, sizeof h);
  }
  try {
    const ala::Run run = ala::Run::restore(config, 0, bytes);
    const std::vector<std::uint8_t> written = run.checkpoint();
    if (written.size() != ala::Run::checkpoint_size(*config) &&
        config->optimiser.kind == ala::OptimiserKind::ga)
      std::abort();
    if (ala::Run::restore(config, 0, written).checkpoint() != written) std::abort();
  } catch (const ala::InputError&) {
  }
  return 0;
}
