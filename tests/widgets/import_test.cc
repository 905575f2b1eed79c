// File > Import data: the dialog gives the request it shows; the job imports through the
// engine and ends with the dataset (and a COLMAP model's map) open on the map; refusals of
// `viewseq import` hold in the studio too.
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QTemporaryDir>
#include <QtTest>

#include <opencv2/imgcodecs.hpp>

#include "engine/io/atomic_file.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/import_dialog.h"
#include "widgets/map_view.h"
#include "widgets/studio_project.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

class ImportTest : public QObject {
  Q_OBJECT

 private:
  testing::OwnCache cache_;

  static StudioOptions SmallCampus() { return testing::SmallCampus(); }

  // A COLMAP project: images/ and sparse/0 with two images seeing three points.
  static fs::path WriteColmapProject(const fs::path& root) {
    fs::create_directories(root / "images");
    for (int i = 0; i < 2; ++i) {
      cv::imwrite((root / "images" / ("a" + std::to_string(i) + ".png")).string(),
                  cv::Mat(24, 32, CV_8UC3, cv::Scalar(20, 40, 60 + 50 * i)));
    }
    const fs::path model = root / "sparse" / "0";
    WriteFileAtomically(model / "cameras.txt", std::string("1 PINHOLE 32 24 30 30 16 12\n"));
    WriteFileAtomically(model / "images.txt",
                        std::string("1 1 0 0 0 0 0 0 1 a0.png\n16 12 1 19 12 2 16 15 3\n"
                                    "2 1 0 0 0 -1 0 0 1 a1.png\n10 12 1 13 12 2 10 15 3\n"));
    WriteFileAtomically(model / "points3D.txt", std::string("1 0 0 5 255 0 0 0.1 1 0 2 0\n"
                                                            "2 0.5 0 5 0 255 0 0.1 1 1 2 1\n"
                                                            "3 0 0.5 5 0 0 255 0.1 1 2 2 2\n"));
    return model;
  }

 private slots:
  // A cache of its own: main_window_test clears the shared one while it runs (ctest -j), and
  // the window here would load the campus from it.
  void initTestCase() { QVERIFY(cache_.Install()); }

  void DialogGivesTheRequestItShows() {
    ImportDialog dialog;
    ImportRequest r;
    r.kind = "video";
    r.source = "/data/walk.mp4";
    r.out = "/data/walk";
    r.options.every_s = 0.5;
    r.options.start_time_s = 12;
    r.options.gps = "/data/gps.csv";
    dialog.SetRequest(r);
    const ImportRequest back = dialog.request();
    QCOMPARE(QString::fromStdString(back.kind), QString("video"));
    QCOMPARE(QString::fromStdString(back.source.string()), QString("/data/walk.mp4"));
    QCOMPARE(QString::fromStdString(back.out.string()), QString("/data/walk"));
    QCOMPARE(back.options.every_s, 0.5);
    QCOMPARE(back.options.start_time_s, 12.0);
    QCOMPARE(QString::fromStdString(back.options.gps.string()), QString("/data/gps.csv"));
    QVERIFY(back.Problem().empty());
    r.kind = "tum";
    QVERIFY(QString::fromStdString(r.Problem()).contains("camera"));
  }

  void AColmapImportEndsWithTheDatasetAndItsMapOpen() {
    QTemporaryDir dir;
    const fs::path root = dir.path().toStdString();
    ImportRequest r;
    r.kind = "colmap";
    r.source = WriteColmapProject(root / "project");
    r.out = root / "scene";
    MainWindow w(SmallCampus());
    QVERIFY(w.StartImport(r));
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QCOMPARE(QString::fromStdString(w.project().io.dataset_dir.string()),
             QString::fromStdString(r.out.string()));
    QCOMPARE(QString::fromStdString(w.project().io.map_dir.string()),
             QString::fromStdString((root / "scene-map").string()));
    QCOMPARE(static_cast<int>(w.map_view()->scene().points.size()), 3);
    QVERIFY(!w.map_view()->scene().cameras.empty());
  }

  void WhatTheCommandLineRefusesIsRefusedBeforeTheJob() {
    QTemporaryDir dir;
    const fs::path root = dir.path().toStdString();
    fs::create_directories(root / "pano");
    ImportRequest r;
    r.source = root / "pano";
    r.out = root / "pano";
    MainWindow w(SmallCampus());
    QVERIFY(!w.StartImport(r));
    QVERIFY2(w.last_error().contains("is the input the source"), qPrintable(w.last_error()));
    // A failing import (panoramas that are not 2:1) shows the importer's error, writes nothing.
    cv::imwrite((root / "pano" / "x.png").string(), cv::Mat(30, 40, CV_8UC3));
    r.out = root / "ds";
    QVERIFY(w.StartImport(r));
    w.WaitForJobs();
    QVERIFY2(w.last_error().contains("not 2:1"), qPrintable(w.last_error()));
    QVERIFY(!fs::exists(root / "ds"));
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::ImportTest)

#include "import_test.moc"
