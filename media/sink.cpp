#include "media/sink.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/error.h"
#include "media/image_io.h"

namespace pushbench::media {

namespace fs = std::filesystem;

namespace {

void ensure_writable_dir(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  if (!fs::is_directory(d))
    throw InputError(what + ": cannot create directory '" + d.string() + "'");
  if (::access(d.c_str(), W_OK) != 0)
    throw InputError(what + ": directory '" + d.string() + "' is not writable");
}

class PngDirSink final : public FrameSink {
 public:
  explicit PngDirSink(const std::string& dir) : dir_(dir) { ensure_writable_dir(dir_, dir); }
  void write(const draw::Image& frame) override {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.png", frames_);
    write_png((dir_ / name).string(), frame);
    ++frames_;
  }
  void finish() override {}
  std::string path() const override { return dir_.string(); }

 private:
  fs::path dir_;
};

int fourcc_of(const std::string& s) { return cv::VideoWriter::fourcc(s[0], s[1], s[2], s[3]); }

/// Can this codec write this container here? Opens a tiny writer on a scratch file.
bool codec_opens(const fs::path& scratch, const std::string& fourcc) {
  bool ok = false;
  // FFmpeg and OpenCV print their own complaints about a codec to stderr; a probe is silent,
  // and the caller reports the failure in one line.
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, 2);
  {
    cv::VideoWriter w;
    ok = w.open(scratch.string(), cv::CAP_FFMPEG, fourcc_of(fourcc), 30.0, cv::Size(64, 64));
    if (ok) w.write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  }
  std::fflush(stderr);
  if (saved >= 0) ::dup2(saved, 2), ::close(saved);
  if (null >= 0) ::close(null);
  std::error_code ec;
  fs::remove(scratch, ec);
  return ok;
}

class VideoSink final : public FrameSink {
 public:
  VideoSink(const std::string& path, double fps, const std::string& fourcc)
      : final_(path), fps_(fps) {
    if (!(fps > 0.0))
      throw InputError("video frame rate must be positive, got " + std::to_string(fps));
    std::string ext = final_.extension().string();
    if (ext != ".mp4" && ext != ".avi") throw InputError(path + ": video must end in .mp4 or .avi");
    if (!fourcc.empty() && fourcc.size() != 4)
      throw InputError("codec '" + fourcc + "': a fourcc has four characters");
    ensure_writable_dir(final_.parent_path(), path);
    fourcc_ = !fourcc.empty() ? fourcc : ext == ".mp4" ? "avc1" : "MJPG";
    if (!codec_opens(temp_for(final_), fourcc_)) {
      if (!fourcc.empty() || ext != ".mp4")
        throw draw::RenderError(path + ": the video codec '" + fourcc_ + "' cannot be opened");
      final_.replace_extension(".avi");
      fourcc_ = "MJPG";
      note_ = "H.264 is not available here; writing MJPG to " + final_.string();
      if (!codec_opens(temp_for(final_), fourcc_))
        throw draw::RenderError(path + ": neither H.264 nor MJPG video can be opened");
    }
    temp_ = temp_for(final_);
  }
  ~VideoSink() override {
    if (!done_) {
      writer_.release();
      std::error_code ec;
      fs::remove(temp_, ec);
    }
  }
  void write(const draw::Image& frame) override {
    // H.264 in 4:2:0 wants even sizes: crop the odd row or column.
    const int w = frame.width & ~1, h = frame.height & ~1;
    if (!writer_.isOpened()) {
      if (!writer_.open(temp_.string(), cv::CAP_FFMPEG, fourcc_of(fourcc_), fps_, cv::Size(w, h)))
        throw draw::RenderError(final_.string() + ": the video codec '" + fourcc_ +
                                "' cannot be opened");
      width_ = w;
      height_ = h;
    }
    if (w != width_ || h != height_)
      throw draw::RenderError(final_.string() + ": frame size changed mid-video");
    cv::Mat rgba(frame.height, frame.width, CV_8UC4, const_cast<uint8_t*>(frame.rgba.data()));
    cv::cvtColor(rgba(cv::Rect(0, 0, w, h)), bgr_, cv::COLOR_RGBA2BGR);
    writer_.write(bgr_);
    ++frames_;
  }
  void finish() override {
    if (done_) return;
    if (frames_ == 0) throw draw::RenderError(final_.string() + ": no frames to write");
    writer_.release();
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec)
      throw InputError(final_.string() +
                       ": cannot move the finished video into place: " + ec.message());
    done_ = true;
  }
  std::string path() const override { return final_.string(); }
  std::string note() const override { return note_; }

 private:
  static fs::path temp_for(const fs::path& p) {
    // The container comes from the extension, so the temporary name keeps it.
    return p.parent_path() / ("." + p.stem().string() + ".part" + p.extension().string());
  }
  fs::path final_, temp_;
  double fps_;
  std::string fourcc_, note_;
  cv::VideoWriter writer_;
  cv::Mat bgr_;
  int width_ = 0, height_ = 0;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<FrameSink> make_png_sink(const std::string& dir) {
  return std::make_unique<PngDirSink>(dir);
}

std::unique_ptr<FrameSink> make_video_sink(const std::string& path, double fps,
                                           const std::string& fourcc) {
  return std::make_unique<VideoSink>(path, fps, fourcc);
}

bool h264_available() {
  return codec_opens(
      fs::temp_directory_path() / ("pushbench-h264-probe-" + std::to_string(::getpid()) + ".mp4"),
      "avc1");
}

}  // namespace pushbench::media
