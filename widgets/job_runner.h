#pragma once

#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "engine/core/progress.h"

namespace viewseq::widgets {

// The studio's one job primitive: runs one engine job at a time on a worker thread
// (QtConcurrent) with the engine's Progress and CancellationToken. Progress reports from the
// worker are marshalled to the GUI thread with queued invocations. The job's result is applied
// on the GUI thread only when the job succeeded: a cancelled or failed job changes nothing.
// A widget with its own progress and Cancel (the evaluation panel, the labelling tool) owns a
// runner of its own. GUI thread only, except the work, which runs on the worker.
class JobRunner : public QObject {
  Q_OBJECT

 public:
  // The worker part: does the computation and returns the GUI-thread part that applies it.
  using Work = std::function<std::function<void()>(const Progress& progress)>;

  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;

  // Starts a job; returns false (and does nothing) while another one runs.
  bool Start(const QString& name, Work work);
  // Starts `job(progress)` (an engine job returning its result) on the worker and gives the
  // result to `apply(result)` on the GUI thread when the job succeeded. As Start.
  template <typename Job, typename Apply>
  bool Run(const QString& name, Job job, Apply apply) {
    using Result = std::decay_t<std::invoke_result_t<Job&, const Progress&>>;
    return Start(name, [job = std::move(job), apply = std::move(apply)](const Progress& progress) {
      auto result = std::make_shared<Result>(job(progress));
      return std::function<void()>([apply, result] { apply(std::move(*result)); });
    });
  }
  void Cancel();
  // Cancels the current job and blocks, without processing events, until its work returned;
  // its result is then never applied. For the destructors of widgets whose jobs use them.
  void CancelAndWait();
  bool IsRunning() const;
  QString current_name() const;
  // Blocks (processing events) until the current job ended; for tests and --screenshot.
  void WaitForIdle();

 signals:
  void Started(const QString& name);
  void ProgressChanged(double fraction, const QString& stage);
  void Succeeded(const QString& name);
  void Cancelled(const QString& name);
  void Failed(const QString& name, const QString& message);
  void Idle();

 private:
  struct State;
  struct Outcome;
  // The job's Progress: reports coalesced and posted to the GUI thread as ProgressChanged.
  Progress ReportingProgress();
  // On the worker: runs `work` and says how it ended.
  static Outcome RunWork(const Work& work, const Progress& progress);
  // On the GUI thread: applies a successful job's result and emits how it ended.
  void Finish(const QString& name, Outcome outcome);

  std::shared_ptr<State> state_;
};

// An engine stage text ("loading the map") in the interface language; unknown texts as they
// are. Any thread.
QString StageText(const std::string& stage);

}  // namespace viewseq::widgets
