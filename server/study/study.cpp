// Parsing, validation and expansion of a study: every rule of docs/studies.md in one place.
#include "study/study.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "ala/input/json_fields.hpp"
#include "study/config_merge.hpp"

namespace ala::study {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr int kMaxVariants = 100;
constexpr int kMaxGridFields = 2;
constexpr int kMaxGridValues = 100;
constexpr int kMaxSeedsPerVariant = 100000;
constexpr std::size_t kMaxStudyName = 100;
constexpr std::size_t kMaxVariantName = 40;
constexpr std::size_t kMaxJobName = 200;  // parse_job_config's limit on `name`

// Fields of a job configuration that the study sets itself, with what to use instead.
constexpr std::pair<const char*, const char*> kStudyOwned[] = {
    {"name", "the study names its jobs \"<study>/<arm>\""},
    {"seed", "set by the study's seeding rule (use the study's seed)"},
    {"runs", "set by the study (use seeds)"}};

using input::fail;
using input::shown;

// Re-raises a job configuration's error under the study field it came from.
[[noreturn]] void fail_within(const std::string& prefix, const InputError& e) {
  std::string message = e.what();
  if (!e.field().empty() && message.rfind(e.field() + ": ", 0) == 0)
    message = message.substr(e.field().size() + 2);
  fail(e.field().empty() ? prefix : prefix + "." + e.field(), message);
}

void refuse_study_owned(const json& patch, const std::string& prefix) {
  for (const auto& [key, why] : kStudyOwned)
    if (patch.contains(key)) fail(prefix + "." + key, why);
}

std::string grid_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string arm_label(const Study& s, int variant, const std::vector<json>& values) {
  std::string label = s.variants[std::size_t(variant)].name;
  for (std::size_t f = 0; f < values.size(); ++f)
    label += (f == 0 ? "/" : ",") + s.grid[f].path + "=" + grid_text(values[f]);
  return label;
}

// The arm's job configuration as JSON, before the study's own fields are set.
json arm_config(const Study& s, int variant, const std::vector<json>& values) {
  json j = merge_config(s.base, s.variants[std::size_t(variant)].patch);
  for (std::size_t f = 0; f < values.size(); ++f)
    set_field(j, s.grid[f].path, values[f], "grid." + s.grid[f].path);
  return j;
}

JobConfig parse_with_study_fields(json j, const std::string& name, std::uint64_t seed, int runs) {
  j["name"] = name;
  j["seed"] = seed;
  j["runs"] = runs;
  return parse_job_config(j);
}

std::string text_field(const ordered_json& j, const char* key, std::string value, std::size_t max) {
  if (auto it = j.find(key); it != j.end()) {
    if (!it->is_string() || it->get<std::string>().empty() || it->get<std::string>().size() > max)
      fail(key, "must be a string of 1 to " + std::to_string(max) + " characters (got " +
                    shown(*it) + ")");
    value = it->get<std::string>();
  }
  return value;
}

long long integer_field(const ordered_json& v, const std::string& field, long long lo,
                        long long hi) {
  if (!v.is_number_integer() ||
      (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(hi)) ||
      v.get<long long>() < lo || v.get<long long>() > hi)
    fail(field, "must be an integer between " + std::to_string(lo) + " and " + std::to_string(hi) +
                    " (got " + shown(v) + ")");
  return v.get<long long>();
}

bool valid_variant_name(const std::string& n) {
  if (n.empty() || n.size() > kMaxVariantName) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

void parse_variants(const ordered_json& j, Study& s) {
  auto it = j.find("variants");
  if (it == j.end()) {
    s.variants.push_back({"base", json::object(), 0});
    return;
  }
  if (!it->is_object() || it->empty() || it->size() > kMaxVariants)
    fail("variants", "must be an object of 1 to " + std::to_string(kMaxVariants) +
                         " named partial job configurations (got " + shown(*it) + ")");
  for (const auto& [name, patch] : it->items()) {
    const std::string field = "variants." + name;
    if (!valid_variant_name(name))
      fail(field, "a variant's name must be 1 to " + std::to_string(kMaxVariantName) +
                      " letters, digits, '-', '_' or '.'");
    if (!patch.is_object())
      fail(field, "must be an object: a partial job configuration (got " + shown(patch) + ")");
    const json p(patch);
    refuse_study_owned(p, field);
    s.variants.push_back({name, p, 0});
  }
}

void parse_seeds(const ordered_json& j, Study& s) {
  auto it = j.find("seeds");
  if (it == j.end()) {
    for (auto& v : s.variants) v.seeds = 10;
    return;
  }
  if (!it->is_object()) {
    const int n = int(integer_field(*it, "seeds", 1, kMaxSeedsPerVariant));
    for (auto& v : s.variants) v.seeds = n;
    return;
  }
  for (const auto& [name, n] : it->items()) {
    bool known = false;
    for (auto& v : s.variants)
      if (v.name == name) {
        v.seeds = int(integer_field(n, "seeds." + name, 1, kMaxSeedsPerVariant));
        known = true;
      }
    if (!known) fail("seeds." + name, "is not one of the study's variants");
  }
  for (const auto& v : s.variants)
    if (v.seeds == 0)
      fail("seeds." + v.name, "missing: with seeds given per variant, every variant needs one");
}

void parse_grid(const ordered_json& j, Study& s) {
  auto it = j.find("grid");
  if (it == j.end()) return;
  if (!it->is_object() || it->empty() || it->size() > kMaxGridFields)
    fail("grid",
         "must be an object of one or two dotted field paths, each with an array of "
         "values (got " +
             shown(*it) + ")");
  for (const auto& [path, values] : it->items()) {
    const std::string field = "grid." + path;
    const std::string first = path.substr(0, path.find('.'));
    for (const auto& [key, why] : kStudyOwned)
      if (first == key) fail(field, why);
    if (!values.is_array() || values.empty() || values.size() > kMaxGridValues)
      fail(field, "must be an array of 1 to " + std::to_string(kMaxGridValues) + " values (got " +
                      shown(values) + ")");
    GridField g{path, {}};
    for (std::size_t i = 0; i < values.size(); ++i) {
      const json v(values[i]);
      for (const json& earlier : g.values)
        if (earlier == v)
          fail(field + "[" + std::to_string(i) + "]", "repeats the value " + v.dump());
      g.values.push_back(v);
    }
    s.grid.push_back(std::move(g));
  }
}

// Grid points in row-major order, the first field outermost.
std::vector<std::vector<json>> grid_points(const Study& s) {
  std::vector<std::vector<json>> points{{}};
  for (const GridField& g : s.grid) {
    std::vector<std::vector<json>> next;
    for (const auto& p : points)
      for (const json& v : g.values) {
        next.push_back(p);
        next.back().push_back(v);
      }
    points = std::move(next);
  }
  return points;
}

void check_limits(const Study& s, const StudyLimits& limits) {
  std::size_t points = 1;
  for (const GridField& g : s.grid) points *= g.values.size();
  long long runs = 0, jobs = 0;
  for (const Variant& v : s.variants) {
    runs += (long long)points * v.seeds;
    jobs += (long long)points * ((v.seeds + s.runs_per_job - 1) / s.runs_per_job);
  }
  const std::string shape = std::to_string(s.variants.size()) + " variant(s) x " +
                            std::to_string(points) + " grid point(s)";
  if (runs > limits.max_runs)
    fail("seeds", "the study makes " + std::to_string(runs) + " runs (" + shape +
                      " x seeds), more than the limit of " + std::to_string(limits.max_runs));
  if (jobs > limits.max_jobs)
    fail("runs_per_job", "the study makes " + std::to_string(jobs) + " jobs (" + shape +
                             ", up to runs_per_job runs each), more than the limit of " +
                             std::to_string(limits.max_jobs));
  if (std::uint64_t(runs) - 1 > kMaxSeed - s.seed)
    fail("seed", "the study's runs need the seeds " + std::to_string(s.seed) + " to " +
                     std::to_string(s.seed) + " + " + std::to_string(runs - 1) +
                     ", past the largest seed 2^53 - 1");
}

// Every arm's job through parse_job_config, each failure named where it came from; then the
// arms and jobs with their seeds.
void expand(Study& s) {
  try {
    parse_with_study_fields(s.base, s.name, s.seed, 1);
  } catch (const InputError& e) {
    fail_within("base", e);
  }
  for (int v = 0; v < int(s.variants.size()); ++v) {
    try {
      parse_with_study_fields(merge_config(s.base, s.variants[std::size_t(v)].patch), s.name,
                              s.seed, std::min(s.variants[std::size_t(v)].seeds, s.runs_per_job));
    } catch (const InputError& e) {
      fail_within("variants." + s.variants[std::size_t(v)].name, e);
    }
  }
  std::uint64_t next_seed = s.seed;
  for (int v = 0; v < int(s.variants.size()); ++v) {
    const Variant& variant = s.variants[std::size_t(v)];
    for (const auto& point : grid_points(s)) {
      Arm arm;
      arm.label = arm_label(s, v, point);
      arm.variant = v;
      arm.grid_values = point;
      arm.seeds = variant.seeds;
      arm.first_seed = next_seed;
      arm.first_job = int(s.jobs.size());
      const std::string job_name = s.name + "/" + arm.label;
      if (job_name.size() > kMaxJobName)
        fail(s.grid.empty() ? "variants." + variant.name : "grid." + s.grid.back().path,
             "makes the job name \"" + job_name.substr(0, 40) + "...\" longer than " +
                 std::to_string(kMaxJobName) + " characters");
      JobConfig config;
      try {
        config = parse_with_study_fields(arm_config(s, v, point), job_name, next_seed,
                                         std::min(arm.seeds, s.runs_per_job));
      } catch (const InputError& e) {
        if (e.field().rfind("grid.", 0) == 0) throw;  // set_field's own complaint
        // Base and variant alone are valid, so the grid value (or its mix) is to blame: name
        // the last grid field's value, and the other fields' values in the note.
        std::string field, blamed, note = "in variant " + variant.name;
        for (std::size_t f = 0; f < s.grid.size(); ++f) {
          const auto& values = s.grid[f].values;
          const auto at = std::find(values.begin(), values.end(), point[f]) - values.begin();
          if (f + 1 == s.grid.size()) {
            field = "grid." + s.grid[f].path + "[" + std::to_string(at) + "]";
            blamed = s.grid[f].path;
          } else {
            note += ", with grid." + s.grid[f].path + " = " + point[f].dump();
          }
        }
        std::string message = e.what();
        if (e.field() == blamed) message = message.substr(blamed.size() + 2);
        fail(field, message + " (" + note + ")");
      }
      config.tags = merge_tags(s.tags, config.tags, "arm " + arm.label + "'s");
      for (int r = 0; r < arm.seeds; r += s.runs_per_job) {
        StudyJob job{int(s.arms.size()), r, config};
        job.config.seed = next_seed + std::uint64_t(r);
        job.config.runs = std::min(s.runs_per_job, arm.seeds - r);
        s.jobs.push_back(std::move(job));
      }
      arm.jobs = int(s.jobs.size()) - arm.first_job;
      next_seed += std::uint64_t(arm.seeds);
      s.arms.push_back(std::move(arm));
    }
  }
}

void parse_compare(const ordered_json& j, Study& s) {
  auto it = j.find("compare");
  if (it == j.end()) {
    if (s.arms.size() >= 2) s.compare = {0, 1};
    return;
  }
  if (!it->is_array() || it->size() != 2 || !(*it)[0].is_string() || !(*it)[1].is_string())
    fail("compare",
         "must be two arm names, e.g. [\"torus\", \"bounded\"] (got " + shown(*it) + ")");
  const int a = s.find_arm((*it)[0].get<std::string>());
  const int b = s.find_arm((*it)[1].get<std::string>());
  if (a < 0) fail("compare[0]", "is not an arm of the study (got " + shown((*it)[0]) + ")");
  if (b < 0) fail("compare[1]", "is not an arm of the study (got " + shown((*it)[1]) + ")");
  if (a == b) fail("compare[1]", "must differ from compare[0]");
  s.compare = {a, b};
}

}  // namespace

int Study::total_runs() const {
  int n = 0;
  for (const Arm& a : arms) n += a.seeds;
  return n;
}

int Study::find_arm(const std::string& label) const {
  for (std::size_t i = 0; i < arms.size(); ++i)
    if (arms[i].label == label) return int(i);
  return -1;
}

Study parse_study(const ordered_json& j, const StudyLimits& limits) {
  if (!j.is_object()) fail("", "a study must be a JSON object (got " + shown(j) + ")");
  static const std::set<std::string> kKnown{"name", "seed",     "seeds", "runs_per_job",
                                            "base", "variants", "grid",  "compare",
                                            "tags", "metadata"};
  for (const auto& [key, value] : j.items())
    if (!kKnown.count(key)) fail(key, "unknown field");
  Study s;
  s.name = text_field(j, "name", s.name, kMaxStudyName);
  if (auto it = j.find("tags"); it != j.end()) s.tags = parse_tags(json(*it));
  if (auto it = j.find("metadata"); it != j.end()) s.metadata = parse_metadata(json(*it));
  if (auto it = j.find("seed"); it != j.end())
    s.seed = std::uint64_t(integer_field(*it, "seed", 0, (long long)kMaxSeed));
  if (auto it = j.find("runs_per_job"); it != j.end())
    s.runs_per_job = int(integer_field(*it, "runs_per_job", 1, 100));
  if (auto it = j.find("base"); it != j.end()) {
    if (!it->is_object())
      fail("base", "must be an object: a job configuration (got " + shown(*it) + ")");
    s.base = json(*it);
    refuse_study_owned(s.base, "base");
  }
  parse_variants(j, s);
  parse_seeds(j, s);
  parse_grid(j, s);
  check_limits(s, limits);
  expand(s);
  parse_compare(j, s);
  return s;
}

Study parse_study_text(const std::string& text, const StudyLimits& limits) {
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const ordered_json::exception& e) {  // a syntax error, or a number past a double's
    fail("", std::string("not valid JSON: ") + e.what());
  }
  return parse_study(j, limits);
}

