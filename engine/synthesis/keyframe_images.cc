#include "engine/synthesis/keyframe_images.h"

#include <list>
#include <mutex>
#include <unordered_map>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/parallel.h"

namespace viewseq {

struct KeyframeImages::Impl {
  struct Slot {
    std::mutex decoding;    // one decode of a slot at a time
    cv::Mat image, labels;  // guarded by Impl::mutex
    bool held = false;
    std::list<int>::iterator recent;  // in Impl::recent while held
  };
  std::vector<std::filesystem::path> image_paths;
  std::vector<std::filesystem::path> label_paths;
  std::vector<std::unique_ptr<Slot>> slots;
  bool has_labels = false;
  std::size_t budget = 0;  // 0: no bound
  mutable std::mutex mutex;
  std::list<int> recent;  // held slots read from files, the most recently used first
  std::size_t held_bytes = 0;

  static std::size_t BytesOf(const Slot& slot) {
    return slot.image.total() * slot.image.elemSize() +
           slot.labels.total() * slot.labels.elemSize();
  }

  // Under `mutex`: slot i's images, marked as the most recently used.
  std::pair<cv::Mat, cv::Mat> Held(int i) {
    Slot& slot = *slots[static_cast<std::size_t>(i)];
    if (budget > 0) recent.splice(recent.begin(), recent, slot.recent);
    return {slot.image, slot.labels};
  }

  // The images of keyframe i, decoded from their files unless held.
  std::pair<cv::Mat, cv::Mat> Get(int i) {
    Slot& slot = *slots[static_cast<std::size_t>(i)];
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (slot.held) return Held(i);
    }
    const std::lock_guard<std::mutex> decoding(slot.decoding);
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (slot.held) return Held(i);  // decoded by another thread meanwhile
    }
    const std::size_t index = static_cast<std::size_t>(i);
    cv::Mat image = cv::imread(image_paths[index].string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      throw IoError("cannot read keyframe image '" + image_paths[index].string() + "'");
    }
    cv::Mat labels;
    if (index < label_paths.size() && !label_paths[index].empty()) {
      labels = cv::imread(label_paths[index].string(), cv::IMREAD_UNCHANGED);
      if (labels.empty()) {
        throw IoError("cannot read keyframe label image '" + label_paths[index].string() + "'");
      }
      if (labels.channels() > 1) cv::extractChannel(labels, labels, 0);
      if (labels.depth() != CV_8U) labels.convertTo(labels, CV_8U);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    slot.image = image;
    slot.labels = labels;
    slot.held = true;
    held_bytes += BytesOf(slot);
    recent.push_front(i);
    slot.recent = recent.begin();
    // Over the budget: drop the least recently used (never the one just read). Headers
    // handed out keep their pixels alive.
    while (budget > 0 && held_bytes > budget && recent.size() > 1) {
      Slot& old = *slots[static_cast<std::size_t>(recent.back())];
      held_bytes -= BytesOf(old);
      old.image = cv::Mat();
      old.labels = cv::Mat();
      old.held = false;
      recent.pop_back();
    }
    return {image, labels};
  }
};

KeyframeImages::KeyframeImages(std::vector<std::filesystem::path> image_paths,
                               std::vector<std::filesystem::path> label_paths,
                               std::size_t budget_bytes)
    : impl_(std::make_unique<Impl>()) {
  impl_->image_paths = std::move(image_paths);
  impl_->label_paths = std::move(label_paths);
  impl_->budget = budget_bytes;
  impl_->has_labels = !impl_->label_paths.empty();
  for (const auto& p : impl_->label_paths) impl_->has_labels &= !p.empty();
  for (std::size_t i = 0; i < impl_->image_paths.size(); ++i) {
    impl_->slots.push_back(std::make_unique<Impl::Slot>());
  }
}

KeyframeImages::KeyframeImages(std::vector<cv::Mat> images, std::vector<cv::Mat> labels)
    : impl_(std::make_unique<Impl>()) {
  impl_->has_labels = !labels.empty() && labels.size() == images.size();
  for (std::size_t i = 0; i < images.size(); ++i) {
    auto slot = std::make_unique<Impl::Slot>();
    if (images[i].type() == CV_8UC1) {
      cv::cvtColor(images[i], slot->image, cv::COLOR_GRAY2BGR);
    } else if (images[i].type() == CV_8UC3) {
      slot->image = images[i];
    } else {
      throw InputError("keyframe image " + std::to_string(i) + " must be CV_8UC3 or CV_8UC1");
    }
    if (impl_->has_labels) {
      if (labels[i].type() != CV_8UC1 || labels[i].size() != images[i].size()) {
        throw InputError("keyframe label image " + std::to_string(i) +
                         " must be CV_8UC1 of the image's size");
      }
      slot->labels = labels[i];
    }
    slot->held = true;
    impl_->held_bytes += Impl::BytesOf(*slot);
    impl_->slots.push_back(std::move(slot));
  }
}

KeyframeImages::~KeyframeImages() = default;

std::size_t KeyframeImages::size() const { return impl_->slots.size(); }
bool KeyframeImages::has_labels() const { return impl_->has_labels; }

cv::Mat KeyframeImages::Image(int i) const { return impl_->Get(i).first; }

cv::Mat KeyframeImages::Labels(int i) const { return impl_->Get(i).second; }

void KeyframeImages::LoadAll() const {
  ParallelFor(size(), [this](std::size_t i) { impl_->Get(static_cast<int>(i)); });
}

std::size_t KeyframeImages::HeldBytes() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->held_bytes;
}

std::shared_ptr<KeyframeImages> KeyframeImagesForMap(const Map& map, const Dataset* dataset) {
  std::vector<std::filesystem::path> images, labels;
  bool all_labels = dataset != nullptr;
  // The label image of each frame index (the last frame of an index, as a scan would find).
  std::unordered_map<int, const std::filesystem::path*> label_of_frame;
  if (dataset) {
    for (const DatasetFrame& frame : dataset->frames) {
      if (frame.label_path) label_of_frame[frame.index] = &*frame.label_path;
    }
  }
  for (const Keyframe& keyframe : map.keyframes) {
    images.push_back(keyframe.image_path);
    const auto found = label_of_frame.find(keyframe.id);
    std::filesystem::path label = found != label_of_frame.end() ? *found->second : "";
    all_labels &= !label.empty();
    labels.push_back(label);
  }
  if (!all_labels) labels.clear();
  return std::make_shared<KeyframeImages>(std::move(images), std::move(labels));
}

}  // namespace viewseq
