// Linked browsing in the studio's window with synthetic input events: a click on a keyframe
// shows its acquisition image, a click on a map point the images that observed it (the point
// marked), and the Images dock's time scrubber moves a marker along the acquisition run and
// shows that frame's image.
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QAction>
#include <QDockWidget>
#include <QListWidget>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QThread>
#include <QWheelEvent>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "engine/io/dataset.h"
#include "engine/mapping/map.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/image_browser.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"

namespace viewseq::widgets {

class ImageBrowserTest : public QObject {
  Q_OBJECT

 private:
  testing::OwnCache cache_;

  static QPoint At(MapView* view, const Eigen::Vector3d& p) {
    const auto q = view->ProjectToWidget(p);
    return q ? q->toPoint() : QPoint(-1, -1);
  }

  // Pixels of `image` within `tolerance` of `colour` in the box of `radius` around `at`.
  static int CountNear(const QImage& image, QPoint at, int radius, const QColor& colour,
                       int tolerance) {
    int n = 0;
    for (int y = std::max(0, at.y() - radius); y < std::min(image.height(), at.y() + radius); ++y) {
      for (int x = std::max(0, at.x() - radius); x < std::min(image.width(), at.x() + radius);
           ++x) {
        const QColor c = image.pixelColor(x, y);
        n += std::abs(c.red() - colour.red()) <= tolerance &&
             std::abs(c.green() - colour.green()) <= tolerance &&
             std::abs(c.blue() - colour.blue()) <= tolerance;
      }
    }
    return n;
  }

