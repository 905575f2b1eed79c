// viewseq-studio: the ViewSeq Studio application. Everything is caught at the top: an error
// is reported (message box when a window can show one, stderr always) with exit code 1; bad
// arguments exit with code 2.
#include <QApplication>
#include <QIcon>
#include <QMessageBox>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "app/studio/studio_app.h"
#include "widgets/widget_resources.h"

int main(int argc, char** argv) {
  try {
    viewseq::studio::SetDefaultSurfaceFormat();
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    QApplication app(argc, argv);
    QApplication::setOrganizationName("viewseq");
    QApplication::setApplicationName("viewseq-studio");
    QApplication::setApplicationDisplayName("ViewSeq Studio");
    QApplication::setApplicationVersion(VIEWSEQ_VERSION);
    viewseq::widgets::EnsureWidgetResources();
    QApplication::setWindowIcon(QIcon(":/viewseq/viewseq-studio.svg"));
    QApplication::setDesktopFileName("viewseq-studio");
    QStringList raw = QApplication::arguments();
    raw.removeFirst();
    viewseq::studio::StudioArgs args;
    try {
      args = viewseq::studio::ParseStudioArgs(raw);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "viewseq-studio: %s\n%s", e.what(),
                   viewseq::studio::StudioUsage().toLocal8Bit().constData());
      return 2;
    }
    if (args.help) {
      std::printf("%s", viewseq::studio::StudioUsage().toLocal8Bit().constData());
      return 0;
    }
    if (args.version) {
      std::printf("viewseq-studio %s\n", VIEWSEQ_VERSION);
      return 0;
    }
    viewseq::studio::InstallTranslations(args.lang);
    try {
      return viewseq::studio::RunStudio(args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "viewseq-studio: %s\n", e.what());
      if (args.screenshot.isEmpty()) {
        QMessageBox::critical(nullptr, QStringLiteral("ViewSeq Studio"),
                              QString::fromLocal8Bit(e.what()));
      }
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viewseq-studio: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "viewseq-studio: unknown error\n");
    return 1;
  }
}
