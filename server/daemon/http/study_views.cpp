#include "daemon/http/study_views.hpp"

namespace ala::daemon {

using nlohmann::json;
using nlohmann::ordered_json;

json study_tag_view(const JobStudyRef& ref) {
  json tag = study::job_tag(*ref.study, ref.job);
  tag["id"] = ref.id;
  return tag;
}

ordered_json study_summary_view(const StudySummary& s) {
  ordered_json jobs = ordered_json::array();
  for (const StudyJobState& j : s.jobs) {
    const study::Arm& arm = s.study->arms[std::size_t(s.study->jobs[std::size_t(j.job)].arm)];
    jobs.push_back({{"id", j.job_id},
                    {"job", j.job},
                    {"arm", arm.label},
                    {"variant", s.study->variants[std::size_t(arm.variant)].name},
                    {"status", to_string(j.status)}});
  }
  ordered_json view = {{"id", s.id},
                       {"name", s.name},
                       {"status", to_string(study_status(s))},
                       {"cancelled", s.cancelled},
                       {"created_at", s.created_at},
                       {"runs_planned", s.study->total_runs()},
                       {"jobs", std::move(jobs)}};
  // Absent when the study has none, as in its definition.
  if (!s.study->tags.empty()) view["tags"] = s.study->tags;
  if (!s.study->metadata.empty()) view["metadata"] = ordered_json::parse(s.study->metadata);
  return view;
}

ordered_json study_view(const StudySummary& s, const study::StudyResult& result) {
  ordered_json view = study_summary_view(s);
  view["definition"] = study::study_to_json(*s.study);
  view["plan"] = study::study_plan_to_json(*s.study);
  view["result"] = study::to_json(result);
  return view;
}

ordered_json study_list_view(const std::vector<StudySummary>& studies, int limit) {
  ordered_json list = ordered_json::array();
  for (const StudySummary& s : studies) list.push_back(study_summary_view(s));
  ordered_json next = nullptr;
  if (int(studies.size()) == limit && !studies.empty()) next = studies.back().id;
  return {{"studies", std::move(list)}, {"next_before", next}};
}

}  // namespace ala::daemon
