#pragma once

// Shared by the widget tests: the GL surface format the studio uses (set before the
// QApplication exists) and a main that runs one QtTest object.
#include <QApplication>
#include <QSurfaceFormat>
#include <QtTest>

namespace viewseq::widgets::testing {

inline void SetTestSurfaceFormat() {
  QSurfaceFormat format;
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSamples(0);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
}

}  // namespace viewseq::widgets::testing

#define VIEWSEQ_WIDGET_TEST_MAIN(TestClass)             \
  int main(int argc, char** argv) {                     \
    viewseq::widgets::testing::SetTestSurfaceFormat();  \
    QApplication app(argc, argv);                       \
    QApplication::setOrganizationName("viewseq-tests"); \
    TestClass test;                                     \
    return QTest::qExec(&test, argc, argv);             \
  }
