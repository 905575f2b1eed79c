#include "widgets/widget_resources.h"

#include <QtGlobal>

// Q_INIT_RESOURCE must be used outside any namespace.
static void InitStudioResource() { Q_INIT_RESOURCE(studio); }

namespace viewseq::widgets {

void EnsureWidgetResources() {
  static const bool initialised = [] {
    InitStudioResource();
    return true;
  }();
  (void)initialised;
}

}  // namespace viewseq::widgets
