#pragma once
// What produced a result a view shows (docs/ARCHITECTURE.md, "Results carry their
// origin"): the model as the store names it and its server. Every view keeps one with
// each result and compares it with the model on screen, so that a result is marked
// stale, never relabelled, when the user chose another model.
#include <string>

#include "app/models/model_factory.h"

namespace gpm {

// "builtin:ngram" with "builtin", or "openai:llama" with the server's base URL.
struct ModelOrigin {
    std::string model;
    std::string server = "builtin";
    bool operator==(const ModelOrigin&) const = default;
};
ModelOrigin OriginOf(const ModelSpec& spec);

// HashHex(StableHash64(prompt)), as the store keeps it.
std::string PromptHash(const std::string& prompt);

// Why a result made by `made` is not one of `now` ("" when it is):
// "from builtin:ngram, not builtin:identity", or the servers when only they differ.
std::string ModelDifference(const ModelOrigin& made, const ModelOrigin& now);

// Draws the stale mark under a result: "⚠ REASON: AGAIN" in amber, wrapped, recorded
// as the item `id` (for tests). Nothing when `reason` is empty.
void DrawStaleNote(const std::string& reason, const std::string& again, const std::string& id);

}  // namespace gpm
