// The command line's input files: a job configuration and a genome file, read and checked.
// Every failure is a UsageError whose message starts with the file's name.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/run/genome_file.hpp"

namespace ala::cli {

// Reads a whole file; "-" reads standard input.
std::string read_file(const std::string& path);
nlohmann::json read_json(const std::string& path);
JobConfig read_job_config(const std::string& path);
// A job configuration already read from `path` (read_json), checked, the errors naming `path`:
// for standard input, which can be read only once.
JobConfig job_config_from_json(const nlohmann::json& j, const std::string& path);
GenomeFile read_genome(const std::string& path);

}  // namespace ala::cli
