#pragma once

#include <QDialog>
#include <QString>

namespace viewseq::widgets {

// Versions of the libraries the studio runs on, one per line ("Qt 6.4.2").
QString LibraryVersions();

// Help > About: what the tool is, its version and the versions of Qt, VTK, OpenCV, libsvm,
// Eigen and OpenGV.
class AboutDialog : public QDialog {
  Q_OBJECT

 public:
  explicit AboutDialog(QWidget* parent = nullptr);
};

}  // namespace viewseq::widgets