  // Holds the reads of a test's image loader until it is opened.
  struct Gate {
    std::mutex mutex;
    std::condition_variable changed;
    bool open = false;
    void Wait() {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait_for(lock, std::chrono::seconds(20), [this] { return open; });
    }
    void Set(bool value) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        open = value;
      }
      changed.notify_all();
    }
  };

  // Waits until the dock has read its image and thumbnails (they load in the background) and
  // shows the frame asked for.
  static bool Loaded(ImageBrowser* browser) {
    return QTest::qWaitFor([browser] { return !browser->loading(); }, 10000) &&
           browser->shown_frame() == browser->current_frame();
  }

  // A window with the small campus mapped (24 frames of 256 px), shown at 1280x800.
  static void Mapped(MainWindow& w) {
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.StartSimulation(true);
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QVERIFY(w.CurrentMap() != nullptr && w.CurrentDataset() != nullptr);
  }

 private slots:
  // A cache of its own: the other studio tests clear theirs while they run (ctest -j).
  void initTestCase() { QVERIFY(cache_.Install()); }

  void KeyframeClickShowsItsImage() {
    MainWindow w(testing::SmallCampus(24, 256));
    Mapped(w);
    MapView* view = w.map_view();
    auto* dock = w.findChild<QDockWidget*>(QStringLiteral("ImagesDock"));
    auto* browser = w.findChild<ImageBrowser*>();
    QVERIFY(dock && browser);
    QVERIFY(!dock->isVisible());
    // A keyframe whose glyph a click picks (not one of the acquisition route's locations).
    const Keyframe* chosen = nullptr;
    for (const Keyframe& k : w.CurrentMap()->keyframes) {
      const MapPick pick = view->PickAt(At(view, k.world_from_cam.translation));
      if (pick.kind == MapPick::Kind::kCamera && pick.id == k.id) chosen = &k;
    }
    QVERIFY(chosen != nullptr);
    QTest::mouseClick(view, Qt::LeftButton, {}, At(view, chosen->world_from_cam.translation));
    QVERIFY(dock->isVisible());
    QCOMPARE(browser->current_frame(), chosen->id);
    QVERIFY(Loaded(browser));
    const QImage expected(QString::fromStdString(chosen->image_path.string()));
    QVERIFY(!expected.isNull());
    QCOMPARE(browser->shown_image().convertToFormat(QImage::Format_RGB32),
             expected.convertToFormat(QImage::Format_RGB32));
    QVERIFY2(browser->caption().contains(QString::number(chosen->id)),
             qPrintable(browser->caption()));
    // The scrubber is at that frame, and the map marks it.
    QCOMPARE(browser->scrubber()->value(), browser->current_index());
    QVERIFY(view->frame_marker().has_value());
    QVERIFY((*view->frame_marker() - chosen->world_from_cam.translation).norm() < 1e-9);
    // Nothing was selected or edited: the click was not taken as a route's.
    QCOMPARE(w.route_editor()->selected_route(), -1);
    QVERIFY(w.routes()->undo_stack()->isClean());
  }

  void PointClickShowsTheImagesThatObservedIt() {
    MainWindow w(testing::SmallCampus(24, 256));
    Mapped(w);
    MapView* view = w.map_view();
    auto* browser = w.findChild<ImageBrowser*>();
    const Map& map = *w.CurrentMap();
    // A map point a click picks, on screen and seen by a keyframe.
    int chosen = -1;
    for (std::size_t i = 0; i < map.points.size() && chosen < 0; i += 7) {
      const QPoint at = At(view, map.points[i].point_in_world);
      if (!view->rect().contains(at)) continue;
      const MapPick pick = view->PickAt(at);
      if (pick.kind == MapPick::Kind::kPoint && pick.index == static_cast<int>(i) &&
          !KeyframesSeeing(map, map.points[i].point_in_world, map.points[i].observations).empty()) {
        chosen = static_cast<int>(i);
      }
    }
    QVERIFY(chosen >= 0);
    const Eigen::Vector3d p = map.points[chosen].point_in_world;
    QTest::mouseClick(view, Qt::LeftButton, {}, At(view, p));
    QVERIFY(w.findChild<QDockWidget*>(QStringLiteral("ImagesDock"))->isVisible());
    QListWidget* list = browser->sightings();
    QVERIFY(list->isVisible());
    QVERIFY(Loaded(browser));
    const int count = list->count();
    QVERIFY2(count >= 1 && count <= std::max(2, map.points[chosen].observations),
             qPrintable(QString::number(count)));
    QVERIFY2(browser->caption().contains(QStringLiteral("Map point %1").arg(chosen)),
             qPrintable(browser->caption()));
    // Every listed image sees the point (in front, inside), nearest first; the first is shown
    // with the point marked where it projects.
    double last = 0;
    for (int row = 0; row < count; ++row) {
      list->setCurrentRow(row);
      QVERIFY(Loaded(browser));
      const Keyframe* k = nullptr;
      for (const Keyframe& kf : map.keyframes) {
        if (kf.id == browser->current_frame()) k = &kf;
      }
      QVERIFY(k != nullptr);
      const Eigen::Vector3d in_cam = k->world_from_cam.Inverse() * p;
      QVERIFY(in_cam.norm() >= last - 1e-9);
      last = in_cam.norm();
      const auto pixel = k->camera.Project(in_cam);
      QVERIFY(pixel && k->camera.IsInside(*pixel));
      QVERIFY(browser->shown_marker().has_value());
      QVERIFY(std::abs(browser->shown_marker()->x() - pixel->x()) < 1e-6);
      QVERIFY(std::abs(browser->shown_marker()->y() - pixel->y()) < 1e-6);
      QCOMPARE(browser->shown_image().size(), QSize(k->camera.width(), k->camera.height()));
      QVERIFY((*view->frame_marker() - k->world_from_cam.translation).norm() < 1e-9);
    }
    // The marker is drawn over the image (cyan ring).
    auto* canvas = browser->findChild<QWidget*>();
    QVERIFY(canvas);
    QImage shot = browser->grab().toImage();
    int cyan = 0;
    for (int y = 0; y < shot.height(); ++y) {
      for (int x = 0; x < shot.width(); ++x) {
        const QColor c = shot.pixelColor(x, y);
        cyan += c.red() < 40 && c.green() > 210 && c.blue() > 230;
      }
    }
    QVERIFY2(cyan >= 20, qPrintable(QString::number(cyan)));
  }

  void ScrubberMovesTheMarkerAlongTheRun() {
    MainWindow w(testing::SmallCampus(24, 256));
    Mapped(w);
    MapView* view = w.map_view();
    auto* browser = w.findChild<ImageBrowser*>();
    auto* dock = w.findChild<QDockWidget*>(QStringLiteral("ImagesDock"));
    dock->toggleViewAction()->trigger();  // View > Images
    QVERIFY(dock->isVisible());
    QCoreApplication::processEvents();
    // The run is the acquisition's frames in order.
    const std::vector<RunFrame>& run = browser->run();
    QCOMPARE(static_cast<int>(run.size()), static_cast<int>(w.CurrentDataset()->frames.size()));
    QSlider* slider = browser->scrubber();
    QVERIFY(slider->isEnabled());
    QCOMPARE(slider->maximum(), static_cast<int>(run.size()) - 1);
    slider->setFocus();
    QTest::keyClick(slider, Qt::Key_Home);
    QTest::keyClick(slider, Qt::Key_Right);
    QCOMPARE(browser->current_index(), 1);
    QCOMPARE(browser->current_frame(), run[1].id);
    QVERIFY(Loaded(browser));
    QVERIFY((*view->frame_marker() - run[1].position).norm() < 1e-9);
    QCOMPARE(browser->shown_image().convertToFormat(QImage::Format_RGB32),
             QImage(run[1].image_path).convertToFormat(QImage::Format_RGB32));
    // Zoomed in on the run with the wheel (about the cursor), as a user would to follow it.
    const QPointF middle = At(view, 0.5 * (run.front().position + run.back().position));
    for (int notch = 0; notch < 10; ++notch) {
      QWheelEvent wheel(middle, view->mapToGlobal(middle), QPoint(), QPoint(0, 120), Qt::NoButton,
                        Qt::NoModifier, Qt::NoScrollPhase, false);
      QCoreApplication::sendEvent(view, &wheel);
    }
    const QColor cyan(26, 242, 255);
    const QPoint first = At(view, run[1].position);
    const QPoint end = At(view, run.back().position);
    // The run is long enough on screen for the marker to be told apart at both ends.
    QVERIFY2((first - end).manhattanLength() > 50,
             qPrintable(QString::number((first - end).manhattanLength())));
    // The marker (an arrow over its frame, in a ring) is drawn where the frame is; after End
    // it is at the last frame instead.
    QImage shot = view->Snapshot();
    const int first_before = CountNear(shot, first, 6, cyan, 40);
    const int end_before = CountNear(shot, end, 6, cyan, 40);
    QVERIFY2(first_before >= 40, qPrintable(QString::number(first_before)));
    QTest::keyClick(slider, Qt::Key_End);
    QCOMPARE(browser->current_index(), static_cast<int>(run.size()) - 1);
    QVERIFY((*view->frame_marker() - run.back().position).norm() < 1e-9);
    QVERIFY(Loaded(browser));
    QCOMPARE(browser->shown_image().convertToFormat(QImage::Format_RGB32),
             QImage(run.back().image_path).convertToFormat(QImage::Format_RGB32));
    shot = view->Snapshot();
    const int first_after = CountNear(shot, first, 6, cyan, 40);
    const int end_after = CountNear(shot, end, 6, cyan, 40);
    QVERIFY2(end_after >= 40 && end_after >= end_before + 20 && first_before >= first_after + 20,
             qPrintable(QStringLiteral("first %1 -> %2, end %3 -> %4")
                            .arg(first_before)
                            .arg(first_after)
                            .arg(end_before)
                            .arg(end_after)));
    // For a person to look at: the window with the dock and the marker.
    testing::GrabWindow(w).save(QStringLiteral(VIEWSEQ_TEST_OUTPUT_DIR "/images_dock.png"));
    // Closing the dock takes the marker off the map.
    dock->close();
    QVERIFY(!view->frame_marker().has_value());
  }

  // The scrubber never waits for a file: with reads held on the worker thread, thirty quick
  // steps move the scrubber, the caption and FrameShown (the map's marker) at once; the frames
  // passed while the first image is read are never read, and the last frame's image is the
  // one left shown.
  void ScrubbingLoadsInTheBackgroundAndTheNewestFrameWins() {
    QTemporaryDir dir;
    std::vector<RunFrame> run;
    for (int i = 0; i < 30; ++i) {
      QImage image(64, 32, QImage::Format_RGB32);
      image.fill(QColor(8 * i, 255 - 8 * i, 100));
      RunFrame f;
      f.id = 100 + i;
      f.timestamp = 0.5 * i;
      f.position = Eigen::Vector3d(i, 0, 0);
      f.image_path = dir.filePath(QStringLiteral("%1.png").arg(i));
      QVERIFY(image.save(f.image_path));
      run.push_back(f);
    }
    auto gate = std::make_shared<Gate>();
    auto reads = std::make_shared<std::vector<QString>>();  // the worker's, read after it
    auto mutex = std::make_shared<std::mutex>();
    auto off_gui = std::make_shared<std::atomic<int>>(0);
    QThread* gui = QThread::currentThread();
    ImageBrowser browser([=](const QString& path, int max_width) {
      {
        std::lock_guard<std::mutex> lock(*mutex);
        reads->push_back(path);
      }
      if (QThread::currentThread() != gui) ++*off_gui;
      gate->Wait();
      return ReadScaledImage(path, max_width);
    });
    auto read_count = [&] {
      std::lock_guard<std::mutex> lock(*mutex);
      return static_cast<int>(reads->size());
    };
    browser.resize(600, 300);
    browser.show();
    QVERIFY(QTest::qWaitForWindowExposed(&browser));
    QSignalSpy frames(&browser, &ImageBrowser::FrameShown);
    QSignalSpy images(&browser, &ImageBrowser::ImageShown);
    browser.SetRun(run);
    QVERIFY(browser.ShowFrame(run[0].id));  // returns with the read held
    QVERIFY(QTest::qWaitFor([&] { return read_count() == 1; }, 5000));
    QSlider* slider = browser.scrubber();
    slider->setFocus();
    for (int i = 1; i < 30; ++i) {
      QTest::keyClick(slider, Qt::Key_Right);
      QCOMPARE(browser.current_index(), i);
      QVERIFY2(browser.caption().contains(QStringLiteral("Frame %1 ").arg(run[i].id)),
               qPrintable(browser.caption()));
    }
    QCOMPARE(frames.count(), 1 + 1 + 29);  // SetRun's -1, then every frame at once
    QCOMPARE(frames.last().at(0).toInt(), 29);
    QVERIFY(browser.loading());
    QVERIFY(browser.shown_image().isNull());
    QCOMPARE(images.count(), 0);
    QCOMPARE(read_count(), 1);
    gate->Set(true);
    QVERIFY(Loaded(&browser));
    // Read: the first frame (already running) and the last; the 28 between were skipped.
    QCOMPARE(read_count(), 2);
    QCOMPARE(reads->back(), run.back().image_path);
    QCOMPARE(off_gui->load(), 2);
    QCOMPARE(browser.loader()->skipped(), 28u);
    QCOMPARE(images.count(), 2);
    QCOMPARE(images.last().at(0).toInt(), run.back().id);
    QCOMPARE(browser.shown_frame(), run.back().id);
    QCOMPARE(browser.shown_image().pixelColor(10, 10), QColor(8 * 29, 255 - 8 * 29, 100));
    // A load still running when the run is replaced by one without that frame is dropped.
    gate->Set(false);
    QTest::keyClick(slider, Qt::Key_Home);
    QVERIFY(QTest::qWaitFor([&] { return read_count() == 3; }, 5000));
    browser.SetRun({});
    gate->Set(true);
    QVERIFY(QTest::qWaitFor([&] { return !browser.loading(); }, 10000));
    QCOMPARE(images.count(), 2);
    QVERIFY(browser.shown_image().isNull());
    QCOMPARE(browser.shown_frame(), -1);
  }

  // Large photographs are scaled to 2048 pixels wide when read (on the worker).
  void LargeImagesAreReadScaled() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("wide.png"));
    QImage wide(4096, 64, QImage::Format_RGB32);
    wide.fill(Qt::red);
    QVERIFY(wide.save(path));
    const ScaledImage read = ReadScaledImage(path, 2048);
    QCOMPARE(read.image.size(), QSize(2048, 32));
    QCOMPARE(read.scale, 0.5);
    QVERIFY(ReadScaledImage(dir.filePath(QStringLiteral("missing.png")), 2048).image.isNull());
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::ImageBrowserTest)

#include "image_browser_test.moc"
