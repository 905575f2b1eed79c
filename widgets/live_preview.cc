#include "widgets/live_preview.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QMetaObject>
#include <QVBoxLayout>
#include <exception>

#include "engine/core/error.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace {

constexpr std::size_t kMaxDeliveryTimes = 240;
constexpr std::size_t kMeanFrames = 20;

}  // namespace

PreviewGenerator MakeSynthesisPreviewGenerator(std::shared_ptr<const ViewSynthesizer> proposed,
                                               std::shared_ptr<const ScalingSynthesizer> scaling) {
  return [proposed = std::move(proposed),
          scaling = std::move(scaling)](const PreviewRequest& request) {
    const Rigid3d world_from_cam =
        WorldFromCamFromHeading(request.position_in_world, request.heading_rad);
    PreviewResult result;
    if (proposed) result.proposed_bgr = proposed->Generate(world_from_cam).image;
    if (scaling) result.scaled_bgr = scaling->Generate(world_from_cam).image;
    return result;
  };
}

PreviewWorker::PreviewWorker(PreviewGenerator generator, QObject* parent)
    : QObject(parent), generator_(std::move(generator)) {
  qRegisterMetaType<viewseq::widgets::PreviewResult>();
  qRegisterMetaType<viewseq::widgets::PreviewRequest>();
  thread_ = std::thread([this] { Run(); });
}

PreviewWorker::~PreviewWorker() { Stop(); }

void PreviewWorker::Request(PreviewRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    request.serial = next_serial_++;
    if (slot_) ++dropped_;  // the waiting request was never started: newest wins
    slot_ = request;
  }
  wake_.notify_one();
}

void PreviewWorker::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    slot_.reset();
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void PreviewWorker::Run() {
  for (;;) {
    PreviewRequest request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || slot_.has_value(); });
      if (stopping_) return;
      request = *slot_;
      slot_.reset();
    }
    PreviewResult result;
    const auto start = std::chrono::steady_clock::now();
    try {
      result = generator_(request);
    } catch (const std::exception& e) {
      result = PreviewResult();
      result.error = e.what();
    }
    result.request = request;
    result.generate_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Queued to the GUI thread; dropped by Qt if this object is destroyed first.
    QMetaObject::invokeMethod(
        this, [this, result = std::move(result)] { Deliver(result); }, Qt::QueuedConnection);
  }
}

void PreviewWorker::Deliver(const PreviewResult& result) {
  ++delivered_;
  delivery_times_.push_back(std::chrono::steady_clock::now());
  if (delivery_times_.size() > kMaxDeliveryTimes) delivery_times_.pop_front();
  generate_seconds_.push_back(result.generate_seconds);
  if (generate_seconds_.size() > kMeanFrames) generate_seconds_.pop_front();
  emit ResultReady(result);
}

double PreviewWorker::DeliveredRate(std::chrono::milliseconds window) const {
  if (delivery_times_.size() < 2) return 0;
  const auto now = std::chrono::steady_clock::now();
  const auto newest = delivery_times_.back();
  // Frames delivered within the window ending at the newest frame; the rate is measured
  // between the first and the last of them so an idle pause does not dilute it.
  if (now - newest > window) return 0;
  std::size_t first = delivery_times_.size() - 1;
  while (first > 0 && newest - delivery_times_[first - 1] <= window) --first;
  const std::size_t frames = delivery_times_.size() - 1 - first;
  const double span = std::chrono::duration<double>(newest - delivery_times_[first]).count();
  if (frames == 0 || span <= 0) return 0;
  return static_cast<double>(frames) / span;
}

double PreviewWorker::MeanGenerateSeconds() const {
  if (generate_seconds_.empty()) return 0;
  double sum = 0;
  for (double s : generate_seconds_) sum += s;
  return sum / static_cast<double>(generate_seconds_.size());
}

LivePreview::LivePreview(PreviewGenerator generator, QWidget* parent) : QWidget(parent) {
  worker_ = new PreviewWorker(std::move(generator), this);
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout();
  auto* proposed_column = new QVBoxLayout();
  auto* scaled_column = new QVBoxLayout();
  proposed_column->addWidget(new QLabel(tr("Proposed"), this), 0, Qt::AlignHCenter);
  proposed_ = new ViewCanvas(this);
  proposed_->SetPlaceholder(tr("drag a location on the map"));
  proposed_column->addWidget(proposed_, 1);
  scaled_column->addWidget(new QLabel(tr("Scaling"), this), 0, Qt::AlignHCenter);
  scaled_ = new ViewCanvas(this);
  scaled_->SetPlaceholder(tr("drag a location on the map"));
  scaled_column->addWidget(scaled_, 1);
  row->addLayout(proposed_column, 1);
  row->addLayout(scaled_column, 1);
  layout->addLayout(row, 1);
  rate_ = new QLabel(this);
  layout->addWidget(rate_);
  connect(worker_, &PreviewWorker::ResultReady, this, &LivePreview::Show);
}

LivePreview::~LivePreview() { worker_->Stop(); }

QString LivePreview::RateText() const {
  return tr("preview %1 views/s (generation %2 ms, %3 stale positions skipped)")
      .arg(worker_->DeliveredRate(), 0, 'f', 1)
      .arg(1000.0 * worker_->MeanGenerateSeconds(), 0, 'f', 0)
      .arg(worker_->DroppedCount());
}

void LivePreview::RequestPreview(int location_index, double x_m, double y_m, double z_m,
                                 double heading_rad) {
  PreviewRequest request;
  request.location_index = location_index;
  request.position_in_world = Eigen::Vector3d(x_m, y_m, z_m);
  request.heading_rad = heading_rad;
  Request(request);
}

void LivePreview::Request(const PreviewRequest& request) { worker_->Request(request); }

void LivePreview::Show(const PreviewResult& result) {
  last_ = result;
  if (result.error.empty()) {
    proposed_->SetImage(result.proposed_bgr);
    scaled_->SetImage(result.scaled_bgr);
  } else {
    proposed_->SetImage(cv::Mat());
    proposed_->SetPlaceholder(QString::fromStdString(result.error));
  }
  const QString text = RateText();
  rate_->setText(text);
  emit StatusMessage(text);
  emit PreviewShown(result);
}

}  // namespace viewseq::widgets
