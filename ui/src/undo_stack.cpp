// UndoStack is a header-only template; this file gives cine_ui a translation unit that checks the
// header compiles on its own.
#include "cine/ui/undo_stack.h"

template class cine::ui::UndoStack<int>;
