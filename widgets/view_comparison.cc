#include "widgets/view_comparison.h"

#include <QCheckBox>
#include <QCoreApplication>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QVBoxLayout>
#include <algorithm>
#include <string>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/synthesis/view_quality.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace {

// The image as shown: resized to `size` when it differs, so that the three columns are
// drawn at the same size.
cv::Mat AtSize(const cv::Mat& image, const cv::Size& size) {
  if (image.empty() || image.size() == size) return image;
  cv::Mat resized;
  cv::resize(image, resized, size, 0, 0, cv::INTER_AREA);
  return resized;
}

// Window rectangles scaled from one image size to another.
std::vector<cv::Rect> ScaleRects(const std::vector<cv::Rect>& rects, const cv::Size& from,
                                 const cv::Size& to) {
  if (from == to || from.width <= 0 || from.height <= 0) return rects;
  const double sx = static_cast<double>(to.width) / from.width;
  const double sy = static_cast<double>(to.height) / from.height;
  std::vector<cv::Rect> out;
  out.reserve(rects.size());
  for (const cv::Rect& r : rects) {
    const int x0 = static_cast<int>(std::lround(r.x * sx));
    const int y0 = static_cast<int>(std::lround(r.y * sy));
    const int x1 = static_cast<int>(std::lround((r.x + r.width) * sx));
    const int y1 = static_cast<int>(std::lround((r.y + r.height) * sy));
    out.emplace_back(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0));
  }
  return out;
}

// The class names of the legend (engine/core ObjectClassName), for lupdate.
[[maybe_unused]] const char* const kClassNames[] = {QT_TRANSLATE_NOOP("ObjectClass", "tree"),
                                                    QT_TRANSLATE_NOOP("ObjectClass", "building"),
                                                    QT_TRANSLATE_NOOP("ObjectClass", "uniform")};

QString LegendHtml() {
  QString html;
  for (ObjectClass c : {ObjectClass::kTree, ObjectClass::kBuilding, ObjectClass::kUniform}) {
    html += QStringLiteral(
                "<span style=\"color:%1; font-size:14pt\">&#9679;</span>&nbsp;%2"
                "&nbsp;&nbsp;&nbsp;")
                .arg(ObjectClassQColor(c).name(),
                     QCoreApplication::translate("ObjectClass",
                                                 std::string(ObjectClassName(c)).c_str()));
  }
  html += QObject::tr("sky: unmarked");
  return html;
}

}  // namespace

std::optional<double> LabelAgreement(const std::vector<ObjectClass>& a,
                                     const std::vector<ObjectClass>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return std::nullopt;
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i) same += a[i] == b[i] ? 1 : 0;
  return static_cast<double>(same) / static_cast<double>(n);
}

double ComputeSsim(const cv::Mat& a_bgr, const cv::Mat& b_bgr) {
  if (a_bgr.empty() || b_bgr.empty()) throw InputError("SSIM of an empty image");
  if (a_bgr.size() != b_bgr.size() || a_bgr.type() != b_bgr.type()) {
    throw InputError("SSIM of images of different size or type");
  }
  return Ssim(a_bgr, b_bgr);
}

void ComputeComparisonFigures(ComparisonLocation* location) {
  ComparedView& actual = location->actual;
  for (ComparedView* view : {&location->proposed, &location->scaled}) {
    view->ssim.reset();
    view->label_agreement.reset();
    if (actual.image_bgr.empty() || view->image_bgr.empty()) continue;
    view->ssim = ComputeSsim(AtSize(view->image_bgr, actual.image_bgr.size()), actual.image_bgr);
    view->label_agreement = LabelAgreement(view->window_classes, actual.window_classes);
  }
  actual.ssim.reset();
  actual.label_agreement.reset();
}

ViewComparison::ViewComparison(QWidget* parent) : QWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);  // the views get the width of the dock
  auto* top = new QHBoxLayout();
  title_ = new QLabel(tr("no location selected"), this);
  QFont bold = title_->font();
  bold.setBold(true);
  title_->setFont(bold);
  overlay_box_ = new QCheckBox(tr("Object labels"), this);
  overlay_box_->setChecked(overlay_visible_);
  overlay_box_->setFocusPolicy(Qt::NoFocus);
  auto* legend = new QLabel(LegendHtml(), this);
  legend->setTextFormat(Qt::RichText);
  legend->setObjectName(QStringLiteral("legend"));
  top->addWidget(title_);
  top->addStretch(1);
  top->addWidget(overlay_box_);
  top->addSpacing(12);
  top->addWidget(legend);
  layout->addLayout(top);

  auto* grid = new QGridLayout();
  grid->setHorizontalSpacing(4);
  const QString names[3] = {tr("Actual"), tr("Proposed"), tr("Scaling")};
  for (int c = 0; c < 3; ++c) {
    headers_[c] = new QLabel(names[c], this);
    headers_[c]->setAlignment(Qt::AlignCenter);
    headers_[c]->setFont(bold);
    canvases_[c] = new ViewCanvas(this);
    canvases_[c]->setFocusPolicy(Qt::NoFocus);
    canvases_[c]->installEventFilter(this);
    figures_[c] = new QLabel(this);
    figures_[c]->setAlignment(Qt::AlignCenter);
    grid->addWidget(headers_[c], 0, c);
    grid->addWidget(canvases_[c], 1, c);
    grid->addWidget(figures_[c], 2, c);
    grid->setColumnStretch(c, 1);
  }
  grid->setRowStretch(1, 1);
  layout->addLayout(grid, 1);
  connect(overlay_box_, &QCheckBox::toggled, this, &ViewComparison::SetOverlayVisible);
  Refresh();
}

