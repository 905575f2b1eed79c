#include "widgets/job_runner.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QFutureWatcher>
#include <QPointer>
#include <QThread>
#include <QtConcurrent>
#include <atomic>
#include <condition_variable>
#include <mutex>

#include "engine/core/error.h"
#include "engine/core/log.h"

namespace viewseq::widgets {

// The engine's stage texts (Progress::Update), for lupdate; StageText looks them up.
[[maybe_unused]] const char* const kStageTexts[] = {
    QT_TRANSLATE_NOOP("Stage", "building the world"),
    QT_TRANSLATE_NOOP("Stage", "checksums"),
    QT_TRANSLATE_NOOP("Stage", "counting frames"),
    QT_TRANSLATE_NOOP("Stage", "done"),
    QT_TRANSLATE_NOOP("Stage", "evaluating"),
    QT_TRANSLATE_NOOP("Stage", "features"),
    QT_TRANSLATE_NOOP("Stage", "flow points"),
    QT_TRANSLATE_NOOP("Stage", "generating views"),
    QT_TRANSLATE_NOOP("Stage", "importing images"),
    QT_TRANSLATE_NOOP("Stage", "importing"),
    QT_TRANSLATE_NOOP("Stage", "indexing map points"),
    QT_TRANSLATE_NOOP("Stage", "loading keyframe images"),
    QT_TRANSLATE_NOOP("Stage", "loading the map"),
    QT_TRANSLATE_NOOP("Stage", "localizing"),
    QT_TRANSLATE_NOOP("Stage", "location SVMs"),
    QT_TRANSLATE_NOOP("Stage", "map loaded"),
    QT_TRANSLATE_NOOP("Stage", "matching"),
    QT_TRANSLATE_NOOP("Stage", "object recognition"),
    QT_TRANSLATE_NOOP("Stage", "packing views"),
    QT_TRANSLATE_NOOP("Stage", "predicting coverage"),
    QT_TRANSLATE_NOOP("Stage", "reading labelled windows"),
    QT_TRANSLATE_NOOP("Stage", "reading package"),
    QT_TRANSLATE_NOOP("Stage", "rendering frames"),
    QT_TRANSLATE_NOOP("Stage", "rendering the test inputs"),
    QT_TRANSLATE_NOOP("Stage", "saving the models"),
    QT_TRANSLATE_NOOP("Stage", "saving the views"),
    QT_TRANSLATE_NOOP("Stage", "svm cross-validation"),
    QT_TRANSLATE_NOOP("Stage", "svm training"),
    QT_TRANSLATE_NOOP("Stage", "tracking"),
    QT_TRANSLATE_NOOP("Stage", "triangulating"),
    QT_TRANSLATE_NOOP("Stage", "validating package"),
    QT_TRANSLATE_NOOP("Stage", "views"),
    QT_TRANSLATE_NOOP("Stage", "writing dataset"),
    QT_TRANSLATE_NOOP("Stage", "writing map"),
    QT_TRANSLATE_NOOP("Stage", "writing package"),
    QT_TRANSLATE_NOOP("Stage", "writing the dataset"),
};

QString StageText(const std::string& stage) {
  return QCoreApplication::translate("Stage", stage.c_str());
}

struct JobRunner::State {
  bool running = false;
  QString name;
  CancellationToken token;
  // Progress reports are coalesced: the worker stores the latest and posts one update.
  std::mutex mutex;
  double fraction = 0;
  std::string stage;
  std::atomic<bool> update_posted{false};
  // Whether the work is still running on the worker (CancelAndWait waits on it).
  std::mutex work_mutex;
  std::condition_variable work_done;
  bool work_running = false;
};

struct JobRunner::Outcome {
  enum class Kind { kOk, kCancelled, kFailed } kind = Kind::kOk;
  std::function<void()> apply;
  QString message;
};

JobRunner::JobRunner(QObject* parent) : QObject(parent), state_(std::make_shared<State>()) {}

JobRunner::~JobRunner() {
  if (state_->running) {
    state_->token.Cancel();
    // The worker holds only shared state and a QPointer, so it may finish after us.
  }
}

Progress JobRunner::ReportingProgress() {
  std::shared_ptr<State> state = state_;
  QPointer<JobRunner> self(this);
  return Progress(
      [state, self](double fraction, const std::string& stage) {
        {
          std::lock_guard<std::mutex> lock(state->mutex);
          state->fraction = fraction;
          state->stage = stage;
        }
        if (state->update_posted.exchange(true)) return;
        QMetaObject::invokeMethod(
            QCoreApplication::instance(),
            [state, self] {
              state->update_posted = false;
              double f;
              QString s;
              {
                std::lock_guard<std::mutex> lock(state->mutex);
                f = state->fraction;
                s = StageText(state->stage);
              }
              if (self && state->running) emit self->ProgressChanged(f, s);
            },
            Qt::QueuedConnection);
      },
      state_->token);
}

JobRunner::Outcome JobRunner::RunWork(const Work& work, const Progress& progress) {
  Outcome outcome;
  try {
    outcome.apply = work(progress);
    if (progress.IsCancelled()) outcome = {Outcome::Kind::kCancelled, {}, {}};
  } catch (const CancelledError&) {
    outcome = {Outcome::Kind::kCancelled, {}, {}};
  } catch (const std::exception& e) {
    outcome = {Outcome::Kind::kFailed, {}, QString::fromStdString(e.what())};
  } catch (...) {
    outcome = {Outcome::Kind::kFailed, {}, QStringLiteral("unknown error")};
  }
  return outcome;
}

void JobRunner::Finish(const QString& name, Outcome outcome) {
  state_->running = false;
  if (outcome.kind == Outcome::Kind::kOk) {
    try {
      if (outcome.apply) outcome.apply();
      LogInfo(name.toStdString() + ": done");
      emit Succeeded(name);
    } catch (const std::exception& e) {
      LogError(name.toStdString() + ": " + e.what());
      emit Failed(name, QString::fromStdString(e.what()));
    }
  } else if (outcome.kind == Outcome::Kind::kCancelled) {
    LogWarning(name.toStdString() + ": cancelled");
    emit Cancelled(name);
  } else {
    LogError(name.toStdString() + ": " + outcome.message.toStdString());
    emit Failed(name, outcome.message);
  }
  emit Idle();
}

bool JobRunner::Start(const QString& name, Work work) {
  if (state_->running) return false;
  state_->running = true;
  {
    std::lock_guard<std::mutex> lock(state_->work_mutex);
    state_->work_running = true;
  }
  state_->name = name;
  state_->token = CancellationToken();
  const Progress progress = ReportingProgress();
  auto* watcher = new QFutureWatcher<Outcome>(this);
  connect(watcher, &QFutureWatcher<Outcome>::finished, this, [this, watcher, name] {
    Outcome outcome = watcher->result();
    watcher->deleteLater();
    Finish(name, std::move(outcome));
  });
  std::shared_ptr<State> state = state_;
  watcher->setFuture(QtConcurrent::run([work = std::move(work), progress, state]() -> Outcome {
    Outcome outcome = RunWork(work, progress);
    {
      std::lock_guard<std::mutex> lock(state->work_mutex);
      state->work_running = false;
    }
    state->work_done.notify_all();
    return outcome;
  }));
  LogInfo(name.toStdString() + ": started");
  emit Started(name);
  return true;
}

void JobRunner::Cancel() {
  if (state_->running) state_->token.Cancel();
}

void JobRunner::CancelAndWait() {
  if (!state_->running) return;
  state_->token.Cancel();
  std::unique_lock<std::mutex> lock(state_->work_mutex);
  state_->work_done.wait(lock, [this] { return !state_->work_running; });
}

bool JobRunner::IsRunning() const { return state_->running; }

QString JobRunner::current_name() const { return state_->running ? state_->name : QString(); }

void JobRunner::WaitForIdle() {
  while (state_->running) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
    QThread::msleep(5);
  }
  QCoreApplication::processEvents();
}

}  // namespace viewseq::widgets
