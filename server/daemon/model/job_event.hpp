// JobEvent is one entry of a job's event log, the one place that knows the events' kinds and
// payloads (docs/api.md, "Events"): the store appends them, the event stream sends them as
// Server-Sent Events. Payloads are compact JSON built here from typed values, so every writer
// produces the same bytes. The id is the log's sequence number, assigned by the store when the
// event is appended; it is the SSE id a client resumes from with Last-Event-ID.
// A generation event carries one GenerationStats record; a store may keep only the record and
// rebuild the event from it with generation_event() (the SQLite store does).
// Plain values and pure functions: thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ala/run/generation_stats.hpp"
#include "daemon/model/status.hpp"

namespace ala::daemon {

enum class EventKind { generation, status, end };

const char* to_string(EventKind k);
std::optional<EventKind> event_kind_from_string(std::string_view s);

struct JobEvent {
  std::int64_t id = 0;  // 0 until the store appends it
  EventKind kind = EventKind::status;
  std::optional<int> run;         // generation events and run status events
  std::optional<int> generation;  // generation events
  std::string data;               // the payload: compact JSON, never a line break
};

// {"job", "status"}: the job changed status.
JobEvent job_status_event(std::int64_t job, Status s);
// {"generation", "job", "run", "status"}: a run changed status after `generation` generations.
JobEvent run_status_event(std::int64_t job, int run, Status s, int generation);
// {"error", "job", "run", "status": "failed"}: a run failed.
JobEvent run_failed_event(std::int64_t job, int run, const std::string& error);
// The generation's statistics (GenerationStats' JSON).
JobEvent generation_event(const GenerationStats& s);
// {"best", "job", "status"}: the job ended; the last event of its log. `best` is the job's best
// fitness as an age (a mean age over a genome's lives; a whole number prints as an integer).
JobEvent end_event(std::int64_t job, Status s, std::optional<double> best);

// One SSE frame: "id: ...\nevent: ...\ndata: ...\n\n".
std::string format_sse(const JobEvent& e);

}  // namespace ala::daemon
