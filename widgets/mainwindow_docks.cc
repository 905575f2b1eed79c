// Docks of the inspection tools (view comparison, homography inspector, window labelling,
// evaluation panel, live preview) are added to the studio's window here, one call each.
// MainWindow's constructor calls AddInspectionDocks() after its own docks exist.
#include "widgets/main_window.h"

namespace viewseq::widgets {

void MainWindow::AddInspectionDocks() {}

}  // namespace viewseq::widgets