ordered_json study_to_json(const Study& s) {
  ordered_json variants = ordered_json::object(), seeds = ordered_json::object(),
               grid = ordered_json::object();
  for (const Variant& v : s.variants) {
    variants[v.name] = ordered_json(v.patch);
    seeds[v.name] = v.seeds;
  }
  for (const GridField& g : s.grid) {
    ordered_json values = ordered_json::array();
    for (const json& v : g.values) values.push_back(ordered_json(v));
    grid[g.path] = values;
  }
  ordered_json j{{"name", s.name},
                 {"seed", s.seed},
                 {"seeds", seeds},
                 {"runs_per_job", s.runs_per_job},
                 {"base", ordered_json(s.base)},
                 {"variants", variants}};
  if (!s.grid.empty()) j["grid"] = grid;
  if (s.compare.first >= 0)
    j["compare"] = {s.arms[std::size_t(s.compare.first)].label,
                    s.arms[std::size_t(s.compare.second)].label};
  // Absent when not given, so that an earlier study's stored definition is unchanged.
  if (!s.tags.empty()) j["tags"] = s.tags;
  if (!s.metadata.empty()) j["metadata"] = ordered_json::parse(s.metadata);
  return j;
}

ordered_json job_tag(const Study& s, int job) {
  const StudyJob& jb = s.jobs.at(std::size_t(job));
  const Arm& arm = s.arms[std::size_t(jb.arm)];
  ordered_json grid = ordered_json::object();
  for (std::size_t f = 0; f < s.grid.size(); ++f)
    grid[s.grid[f].path] = ordered_json(arm.grid_values[f]);
  return {{"study", s.name},
          {"variant", s.variants[std::size_t(arm.variant)].name},
          {"arm", arm.label},
          {"arm_index", jb.arm},
          {"grid", grid},
          {"job", job},
          {"replicates", {jb.first_replicate, jb.first_replicate + jb.config.runs - 1}},
          {"seeds", {jb.config.seed, jb.config.seed + std::uint64_t(jb.config.runs) - 1}}};
}

ordered_json study_plan_to_json(const Study& s) {
  ordered_json arms = ordered_json::array(), jobs = ordered_json::array();
  for (const Arm& a : s.arms)
    arms.push_back({{"arm", a.label},
                    {"variant", s.variants[std::size_t(a.variant)].name},
                    {"runs", a.seeds},
                    {"seeds", {a.first_seed, a.first_seed + std::uint64_t(a.seeds) - 1}},
                    {"jobs", {a.first_job, a.first_job + a.jobs - 1}}});
  for (int i = 0; i < int(s.jobs.size()); ++i) {
    ordered_json tag = job_tag(s, i);
    tag["config"] = ordered_json(job_config_to_json(s.jobs[std::size_t(i)].config));
    jobs.push_back(std::move(tag));
  }
  return {{"runs", s.total_runs()}, {"arms", arms}, {"jobs", jobs}};
}

}  // namespace ala::study
