// Merging partial job configurations, the way a study builds each variant's job: a variant is a
// partial configuration laid over the base. Objects merge member by member, recursively; any
// other value (number, string, array, null) replaces what was there, so a variant's
// world.layout is the whole new layout, never a mix of rows. Pure functions.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ala::study {

// `base` with `patch` laid over it. Either may be any JSON value; a non-object patch replaces.
nlohmann::json merge_config(const nlohmann::json& base, const nlohmann::json& patch);

// Sets the member at a dotted path ("ga.gene_mutation_probability"), creating the objects on
// the way. Throws InputError(field_for_errors, ...) if a segment is empty or a value on the way
// is not an object.
void set_field(nlohmann::json& j, const std::string& dotted_path, const nlohmann::json& value,
               const std::string& field_for_errors);

}  // namespace ala::study
