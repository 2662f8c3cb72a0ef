#pragma once
// The built-in baselines: in-process, no network, deterministic from the seed.
// They are baselines, never presented as language models.
//
//   builtin:identity   answers the query input as the output (a classic ARC baseline)
//   builtin:random     uniform symbols of the alphabet, in the shape the examples suggest
//   builtin:ngram      continues the prompt text by context matching over its pieces
//   builtin:induction  a grid rule aligned with every example (symmetries, scaling,
//                      tiling, per-cell sources, recolouring), else ngram's answer
//                      with finish_reason "fallback"
//   builtin:nearest    sequence improvement: copies the best trajectory's action at
//                      the state nearest the current one (builtin_nearest.h)
//   builtin:improve-random  sequence improvement: a random valid action
//
// To add one: write a Model subclass in its own builtin_<name>.h/.cpp (builtin_common.h
// holds what they share) and add a line to the table in builtin_models.cpp.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

// "builtin:..." names an in-process baseline; anything else a server model.
inline bool IsBuiltinModelName(std::string_view name) { return name.substr(0, 8) == "builtin:"; }

std::vector<std::string> BuiltinModelNames();
// nullptr when the name is not a built-in.
std::unique_ptr<Model> CreateBuiltinModel(std::string_view name);

}  // namespace gpm
