#pragma once
// One function per panel of the workbench window; each draws into the current child
// region and edits the workbench through its actions.
#include "app/models/llm/openai_model.h"

namespace gpm {

class Workbench;
struct ModelSettings;

// The client settings the model panel's server fields describe (short timeouts: the
// panel's own calls, such as Test connection, must answer quickly).
OpenAiConfig PanelServerConfig(const ModelSettings& m);

// The list of views at the top of the navigator.
void DrawViewList(Workbench& wb);
// The ARC view's panels.
void DrawNavigator(Workbench& wb);
void DrawArcCanvas(Workbench& wb);
void DrawInspector(Workbench& wb);
void DrawPromptPane(Workbench& wb);
// Which model answers, and its settings (shared by every view's inspector).
void DrawModelSettings(Workbench& wb);
// Every request of this session (all views share it).
void DrawRequestLog(Workbench& wb);

}  // namespace gpm
