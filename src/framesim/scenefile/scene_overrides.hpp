#pragma once
/// Command-line overrides of scene values (`framesim run --set analysis.steps=20`).
#include <string_view>

#include <nlohmann/json.hpp>

namespace framesim::scenefile {

/// Applies one override "path=value" to `document`. The path is a dot-separated list of components: each
/// selects an object member (created, as an empty object on the way, when missing; a null value counts as
/// missing) or, where the current value is an array, the element of that index (0-based, < size; arrays are
/// never extended). The value (everything after the first '=') is parsed as JSON, and taken as a string when
/// it is not valid JSON, so `frames.count=4`, `elasticity.law=linear`, `loads.0.acceleration=[0,0,-1]` and
/// `name="3"` (the string "3") all work. Keys containing '.' cannot be addressed.
/// @throws InputError "override 'a.b=1': <what is wrong>" when there is no '=', the path or one of its
///         components is empty, an index is not a number or out of range, or the path descends into a value
///         that is neither an object nor an array.
void apply_override(nlohmann::json& document, std::string_view assignment);

} // namespace framesim::scenefile
