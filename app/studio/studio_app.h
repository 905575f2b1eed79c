#pragma once

#include <QString>
#include <QStringList>

#include "widgets/main_window.h"

namespace viewseq::studio {

// What the command line asks of the studio.
struct StudioArgs {
  widgets::StudioOptions window;
  QString screenshot;  // --screenshot FILE: render the window after loading, then exit 0
  QString lang;        // --lang ja|en; empty = the system locale
  int width = 1280, height = 800;
  bool help = false, version = false;
};

// Parses arguments (without argv[0]). Throws std::invalid_argument naming the bad option.
StudioArgs ParseStudioArgs(const QStringList& args);
QString StudioUsage();

// Sets the default surface format (3.2 core, no multisampling). Call before QApplication.
void SetDefaultSurfaceFormat();

// Installs the Qt and studio translations for `lang` ("ja", "en" or empty for the system
// locale). Returns the language in use.
QString InstallTranslations(const QString& lang);

// Runs the studio in an existing QApplication; returns the exit code.
int RunStudio(const StudioArgs& args);

}  // namespace viewseq::studio
