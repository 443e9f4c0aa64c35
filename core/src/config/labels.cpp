#include "ala/config/labels.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

#include <nlohmann/json.hpp>

#include "ala/input/json_fields.hpp"

namespace ala {

using input::fail;
using input::shown;
using nlohmann::json;

namespace {

bool is_tag(const std::string& tag) {
  return !tag.empty() && int(tag.size()) <= kMaxTagLength &&
         std::all_of(tag.begin(), tag.end(), [](unsigned char ch) {
           return std::isalnum(ch) || std::strchr("._:/+-", ch) != nullptr;
         });
}

}  // namespace

std::vector<std::string> parse_tags(const json& v) {
  if (!v.is_array()) fail("tags", "must be a list of strings (got " + shown(v) + ")");
  if (int(v.size()) > kMaxTags)
    fail("tags", "must hold at most " + std::to_string(kMaxTags) + " tags (got " +
                     std::to_string(v.size()) + ")");
  std::vector<std::string> tags;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string field = "tags[" + std::to_string(i) + "]";
    const json& t = v[i];
    if (!t.is_string()) fail(field, "must be a string (got " + shown(t) + ")");
    const std::string tag = t.get<std::string>();
    if (!is_tag(tag))
      fail(field, "must be 1 to " + std::to_string(kMaxTagLength) +
                      " letters, digits or . _ : / + - (got " + shown(t) + ")");
    if (std::find(tags.begin(), tags.end(), tag) != tags.end())
      fail(field, "repeats the tag " + shown(t));
    tags.push_back(tag);
  }
  return tags;
}

std::string parse_metadata(const json& v) {
  if (!v.is_object()) fail("metadata", "must be a JSON object (got " + shown(v) + ")");
  const std::string text = v.empty() ? std::string() : v.dump();
  if (int(text.size()) > kMaxMetadataBytes)
    fail("metadata", "must take at most " + std::to_string(kMaxMetadataBytes) +
                         " bytes as compact JSON (got " + std::to_string(text.size()) + ")");
  return text;
}

std::vector<std::string> merge_tags(const std::vector<std::string>& first,
                                    const std::vector<std::string>& then,
                                    const std::string& whose) {
  std::vector<std::string> tags = first;
  for (const std::string& t : then)
    if (std::find(tags.begin(), tags.end(), t) == tags.end()) tags.push_back(t);
  if (int(tags.size()) > kMaxTags)
    fail("tags", "with " + whose + " tags, a job would hold " + std::to_string(tags.size()) +
                     " tags, more than the limit of " + std::to_string(kMaxTags));
  return tags;
}

}  // namespace ala
