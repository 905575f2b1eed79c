#pragma once

#include <QPlainTextEdit>

#include "engine/core/log.h"

namespace viewseq::widgets {

// The log dock's contents, fed by the engine's log sink. InstallAsEngineSink() makes this
// panel the sink; messages from worker threads are queued to the GUI thread. The sink is
// removed when the panel is destroyed.
class LogPanel : public QPlainTextEdit {
  Q_OBJECT

 public:
  explicit LogPanel(QWidget* parent = nullptr);
  ~LogPanel() override;
  void InstallAsEngineSink();
  // Thread-safe: may be called from any thread.
  void Post(viewseq::LogLevel level, const QString& message);

 private:
  void Append(int level, const QString& message);
  bool installed_ = false;
};

}  // namespace viewseq::widgets
