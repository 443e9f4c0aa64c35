#include "daemon/model/job_event.hpp"

#include <nlohmann/json.hpp>

namespace ala::daemon {
namespace {

constexpr const char* kKindNames[] = {"generation", "status", "end"};

JobEvent make(EventKind kind, std::optional<int> run, std::optional<int> generation,
              const nlohmann::json& payload) {
  return JobEvent{0, kind, run, generation, payload.dump()};
}

}  // namespace

const char* to_string(EventKind k) { return kKindNames[int(k)]; }

std::optional<EventKind> event_kind_from_string(std::string_view s) {
  for (int i = 0; i < 3; ++i)
    if (s == kKindNames[i]) return EventKind(i);
  return std::nullopt;
}

JobEvent job_status_event(std::int64_t job, Status s) {
  return make(EventKind::status, std::nullopt, std::nullopt,
              {{"job", job}, {"status", to_string(s)}});
}

JobEvent run_status_event(std::int64_t job, int run, Status s, int generation) {
  return make(EventKind::status, run, std::nullopt,
              {{"job", job}, {"run", run}, {"status", to_string(s)}, {"generation", generation}});
}

JobEvent run_failed_event(std::int64_t job, int run, const std::string& error) {
  return make(
      EventKind::status, run, std::nullopt,
      {{"job", job}, {"run", run}, {"status", to_string(Status::failed)}, {"error", error}});
}

JobEvent generation_event(const GenerationStats& s) {
  return make(EventKind::generation, s.run, s.generation, to_json(s));
}

JobEvent end_event(std::int64_t job, Status s, std::optional<double> best) {
  nlohmann::json payload = {{"job", job}, {"status", to_string(s)}, {"best", nullptr}};
  if (best) payload["best"] = age_to_json(*best);
  return make(EventKind::end, std::nullopt, std::nullopt, payload);
}

std::string format_sse(const JobEvent& e) {
  std::string frame;
  frame.reserve(e.data.size() + 48);
  frame += "id: ";
  frame += std::to_string(e.id);
  frame += "\nevent: ";
  frame += to_string(e.kind);
  frame += "\ndata: ";
  frame += e.data;  // compact JSON: never a line break
  frame += "\n\n";
  return frame;
}

}  // namespace ala::daemon
