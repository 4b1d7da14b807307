#include "camera/video_source.h"

#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/error.h"
#include "media/image_io.h"

namespace pushbench::camera {

struct VideoSource::Impl {
  std::string source;  // as given, for messages
  cv::VideoCapture cap;
  cv::Mat bgr, grey;
};

VideoSource::VideoSource(const std::string& source, int width, int height)
    : impl_(std::make_unique<Impl>()) {
  impl_->source = source;
  const bool number =
      !source.empty() && source.find_first_not_of("0123456789") == std::string::npos;
  const bool device = number || source.rfind("/dev/", 0) == 0;
  is_file_ = !device;
  if (is_file_ && !std::filesystem::is_regular_file(source))
    throw InputError(source + ": no such video file");
  if (device && !number && !std::filesystem::exists(source))
    throw InputError(source + ": no such camera device");
  auto& cap = impl_->cap;
  const bool ok = number ? cap.open(std::stoi(source), cv::CAP_V4L2)
                         : cap.open(source, device ? cv::CAP_V4L2 : cv::CAP_FFMPEG);
  if (!ok || !cap.isOpened())
    throw InputError(source + ": cannot open " + (device ? "the camera" : "the video"));
  if (device && width > 0 && height > 0) {
    // V4L2 cameras start at a default size (OpenCV asks for 640x480); ask for the calibrated one.
    cap.set(cv::CAP_PROP_FRAME_WIDTH, width);
    cap.set(cv::CAP_PROP_FRAME_HEIGHT, height);
  }
}

VideoSource::~VideoSource() = default;

double VideoSource::fps() const {
  const double f = impl_->cap.get(cv::CAP_PROP_FPS);
  return f > 0 ? f : 30.0;
}

bool VideoSource::grab(double, GrayImage& out) {
  if (!impl_->cap.read(impl_->bgr) || impl_->bgr.empty()) return false;
  // libapriltag crashes on frames under 3 px high: a video of them is bad input.
  if (const std::string why = frame_size_problem(impl_->bgr.cols, impl_->bgr.rows); !why.empty())
    throw InputError(impl_->source + ": frame " + why);
  if (impl_->bgr.channels() == 1)
    impl_->grey = impl_->bgr;
  else
    cv::cvtColor(impl_->bgr, impl_->grey, cv::COLOR_BGR2GRAY);
  out.width = impl_->grey.cols;
  out.height = impl_->grey.rows;
  out.pixels.resize(static_cast<size_t>(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    std::copy_n(impl_->grey.ptr<uint8_t>(y), out.width,
                &out.pixels[static_cast<size_t>(y) * out.width]);
  out.time =
      is_file_ ? index_ / fps()
               : std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                     .count();
  ++index_;
  return true;
}

GrayImage read_gray(const std::string& path) {
  media::DecodedImage d = media::decode_image(path, true);
  GrayImage g;
  g.width = d.width;
  g.height = d.height;
  g.pixels = std::move(d.data);
  return g;
}

}  // namespace pushbench::camera
