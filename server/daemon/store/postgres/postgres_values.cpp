#include "daemon/store/postgres/postgres_values.hpp"

#include <charconv>
#include <cstring>
#include <stdexcept>

namespace ala::daemon::pg {

std::string text(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}
std::string text(std::int64_t v) { return std::to_string(v); }
std::string text(int v) { return std::to_string(v); }

double real(const pqxx::field& f) {
  double v = 0;
  const char* s = f.c_str();
  const auto [end, ec] = std::from_chars(s, s + std::strlen(s), v);
  if (ec != std::errc())
    throw std::runtime_error(std::string("not a number in the database: ") + s);
  return v;
}
std::optional<double> opt_real(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return real(f);
}
std::optional<std::string> opt_text(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return f.as<std::string>();
}
std::optional<std::int64_t> opt_int64(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return f.as<std::int64_t>();
}

Status status_field(const pqxx::field& f) {
  auto status = status_from_string(f.c_str());
  if (!status)
    throw std::runtime_error(std::string("unknown status in the database: ") + f.c_str());
  return *status;
}

pqxx::binarystring bytes(std::span<const std::uint8_t> data) {
  return pqxx::binarystring(data.data(), data.size());
}

std::vector<std::uint8_t> bytes_from(const pqxx::field& f) {
  const pqxx::binarystring b(f);
  return std::vector<std::uint8_t>(b.data(), b.data() + b.size());
}

pqxx::binarystring genes_bytes(const std::vector<double>& genes) {
  return pqxx::binarystring(genes.data(), genes.size() * sizeof(double));
}

std::vector<double> genes_from(const pqxx::field& f) {
  const pqxx::binarystring b(f);
  std::vector<double> genes(b.size() / sizeof(double));
  if (!genes.empty()) std::memcpy(genes.data(), b.data(), genes.size() * sizeof(double));
  return genes;
}

namespace {

template <class T>
std::string array_literal(std::span<const T> values) {
  std::string s = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(values[i]);
  }
  s += '}';
  return s;
}

}  // namespace

std::string int_array(std::span<const int> values) { return array_literal(values); }
std::string int_array(std::span<const std::int64_t> values) { return array_literal(values); }

GenerationStats stats_from(const pqxx::row& row, int first) {
  GenerationStats g;
  g.run = row[first].as<int>();
  g.generation = row[first + 1].as<int>();
  g.best = real(row[first + 2]);
  g.mean = real(row[first + 3]);
  g.min = real(row[first + 4]);
  g.median = real(row[first + 5]);
  g.std = real(row[first + 6]);
  g.solved = row[first + 7].as<int>();
  g.agent_steps = std::uint64_t(row[first + 8].as<std::int64_t>());
  g.elapsed_ms = real(row[first + 9]);
  g.test_mean = opt_real(row[first + 10]);
  g.test_survived = opt_real(row[first + 11]);
  return g;
}

}  // namespace ala::daemon::pg
