#pragma once
// How long an answer took, as the panels show it. A server's answer shows its
// milliseconds; a built-in baseline's shows "in process": its wall-clock time says
// nothing about a model and would make two snapshots of one scene differ.
#include <cstdio>
#include <string>
#include <string_view>

#include "tasks/model/builtin_models.h"

namespace gpm::ui {

inline std::string LatencyText(std::string_view model, double latency_ms) {
    if (IsBuiltinModelName(model)) return "in process";
    char text[32];
    std::snprintf(text, sizeof text, "%.1f ms", latency_ms);
    return text;
}

}  // namespace gpm::ui
