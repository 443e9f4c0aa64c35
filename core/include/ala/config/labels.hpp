// Labels a researcher puts on a job or a study to find it again: `tags`, a list of short words
// the lists filter by, and `metadata`, a small JSON object of their own. Neither changes what is
// computed. The rules live here once, for the job configuration and the study definition alike;
// every refusal is an InputError naming the field ("tags", "tags[2]", "metadata").
// Pure functions; thread-safe.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ala {

// At most kMaxTags tags, each 1 to kMaxTagLength characters of letters, digits and . _ : / + -
// (no spaces: a tag is a word to filter by), none repeated.
inline constexpr int kMaxTags = 32;
inline constexpr int kMaxTagLength = 64;
// The most metadata may take, as compact JSON.
inline constexpr int kMaxMetadataBytes = 4096;

// The tags of the JSON value `v` (the member "tags"), in the order given.
std::vector<std::string> parse_tags(const nlohmann::json& v);
// The metadata object `v` (the member "metadata") as compact JSON; empty for {}.
std::string parse_metadata(const nlohmann::json& v);
// `first`'s tags, then those of `then` not among them: how a study's jobs inherit its tags.
// Throws InputError naming "tags" when the union holds more than kMaxTags; `whose` says where
// the other tags came from, for the message (e.g. "the base's").
std::vector<std::string> merge_tags(const std::vector<std::string>& first,
                                    const std::vector<std::string>& then, const std::string& whose);

}  // namespace ala
