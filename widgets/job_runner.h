#pragma once

#include <QObject>
#include <QPointer>
#include <QProgressBar>
#include <QString>
#include <functional>
#include <memory>
#include <string>

#include "engine/core/progress.h"

namespace viewseq::widgets {

// Runs one engine job at a time on a worker thread (QtConcurrent) with the engine's
// Progress and CancellationToken. Progress reports from the worker are marshalled to the GUI
// thread with queued invocations. The job's result is applied by `apply` on the GUI thread
// only when the job succeeded: a cancelled or failed job changes nothing. GUI thread only,
// except `work`, which runs on the worker.
class JobRunner : public QObject {
  Q_OBJECT

 public:
  // The worker part: does the computation and returns the GUI-thread part that applies it.
  using Work = std::function<std::function<void()>(const Progress& progress)>;

  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;

  // Starts a job; returns false (and does nothing) while another one runs.
  bool Start(const QString& name, Work work);
  void Cancel();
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
  std::shared_ptr<State> state_;
};

// An engine stage text ("loading the map") in the interface language; unknown texts as they
// are. Any thread.
QString StageText(const std::string& stage);

// An engine Progress (callable from any thread) that shows the fraction and stage text on
// `bar` on the GUI thread (range 0..1000), cancelled through `token`. Safe if the bar is
// destroyed while the work still runs.
Progress ProgressOnBar(QProgressBar* bar, CancellationToken token);

}  // namespace viewseq::widgets
