// Tests of the live preview's worker: the newest position wins, stale positions are dropped,
// the rate comes from delivered frames, generator errors are shown.
#include "widgets/live_preview.h"

#include <QSignalSpy>
#include <QTest>
#include <atomic>
#include <thread>

namespace viewseq::widgets {
namespace {

// A generator that takes `ms` per frame and encodes the request's x in the image.
PreviewGenerator SlowGenerator(int ms, std::atomic<int>* calls) {
  return [ms, calls](const PreviewRequest& request) {
    ++*calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    PreviewResult result;
    result.proposed_bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(request.position_in_world.x()));
    result.scaled_bgr = result.proposed_bgr.clone();
    return result;
  };
}

}  // namespace

class LivePreviewTest : public QObject {
  Q_OBJECT

 private slots:
  void NewestPositionWinsAndStalePositionsAreDropped() {
    std::atomic<int> calls{0};
    LivePreview preview(SlowGenerator(200, &calls));
    QSignalSpy shown(&preview, &LivePreview::PreviewShown);
    // A drag: 50 positions within a few milliseconds while each frame takes 200 ms.
    for (int i = 1; i <= 50; ++i) preview.RequestPreview(0, i, 0, 1.5, 0.0);
    for (int t = 0; t < 1000 && preview.LastResult().request.position_in_world.x() != 50; ++t) {
      QTest::qWait(5);
    }
    QCOMPARE(preview.LastResult().request.position_in_world.x(), 50.0);
    QCOMPARE(static_cast<int>(preview.LastResult().proposed_bgr.at<cv::Vec3b>(0, 0)[0]), 50);
    // Only the position taken at once and the newest one were generated.
    QVERIFY(calls.load() <= 3);
    QVERIFY(preview.worker()->DroppedCount() >= 47u);
    QTRY_COMPARE_WITH_TIMEOUT(static_cast<int>(preview.worker()->DeliveredCount()), calls.load(),
                              5000);
    // Results arrive in request order.
    std::uint64_t serial = 0;
    for (const auto& args : shown) {
      const auto result = args.at(0).value<PreviewResult>();
      QVERIFY(result.request.serial > serial);
      serial = result.request.serial;
    }
  }

  void RateIsMeasuredFromDeliveredFrames() {
    std::atomic<int> calls{0};
    LivePreview preview(SlowGenerator(20, &calls));
    QSignalSpy status(&preview, &LivePreview::StatusMessage);
    // Keep the slot full for about half a second, as a continuous drag does.
    const auto start = std::chrono::steady_clock::now();
    int i = 0;
    while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(500)) {
      preview.RequestPreview(0, ++i, 0, 1.5, 0.0);
      QTest::qWait(2);
    }
    QTest::qWait(300);
    QTRY_COMPARE_WITH_TIMEOUT(static_cast<int>(preview.worker()->DeliveredCount()), calls.load(),
                              5000);
    QVERIFY(status.count() >= 2);
    QCOMPARE(status.count(), calls.load());
    // Every frame took at least the generator's 20 ms; the rate is positive right after the
    // drag (its value depends on the machine and is measured by tests/bench, not here).
    QVERIFY(preview.worker()->MeanGenerateSeconds() >= 0.020);
    QVERIFY(preview.worker()->DeliveredRate(std::chrono::milliseconds(5000)) > 0.0);
    QVERIFY(status.last().at(0).toString().startsWith("preview "));
  }

  void GeneratorErrorsAreShownNotThrown() {
    LivePreview preview([](const PreviewRequest&) -> PreviewResult {
      throw std::runtime_error("no map point visible");
    });
    QSignalSpy shown(&preview, &LivePreview::PreviewShown);
    preview.RequestPreview(0, 0, 0, 1.5, 0.0);
    QVERIFY(shown.wait(5000));
    QCOMPARE(preview.LastResult().error, std::string("no map point visible"));
  }
};

}  // namespace viewseq::widgets

QTEST_MAIN(viewseq::widgets::LivePreviewTest)
#include "live_preview_test.moc"
