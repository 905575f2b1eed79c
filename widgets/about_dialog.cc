#include "widgets/about_dialog.h"

#include <QDialogButtonBox>
#include <QIcon>
#include <QLabel>
#include <QVBoxLayout>
#include <QtGlobal>

#include <Eigen/Core>
#include <libsvm/svm.h>
#include <opencv2/core/version.hpp>
#include <vtkVersion.h>

namespace viewseq::widgets {

QString LibraryVersions() {
  QStringList lines;
  lines << QStringLiteral("Qt %1").arg(QString::fromLatin1(qVersion()));
  lines << QStringLiteral("VTK %1").arg(QString::fromLatin1(vtkVersion::GetVTKVersion()));
  lines << QStringLiteral("OpenCV %1").arg(QString::fromLatin1(CV_VERSION));
  lines << QStringLiteral("libsvm %1.%2")
               .arg(libsvm_version / 100)
               .arg(libsvm_version % 100, 2, 10, QChar('0'));
  lines << QStringLiteral("Eigen %1.%2.%3")
               .arg(EIGEN_WORLD_VERSION)
               .arg(EIGEN_MAJOR_VERSION)
               .arg(EIGEN_MINOR_VERSION);
  return lines.join('\n');
}

AboutDialog::AboutDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("About ViewSeq Studio"));
  auto* layout = new QVBoxLayout(this);
  auto* icon = new QLabel(this);
  icon->setPixmap(QIcon(":/viewseq/viewseq-studio.svg").pixmap(64, 64));
  layout->addWidget(icon, 0, Qt::AlignHCenter);
  auto* text = new QLabel(this);
  text->setTextFormat(Qt::RichText);
  text->setText(
      tr("<h3>ViewSeq Studio %1</h3>"
         "<p>View sequence generation for view-based outdoor navigation: map a route, author "
         "new routes on the map, generate the views a robot will see and evaluate "
         "localisation with them.</p>")
          .arg(QStringLiteral(VIEWSEQ_VERSION)) +
      "<p>" + LibraryVersions().toHtmlEscaped().replace('\n', "<br>") + "</p>");
  text->setWordWrap(true);
  text->setAccessibleName(tr("About text"));
  layout->addWidget(text);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  layout->addWidget(buttons);
}

}  // namespace viewseq::widgets
