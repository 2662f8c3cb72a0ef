#pragma once
// The ARC view's panels, one draw function each (arc_navigator.cpp, arc_canvas.cpp,
// arc_inspector.cpp, arc_prompt.cpp); they edit the view through its actions.
namespace gpm {

class ArcView;
class ViewHost;

void DrawArcNavigator(ArcView& view, ViewHost& host);
void DrawArcCanvas(ArcView& view, ViewHost& host);
void DrawArcInspector(ArcView& view, ViewHost& host);
void DrawArcPromptPane(ArcView& view, ViewHost& host);
// Edit > Edit task as a new task (task_editor_dialog.cpp), while it is open.
void DrawTaskEditorDialog(ArcView& view, ViewHost& host);

}  // namespace gpm
