#include "csv/generation_csv.hpp"

#include <nlohmann/json.hpp>

namespace ala {
namespace {

std::string real(double x) { return nlohmann::json(x).dump(); }
std::string age(double x) { return age_to_json(x).dump(); }

}  // namespace

std::string generation_csv_header(bool tests) {
  std::string h = "run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms";
  if (tests) h += ",test_mean,test_survived";
  return h + "\r\n";
}

std::string generation_csv_row(const GenerationStats& s, bool tests) {
  std::string row = std::to_string(s.run) + ',' + std::to_string(s.generation) + ',' + age(s.best) +
                    ',' + real(s.mean) + ',' + age(s.min) + ',' + age(s.median) + ',' +
                    real(s.std) + ',' + std::to_string(s.solved) + ',' +
                    std::to_string(s.agent_steps) + ',' + real(s.elapsed_ms);
  if (tests) {
    row += ',' + (s.test_mean ? real(*s.test_mean) : std::string());
    row += ',' + (s.test_survived ? real(*s.test_survived) : std::string());
  }
  return row + "\r\n";
}

}  // namespace ala
