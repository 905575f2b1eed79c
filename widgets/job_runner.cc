#include "widgets/job_runner.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QFutureWatcher>
#include <QPointer>
#include <QThread>
#include <QtConcurrent>
#include <algorithm>
#include <atomic>
#include <mutex>

#include "engine/core/error.h"
#include "engine/core/log.h"

namespace viewseq::widgets {

struct JobRunner::State {
  bool running = false;
  QString name;
  CancellationToken token;
  // Progress reports are coalesced: the worker stores the latest and posts one update.
  std::mutex mutex;
  double fraction = 0;
  std::string stage;
  std::atomic<bool> update_posted{false};
};

namespace {

struct Outcome {
  enum class Kind { kOk, kCancelled, kFailed } kind = Kind::kOk;
  std::function<void()> apply;
  QString message;
};

}  // namespace

JobRunner::JobRunner(QObject* parent) : QObject(parent), state_(std::make_shared<State>()) {}

JobRunner::~JobRunner() {
  if (state_->running) {
    state_->token.Cancel();
    // The worker holds only shared state and a QPointer, so it may finish after us.
  }
}

bool JobRunner::Start(const QString& name, Work work) {
  if (state_->running) return false;
  state_->running = true;
  state_->name = name;
  state_->token = CancellationToken();
  std::shared_ptr<State> state = state_;
  QPointer<JobRunner> self(this);
  Progress progress(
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
                s = QString::fromStdString(state->stage);
              }
              if (self && state->running) emit self->ProgressChanged(f, s);
            },
            Qt::QueuedConnection);
      },
      state_->token);

  auto* watcher = new QFutureWatcher<Outcome>(this);
  connect(watcher, &QFutureWatcher<Outcome>::finished, this, [this, watcher, name] {
    Outcome outcome = watcher->result();
    watcher->deleteLater();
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
  });
  watcher->setFuture(QtConcurrent::run([work = std::move(work), progress]() -> Outcome {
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
  }));
  LogInfo(name.toStdString() + ": started");
  emit Started(name);
  return true;
}

void JobRunner::Cancel() {
  if (state_->running) state_->token.Cancel();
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

Progress ProgressOnBar(QProgressBar* bar, CancellationToken token) {
  QPointer<QProgressBar> target(bar);
  return Progress(
      [target](double fraction, const std::string& stage) {
        QMetaObject::invokeMethod(
            target,
            [target, fraction, stage] {
              if (!target) return;
              target->setValue(static_cast<int>(1000 * std::clamp(fraction, 0.0, 1.0)));
              target->setFormat(QString::fromStdString(stage) + " %p%");
            },
            Qt::QueuedConnection);
      },
      std::move(token));
}

}  // namespace viewseq::widgets
