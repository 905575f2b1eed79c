// File > Export route package: the trained route package (.vsroute) of one of the project's
// routes, written by a background job through the engine's ExportProjectRoute (the same code
// as `viewseq export`). The project is saved first, because the export reads it from disk.
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenu>
#include <QStatusBar>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/pipeline/project_export.h"
#include "widgets/job_runner.h"
#include "widgets/main_window.h"
#include "widgets/route_document.h"
#include "widgets/studio_project.h"

namespace viewseq::widgets {

void MainWindow::AddPackageExport(QMenu* file_menu) {
  QAction* action = file_menu->addAction(QIcon(QStringLiteral(":/viewseq/icons/export.svg")),
                                         tr("Export route &package..."));
  action->setObjectName(QStringLiteral("ExportPackageAction"));
  action->setToolTip(tr("Write a trained route package (.vsroute) a robot can navigate with"));
  action->setStatusTip(action->toolTip());
  connect(action, &QAction::triggered, this, [this] {
    const QString why = WhyNot(QStringLiteral("export"));
    if (!why.isEmpty()) {
      ReportError(tr("Export route package"), why);
      return;
    }
    const StudioRoute* selected = routes()->Find(WorkflowRoute());
    const QString route = selected->name;
    QString method = QStringLiteral("proposed");
    QString out = DefaultPackageFile();
    if (Interactive()) {
      bool ok = true;
      const QStringList methods = {QStringLiteral("proposed"), QStringLiteral("scaling"),
                                   QStringLiteral("actual")};
      method =
          QInputDialog::getItem(this, tr("Export route package"),
                                tr("Views of %1 to package:").arg(route), methods, 0, false, &ok);
      if (!ok) return;
      out = QFileDialog::getSaveFileName(this, tr("Export route package"), out,
                                         tr("Route packages (*.vsroute)"));
      if (out.isEmpty()) return;
      if (!out.endsWith(QStringLiteral(".vsroute"))) out += QStringLiteral(".vsroute");
    }
    // The file dialog already asked before replacing an existing file.
    StartPackageExport(route, method, out, /*force=*/true);
  });
}

bool MainWindow::StartPackageExport(const QString& route, const QString& method,
                                    const QString& out_file, bool force) {
  if (project().io.file.empty()) {
    ReportError(tr("Export route package"), tr("Save the project first."));
    return false;
  }
  if (IsDirty() && !SaveProjectAs(QString::fromStdString(project().io.file.string()))) return false;
  ProjectExportOptions options;
  options.project_file = project().io.file;
  options.route_name = route.toStdString();
  options.out = std::filesystem::absolute(out_file.toStdString());
  options.force = force;
  options.generator = std::string("viewseq-studio ") + VIEWSEQ_VERSION;
  try {
    options.method = ViewMethodFromName(method.toStdString());
  } catch (const Error& e) {
    ReportError(tr("Export route package"), QString::fromStdString(e.what()));
    return false;
  }
  return jobs()->Start(tr("Export route package"), [this, options](const Progress& progress) {
    const ProjectExportResult result = ExportProjectRoute(options, progress);
    return std::function<void()>([this, result] {
      statusBar()->showMessage(tr("Wrote %1 (%2 KiB, %3 locations)")
                                   .arg(QString::fromStdString(result.out.string()))
                                   .arg(static_cast<double>(result.bytes) / 1024.0, 0, 'f', 1)
                                   .arg(result.locations),
                               10000);
    });
  });
}

}  // namespace viewseq::widgets
