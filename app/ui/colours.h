#pragma once
// The colours the panels speak in: green for right or reachable, red for wrong or
// failed, amber for a warning, blue for the figure that sums a row up (a median).
#include <imgui.h>

namespace gpm::ui {

inline const ImVec4 kGreen(0.30f, 0.80f, 0.35f, 1.0f);
inline const ImVec4 kRed(0.95f, 0.35f, 0.30f, 1.0f);
inline const ImVec4 kAmber(0.95f, 0.75f, 0.25f, 1.0f);
inline const ImVec4 kBlue(0.34f, 0.66f, 1.0f, 1.0f);

}  // namespace gpm::ui