void ViewComparison::SetLocations(std::vector<ComparisonLocation> locations) {
  locations_ = std::move(locations);
  const int previous = current_;
  current_ = locations_.empty() ? -1 : 0;
  Refresh();
  if (current_ != previous) emit CurrentLocationChanged(current_);
}

void ViewComparison::UpdateLocation(int index, ComparisonLocation location) {
  if (index < 0 || index >= LocationCount()) return;
  locations_[index] = std::move(location);
  if (index == current_) Refresh();
}

const ComparisonLocation* ViewComparison::CurrentLocation() const {
  return current_ >= 0 ? &locations_[current_] : nullptr;
}

QString ViewComparison::FiguresText(Column column) const { return figures_[column]->text(); }

void ViewComparison::SetCurrentIndex(int index) {
  if (locations_.empty()) return;
  index = std::clamp(index, 0, LocationCount() - 1);
  if (index == current_) return;
  current_ = index;
  Refresh();
  emit CurrentLocationChanged(current_);
}

void ViewComparison::SetOverlayVisible(bool visible) {
  overlay_visible_ = visible;
  if (overlay_box_->isChecked() != visible) overlay_box_->setChecked(visible);
  for (ViewCanvas* canvas : canvases_) canvas->SetMarkersVisible(visible);
}

bool ViewComparison::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Resize) SyncDisplaySize();
  return QWidget::eventFilter(watched, event);
}

// Column widths may differ by a pixel; all three images are fitted into the smallest box.
void ViewComparison::SyncDisplaySize() {
  for (ViewCanvas* canvas : canvases_) {
    if (!canvas) return;
  }
  QSize box = canvases_[0]->size();
  for (ViewCanvas* canvas : canvases_) box = box.boundedTo(canvas->size());
  for (ViewCanvas* canvas : canvases_) canvas->SetDisplaySize(box);
}

void ViewComparison::Next() { SetCurrentIndex(current_ + 1); }
void ViewComparison::Previous() { SetCurrentIndex(current_ - 1); }

void ViewComparison::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Right:
    case Qt::Key_PageDown:
    case Qt::Key_Down:
      Next();
      break;
    case Qt::Key_Left:
    case Qt::Key_PageUp:
    case Qt::Key_Up:
      Previous();
      break;
    case Qt::Key_Home:
      SetCurrentIndex(0);
      break;
    case Qt::Key_End:
      SetCurrentIndex(LocationCount() - 1);
      break;
    case Qt::Key_L:
      SetOverlayVisible(!overlay_visible_);
      break;
    default:
      QWidget::keyPressEvent(event);
      return;
  }
  event->accept();
}

void ViewComparison::Refresh() {
  const ComparisonLocation* location = CurrentLocation();
  if (!location) {
    title_->setText(tr("no location selected"));
    for (int c = 0; c < 3; ++c) {
      canvases_[c]->SetImage(cv::Mat());
      canvases_[c]->SetWindows({});
      figures_[c]->clear();
    }
    return;
  }
  title_->setText(tr("%1 (%2 of %3)")
                      .arg(QString::fromStdString(location->name))
                      .arg(current_ + 1)
                      .arg(LocationCount()));
  const ComparedView* views[3] = {&location->actual, &location->proposed, &location->scaled};
  // Every column is drawn at the size of the proposed view (or the first available one).
  cv::Size common;
  for (const ComparedView* v : {views[1], views[2], views[0]}) {
    if (!v->image_bgr.empty()) {
      common = v->image_bgr.size();
      break;
    }
  }
  for (int c = 0; c < 3; ++c) {
    const ComparedView& view = *views[c];
    canvases_[c]->SetPlaceholder(c == kActual ? tr("no actual view") : tr("not generated"));
    canvases_[c]->SetImage(AtSize(view.image_bgr, common));
    canvases_[c]->SetWindows(view.image_bgr.empty()
                                 ? std::vector<cv::Rect>{}
                                 : ScaleRects(view.window_rects, view.image_bgr.size(), common));
    canvases_[c]->SetMarkers(view.window_classes);
    canvases_[c]->SetMarkersVisible(overlay_visible_);
    QString text;
    if (c == kActual) {
      text = view.image_bgr.empty() ? tr("no actual view: no figures") : tr("reference");
    } else if (view.image_bgr.empty()) {
      text = tr("not generated");
    } else {
      text = tr("SSIM %1   labels %2")
                 .arg(view.ssim ? QString::number(*view.ssim, 'f', 3) : QStringLiteral("-"))
                 .arg(view.label_agreement
                          ? QString::number(100.0 * *view.label_agreement, 'f', 1) + " %"
                          : QStringLiteral("-"));
    }
    figures_[c]->setText(text);
  }
}

}  // namespace viewseq::widgets
