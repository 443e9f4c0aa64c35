// GenomeFile is the exchange format of one genome (SPEC section 10): its network, its genes in
// the layout of SPEC section 4, and where it was found: its fitness as an age (the mean age over
// its training lives, a whole number with one life) and, for a job with test worlds, its
// test_mean and test_survived; and what it needs to live again where it was found (SPEC section
// 13): the job's agent (its senses and further variables among it) and its training and test
// worlds, absent from a genome written by hand (the defaults then apply). Genes are written as
// JSON numbers that
// read back as the same double. Reading checks everything and throws InputError naming the field.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ala/config/config.hpp"
#include "ala/network/network_shape.hpp"

namespace ala {

struct GenomeFile {
  NetworkShape network;
  std::vector<double> genes;
  std::optional<double> fitness;
  std::optional<double> test_mean;
  std::optional<double> test_survived;
  std::optional<std::int64_t> job;
  std::optional<int> run;
  std::optional<int> generation;
  // The job it was found in: its agent, worlds and test worlds (the rest of it is not written),
  // with the genome's network. Fields "agent", "worlds", "test_worlds" of the file.
  std::optional<JobConfig> origin;
};

nlohmann::json to_json(const GenomeFile& g);
// Throws InputError, e.g. a genes array whose length does not match the network.
GenomeFile genome_file_from_json(const nlohmann::json& j);

NetworkConfig network_config(const NetworkShape& s);

}  // namespace ala
