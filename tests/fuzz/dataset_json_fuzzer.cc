// dataset.json of a dataset folder with three images (docs/formats.md, Dataset folder).
#include <opencv2/imgcodecs.hpp>

#include "engine/io/dataset_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool images = [] {
    for (int i = 0; i < 3; ++i) {
      viewseq::fuzz::WriteInput("", "ds/images/" + viewseq::DatasetImageName(i));
      cv::imwrite((viewseq::fuzz::Scratch() / "ds/images" / viewseq::DatasetImageName(i)).string(),
                  cv::Mat(8, 16, CV_8UC3, cv::Scalar(1, 2, 3)));
    }
    return true;
  }();
  (void)images;
  viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "ds/dataset.json");
  return viewseq::fuzz::Guard([&] { viewseq::ReadDataset(viewseq::fuzz::Scratch() / "ds"); });
}
