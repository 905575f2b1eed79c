// File > Import...: a COLMAP model, a EuRoC/ASL or TUM RGB-D sequence, a folder of
// equirectangular images or a 360 video as a dataset (the engine importers of `viewseq
// import`), as a background job with progress and cancel; it ends with the dataset open on
// the map (a COLMAP import also with its map).
#include <QMenu>
#include <QStatusBar>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/io/output_guard.h"
#include "widgets/import_dialog.h"
#include "widgets/job_runner.h"
#include "widgets/main_window.h"

namespace viewseq::widgets {

void MainWindow::AddDataImport(QMenu* file_menu) {
  QAction* action = file_menu->addAction(tr("Import &data..."));
  action->setToolTip(
      tr("Import a COLMAP model, EuRoC or TUM RGB-D sequence, a folder of "
         "panoramas or a 360 video as a dataset"));
  action->setStatusTip(action->toolTip());
  connect(action, &QAction::triggered, this, [this] {
    ImportDialog dialog(this);
    if (dialog.exec() != QDialog::Accepted) return;
    StartImport(dialog.request());
  });
}

bool MainWindow::StartImport(const ImportRequest& request) {
  const QString title = tr("Import %1").arg(QString::fromStdString(request.kind));
  try {
    const std::string problem = request.Problem();
    if (!problem.empty()) throw InputError(problem);
    // The same refusals as `viewseq import` (without --force): no output over an input, no
    // folder of user files replaced.
    const std::vector<NamedPath> inputs = {{request.source, "the source"},
                                           {request.options.odometry, "the odometry log"},
                                           {request.options.gps, "the GPS log"},
                                           {request.colmap_images, "the images"}};
    RefuseOutputOverInputs({request.out, "the dataset folder"}, inputs);
    RefuseReplacingForeignFolder({request.out, "the dataset folder"}, OutputFolderKind::kDataset,
                                 false);
    if (request.kind == "colmap") {
      RefuseOutputOverInputs({request.ColmapMapFolder(), "the map folder"}, inputs);
      RefuseReplacingForeignFolder({request.ColmapMapFolder(), "the map folder"},
                                   OutputFolderKind::kMap, false);
    }
  } catch (const Error& e) {
    ReportError(title, QString::fromStdString(e.what()));
    return false;
  }
  return jobs()->Start(title, [this, request](const Progress& progress) {
    const std::string summary = RunImport(request, progress);
    return std::function<void()>([this, request, summary] {
      const QString dataset = QString::fromStdString(request.out.string());
      const bool opened =
          request.kind == "colmap"
              ? OpenDatasetAndMap(dataset,
                                  QString::fromStdString(request.ColmapMapFolder().string()))
              : OpenPath(dataset);
      if (opened) statusBar()->showMessage(QString::fromStdString(summary), 10000);
    });
  });
}

}  // namespace viewseq::widgets
