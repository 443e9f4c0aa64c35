#include "cli/input_files.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

#include "ala/input/input_error.hpp"
#include "cli/usage_error.hpp"

namespace ala::cli {
namespace {

std::string shown_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

}  // namespace

std::string read_file(const std::string& path) {
  std::ostringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
    return text.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot be read");
  text << in.rdbuf();
  return text.str();
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number past a double's
    throw UsageError(shown_name(path) + ": not valid JSON (" + e.what() + ")");
  }
}

JobConfig read_job_config(const std::string& path) {
  return job_config_from_json(read_json(path), path);
}

JobConfig job_config_from_json(const nlohmann::json& j, const std::string& path) {
  try {
    if (!j.is_object()) throw InputError("", "a job configuration must be a JSON object");
    return parse_job_config(j);
  } catch (const InputError& e) {
    throw UsageError(shown_name(path) + ": " + e.what());
  }
}

GenomeFile read_genome(const std::string& path) {
  const nlohmann::json j = read_json(path);
  try {
    return genome_file_from_json(j);
  } catch (const InputError& e) {
    throw UsageError(shown_name(path) + ": " + e.what());
  }
}

}  // namespace ala::cli
