#pragma once

#include <QObject>
#include <QWidget>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"

class QLabel;

namespace viewseq::widgets {

class ViewCanvas;

// Where the dragged location currently is.
struct PreviewRequest {
  int location_index = -1;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  double heading_rad = 0;
  std::uint64_t serial = 0;  // set by PreviewWorker::Request, increasing
};

// The views generated for one request.
struct PreviewResult {
  PreviewRequest request;
  cv::Mat proposed_bgr;
  cv::Mat scaled_bgr;
  double generate_seconds = 0;  // wall time of the generator call
  std::string error;            // non-empty when the generator threw
};

// Produces both views for a request. Called on the worker thread only, one call at a time.
using PreviewGenerator = std::function<PreviewResult(const PreviewRequest&)>;

// A generator over the engine's synthesizers (either may be null): the proposed view from
// `proposed`, the scaled one from `scaling`, both at the level camera pose of the request
// (WorldFromCamFromHeading of its position and heading). Both synthesizers are const and
// thread-safe; they must outlive the generator's use (shared ownership).
PreviewGenerator MakeSynthesisPreviewGenerator(std::shared_ptr<const ViewSynthesizer> proposed,
                                               std::shared_ptr<const ScalingSynthesizer> scaling);

// One worker thread with a single "latest request" slot: Request() overwrites the slot, so
// while a frame is being generated only the newest position waits and stale positions are
// dropped, never queued. Results arrive on the GUI thread through ResultReady (queued).
// Request/Stop/rates: GUI thread. The generator runs on the worker thread.
class PreviewWorker : public QObject {
  Q_OBJECT

 public:
  explicit PreviewWorker(PreviewGenerator generator, QObject* parent = nullptr);
  ~PreviewWorker() override;

  // Stores the request in the slot (replacing any waiting one) and wakes the worker.
  void Request(PreviewRequest request);
  // Waits for the running frame and stops the thread; later requests are ignored.
  void Stop();

  // Frames delivered per second over the last `window` of wall time (0 without two frames).
  double DeliveredRate(std::chrono::milliseconds window = std::chrono::milliseconds(1000)) const;
  // Mean generator time in seconds over the last up to 20 frames.
  double MeanGenerateSeconds() const;
  std::uint64_t DeliveredCount() const { return delivered_; }
  // Requests overwritten in the slot before the worker took them.
  std::uint64_t DroppedCount() const { return dropped_; }

 signals:
  void ResultReady(const viewseq::widgets::PreviewResult& result);

 private:
  void Run();
  void Deliver(const PreviewResult& result);

  PreviewGenerator generator_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<PreviewRequest> slot_;
  bool stopping_ = false;
  std::uint64_t next_serial_ = 1;
  std::uint64_t delivered_ = 0;
  std::uint64_t dropped_ = 0;
  std::deque<std::chrono::steady_clock::time_point> delivery_times_;  // GUI thread
  std::deque<double> generate_seconds_;                               // GUI thread
  std::thread thread_;
};

// The live preview of a dragged location: the newest proposed and scaled views side by side
// and the measured preview rate ("preview 23.4 views/s"), which is also emitted for the
// status bar. Connect the map view's drag signal to RequestPreview. GUI thread only.
class LivePreview : public QWidget {
  Q_OBJECT

 public:
  explicit LivePreview(PreviewGenerator generator, QWidget* parent = nullptr);
  ~LivePreview() override;

  PreviewWorker* worker() const { return worker_; }
  // The last result shown (empty images before the first).
  const PreviewResult& LastResult() const { return last_; }
  QString RateText() const;

 public slots:
  void RequestPreview(int location_index, double x_m, double y_m, double z_m, double heading_rad);
  void Request(const viewseq::widgets::PreviewRequest& request);

 signals:
  // "preview 23.4 views/s (generation 31 ms)" while dragging; for the status bar.
  void StatusMessage(const QString& text);
  // A new pair of views was shown.
  void PreviewShown(const viewseq::widgets::PreviewResult& result);

 private:
  void Show(const PreviewResult& result);

  PreviewWorker* worker_ = nullptr;
  ViewCanvas* proposed_ = nullptr;
  ViewCanvas* scaled_ = nullptr;
  QLabel* rate_ = nullptr;
  PreviewResult last_;
};

}  // namespace viewseq::widgets

Q_DECLARE_METATYPE(viewseq::widgets::PreviewResult)
Q_DECLARE_METATYPE(viewseq::widgets::PreviewRequest)
