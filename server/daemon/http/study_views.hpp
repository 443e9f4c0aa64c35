// The JSON views of studies (docs/api.md, docs/studies.md): a study's tag on its jobs, a study
// with its definition, plan, jobs and result, and a page of studies. Built from the store's
// typed values and the study module's own JSON. A study's views are ordered_json: the order of
// its variants fixes their seeds, so the definition must come back in the order it was written
// (submitting it again then gives the same study). Pure functions: thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/store/study_records.hpp"

namespace ala::daemon {

// On a study's job: {"id": study id, "study": name, "variant", "arm", "arm_index", "grid",
// "job", "replicates", "seeds"}.
nlohmann::json study_tag_view(const JobStudyRef& ref);
// {"id", "name", "status", "cancelled", "created_at", "runs_planned", "jobs": [{"id", "job",
// "arm", "variant", "status"}]}, and "tags" and "metadata" when the study has them: what a list
// shows.
nlohmann::ordered_json study_summary_view(const StudySummary& s);
// The summary with "definition" (study_to_json), "plan" (study_plan_to_json) and "result".
nlohmann::ordered_json study_view(const StudySummary& s, const study::StudyResult& result);
// {"studies": [...summaries], "next_before": id or null}
nlohmann::ordered_json study_list_view(const std::vector<StudySummary>& studies, int limit);

}  // namespace ala::daemon
