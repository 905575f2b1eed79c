// The main window's own jobs: simulate the world's acquisition route, build the map (drawn
// as it grows), and the status bar's progress and Cancel while a job runs.
#include "widgets/main_window_impl.h"

namespace viewseq::widgets {

void MainWindow::ConnectJobs() {
  Impl& d = *impl_;
  connect(d.jobs, &JobRunner::Started, this, [this](const QString& name) {
    impl_->progress->setValue(0);
    impl_->progress->setFormat(QStringLiteral("%p%"));
    impl_->progress->setToolTip(name);
    impl_->progress->show();
    impl_->cancel->show();
    impl_->status_text->setText(name);
    impl_->simulate->setEnabled(false);
    impl_->build_map->setEnabled(false);
  });
  connect(d.jobs, &JobRunner::ProgressChanged, this, [this](double f, const QString& stage) {
    impl_->progress->setValue(static_cast<int>(f * 1000));
    impl_->status_text->setText(impl_->jobs->current_name() + ": " + stage);
  });
  connect(d.jobs, &JobRunner::Idle, this, [this] {
    if (impl_->live_map) {
      impl_->live_map.reset();
      impl_->RebuildScene(false);
    }
    impl_->progress->hide();
    impl_->cancel->hide();
    impl_->simulate->setEnabled(true);
    impl_->build_map->setEnabled(true);
    impl_->UpdateTitle();
  });
  // A job that changes the project marks it in the result it applies (not every job does:
  // an export only writes a file).
  connect(d.jobs, &JobRunner::Succeeded, this, [this](const QString& name) {
    impl_->status_text->setText(tr("%1 finished").arg(name));
  });
  connect(d.jobs, &JobRunner::Cancelled, this, [this](const QString& name) {
    impl_->status_text->setText(tr("%1 cancelled; nothing was changed").arg(name));
  });
  connect(d.jobs, &JobRunner::Failed, this, [this](const QString& name, const QString& message) {
    impl_->status_text->setText(tr("%1 failed").arg(name));
    impl_->ShowError(tr("%1 failed").arg(name), message);
  });
}

void MainWindow::Impl::StartSimulate(bool then_map) {
  const Scene scene = world ? *world : BuildCampusScene(1);
  const fs::path out =
      project.io.dataset_dir.empty() ? CampusCacheDir() / "dataset" : project.io.dataset_dir;
  SimulationOptions sim;
  sim.camera = Camera::Equirectangular(options.campus_width, options.campus_width / 2);
  sim.max_frames = options.campus_frames;
  sim.write_depth = false;
  const std::string world_name = project.io.world.empty() ? "campus" : project.io.world;
  jobs->Start(tr("Simulate acquisition"),
              [this, scene, out, sim, then_map, world_name](const Progress& progress) {
                SimulateAcquisition(scene, viewseq::SceneRoute(scene, "acquisition"),
                                    ConditionPreset("acquisition"), sim, out, progress);
                Dataset result = ReadDataset(out);
                return std::function<void()>([this, result, out, world_name, then_map] {
                  dataset = result;
                  settings_dirty = settings_dirty || project.io.dataset_dir != out || !campus_demo;
                  project.io.dataset_dir = out;
                  if (project.io.world.empty()) project.io.world = world_name;
                  RebuildScene(false);
                  if (then_map) QTimer::singleShot(0, self, [this] { StartBuildMap(); });
                });
              });
}

void MainWindow::Impl::StartBuildMap() {
  if (!dataset) {
    ShowError(tr("Build map"), tr("Open or simulate a dataset first."));
    return;
  }
  const Dataset data = *dataset;
  const fs::path out =
      project.io.map_dir.empty()
          ? (project.io.dataset_dir.empty() ? CampusCacheDir()
                                            : project.io.dataset_dir.parent_path()) /
                (data.name.empty() ? std::string("map") : data.name + "-map")
          : project.io.map_dir;
  // About twenty views of the growing map per run, drawn on the GUI thread.
  MappingObserver observer;
  observer.every_frames = std::max(1, static_cast<int>(data.frames.size()) / 20);
  observer.on_partial_map = [this](const Map& partial) {
    auto shared = std::make_shared<const Map>(partial);
    QMetaObject::invokeMethod(
        self, [this, shared] { ShowLiveMap(*shared); }, Qt::QueuedConnection);
  };
  // The policy (visual odometry or posed maps, the camera height) is the engine's Build map
  // job with the project's settings.
  BuildMapSettings settings;
  try {
    settings = BuildMapSettingsFor(
        PipelineSettingsFromProject(project.io.settings, project.io.file.string()), out);
  } catch (const std::exception& e) {
    ShowError(tr("Build map"), QString::fromStdString(e.what()));
    return;
  }
  jobs->Run(
      tr("Build map"),
      [data, settings, observer](const Progress& progress) {
        return BuildMap(data, settings, progress, observer);
      },
      [this](BuildMapResult result) {
        map = std::move(result.map);
        live_map.reset();
        settings_dirty = settings_dirty || project.io.map_dir != result.out || !campus_demo;
        project.io.map_dir = result.out;
        RebuildScene(false);
      });
}

void MainWindow::Impl::ShowLiveMap(const Map& partial) {
  if (!jobs->IsRunning()) return;  // arrived after the job ended
  live_map = partial;
  RebuildScene(false);
  status_text->setText(tr("Build map: %1 frames tracked, %2 points")
                           .arg(partial.keyframes.size())
                           .arg(partial.points.size()));
  emit self->LiveMapShown(static_cast<int>(partial.keyframes.size()),
                          static_cast<int>(partial.points.size()));
}

}  // namespace viewseq::widgets
