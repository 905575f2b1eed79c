#include "widgets/log_panel.h"

#include <QDateTime>
#include <QMetaObject>
#include <QPointer>

namespace viewseq::widgets {

LogPanel::LogPanel(QWidget* parent) : QPlainTextEdit(parent) {
  setReadOnly(true);
  setMaximumBlockCount(5000);
  setAccessibleName(tr("Log"));
  setToolTip(tr("Messages of the engine and of background jobs"));
  QFont mono("monospace");
  mono.setStyleHint(QFont::Monospace);
  setFont(mono);
}

LogPanel::~LogPanel() {
  if (installed_) SetLogSink(nullptr);
}

void LogPanel::InstallAsEngineSink() {
  QPointer<LogPanel> self(this);
  SetLogSink([self](LogLevel level, const std::string& message) {
    if (!self) return;
    const QString text = QString::fromStdString(message);
    QMetaObject::invokeMethod(
        self.data(),
        [self, level, text] {
          if (self) self->Append(static_cast<int>(level), text);
        },
        Qt::QueuedConnection);
  });
  installed_ = true;
}

void LogPanel::Post(LogLevel level, const QString& message) {
  QPointer<LogPanel> self(this);
  QMetaObject::invokeMethod(
      this,
      [self, level, message] {
        if (self) self->Append(static_cast<int>(level), message);
      },
      Qt::QueuedConnection);
}

void LogPanel::Append(int level, const QString& message) {
  const QString time = QDateTime::currentDateTime().toString("HH:mm:ss");
  const QString name = QString::fromLatin1(LogLevelName(static_cast<LogLevel>(level)));
  appendPlainText(QStringLiteral("%1 %2 %3").arg(time, name.leftJustified(7), message));
}

}  // namespace viewseq::widgets
