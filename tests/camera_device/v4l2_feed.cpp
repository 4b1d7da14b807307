// Test helper, not part of pushbench: plays a video file into a V4L2 video output device at its
// frame rate, in the pixel format and size that the capture side was set to. With vivid's
// loopback (output looped to capture) a program reading the capture device then sees the clip
// as a camera's frames.
//
// Usage: v4l2_feed OUTPUT_DEV CAPTURE_DEV CLIP SECONDS FPS STEP
// It waits for a reader to stream from CAPTURE_DEV at the clip's size, then writes
// every STEP-th frame of the clip (from the first) at FPS, over and over, for SECONDS. (A slow FPS
// lets a slow reader, such as one under software emulation, see every frame written.)
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

namespace {

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "v4l2_feed: %s: %s\n", what.c_str(),
               errno ? std::strerror(errno) : "failed");
  std::exit(2);
}

std::string fourcc_text(uint32_t f) {
  return {static_cast<char>(f & 0xff), static_cast<char>((f >> 8) & 0xff),
          static_cast<char>((f >> 16) & 0xff), static_cast<char>((f >> 24) & 0xff)};
}

// One grey frame in the device's pixel format. YUV carries limited-range luma (16-235), as a
// camera sends it; the reader's conversion back to grey then restores the levels.
void encode(const cv::Mat& grey, uint32_t fourcc, const v4l2_pix_format& pix,
            std::vector<uint8_t>& out) {
  out.assign(pix.sizeimage, 0);
  for (int y = 0; y < grey.rows; ++y) {
    const uint8_t* g = grey.ptr<uint8_t>(y);
    uint8_t* o = out.data() + static_cast<size_t>(y) * pix.bytesperline;
    for (int x = 0; x < grey.cols; ++x) {
      const auto luma = static_cast<uint8_t>(std::lround(16.0 + g[x] * 219.0 / 255.0));
      switch (fourcc) {
        case V4L2_PIX_FMT_GREY:
          o[x] = g[x];
          break;
        case V4L2_PIX_FMT_YUYV:
          o[2 * x] = luma;
          o[2 * x + 1] = 128;
          break;
        case V4L2_PIX_FMT_UYVY:
          o[2 * x] = 128;
          o[2 * x + 1] = luma;
          break;
        case V4L2_PIX_FMT_RGB24:
        case V4L2_PIX_FMT_BGR24:
          o[3 * x] = o[3 * x + 1] = o[3 * x + 2] = g[x];
          break;
        default:
          errno = 0;
          die("capture pixel format " + fourcc_text(fourcc) + " is not one this helper writes");
      }
    }
  }
}

/// Every STEP-th frame of the clip, grey (decoding is slow under emulation: done once, first).
std::vector<cv::Mat> decode_frames(cv::VideoCapture& video, const std::string& clip, int step) {
  long index = 0;
  std::vector<cv::Mat> frames;
  for (cv::Mat frame, grey; video.read(frame) && !frame.empty();) {
    if (index++ % step) continue;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    frames.push_back(grey.clone());
  }
  if (frames.empty()) die(clip + ": no frames");
  return frames;
}

/// The capture side's format once a reader streams from it at w x h. The reader sets the format,
/// then allocates buffers: wait for both. Another handle's buffers make VIDIOC_REQBUFS (count 0,
/// which claims nothing) fail with EBUSY.
v4l2_format wait_for_reader(const std::string& cap_dev, int w, int h) {
  const int cfd = open(cap_dev.c_str(), O_RDWR);
  if (cfd < 0) die(cap_dev);
  v4l2_format cap{};
  cap.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    v4l2_requestbuffers none{};
    none.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    none.memory = V4L2_MEMORY_MMAP;
    const bool busy = ioctl(cfd, VIDIOC_REQBUFS, &none) < 0 && errno == EBUSY;
    if (ioctl(cfd, VIDIOC_G_FMT, &cap) < 0) die(cap_dev + ": VIDIOC_G_FMT");
    if (busy && static_cast<int>(cap.fmt.pix.width) == w &&
        static_cast<int>(cap.fmt.pix.height) == h)
      break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) {
      errno = 0;
      die(cap_dev + (busy ? "" : ": not streaming") + ": " + std::to_string(cap.fmt.pix.width) +
          "x" + std::to_string(cap.fmt.pix.height) + " after 120 s, not the clip's " +
          std::to_string(w) + "x" + std::to_string(h));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  close(cfd);
  return cap;
}

/// The output device opened and set to the capture side's pixel format at w x h.
int open_output(const std::string& out_dev, int w, int h, uint32_t pixelformat, v4l2_format& fmt) {
  const int ofd = open(out_dev.c_str(), O_RDWR);
  if (ofd < 0) die(out_dev);
  fmt = {};
  fmt.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  fmt.fmt.pix.width = w;
  fmt.fmt.pix.height = h;
  fmt.fmt.pix.pixelformat = pixelformat;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (ioctl(ofd, VIDIOC_S_FMT, &fmt) < 0) die(out_dev + ": VIDIOC_S_FMT");
  if (fmt.fmt.pix.pixelformat != pixelformat || static_cast<int>(fmt.fmt.pix.width) != w ||
      static_cast<int>(fmt.fmt.pix.height) != h) {
    errno = 0;
    die(out_dev + ": refused " + fourcc_text(pixelformat) + " " + std::to_string(w) + "x" +
        std::to_string(h));
  }
  return ofd;
}

/// Streaming I/O with mmap'ed buffers, as players do (vivid refuses write() for some formats).
std::vector<std::pair<uint8_t*, size_t>> map_buffers(int ofd, const std::string& out_dev,
                                                     v4l2_requestbuffers& req) {
  req = {};
  req.count = 4;
  req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  req.memory = V4L2_MEMORY_MMAP;
  if (ioctl(ofd, VIDIOC_REQBUFS, &req) < 0 || req.count < 2) die(out_dev + ": VIDIOC_REQBUFS");
  std::vector<std::pair<uint8_t*, size_t>> maps;
  for (unsigned i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = req.type;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (ioctl(ofd, VIDIOC_QUERYBUF, &b) < 0) die(out_dev + ": VIDIOC_QUERYBUF");
    void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, ofd, b.m.offset);
    if (p == MAP_FAILED) die(out_dev + ": mmap");
    maps.emplace_back(static_cast<uint8_t*>(p), b.length);
  }
  return maps;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: v4l2_feed OUTPUT_DEV CAPTURE_DEV CLIP SECONDS FPS STEP\n");
    return 2;
  }
  const std::string out_dev = argv[1], cap_dev = argv[2], clip = argv[3];
  const double seconds = std::atof(argv[4]), fps = std::atof(argv[5]);
  const int step = std::atoi(argv[6]);
  if (!(seconds > 0 && fps > 0 && step >= 1)) {
    std::fprintf(stderr, "v4l2_feed: SECONDS and FPS must be positive, STEP at least 1\n");
    return 2;
  }
  cv::VideoCapture video(clip, cv::CAP_FFMPEG);
  if (!video.isOpened()) die(clip + ": cannot open");
  const int w = static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH));
  const int h = static_cast<int>(video.get(cv::CAP_PROP_FRAME_HEIGHT));
  const std::vector<cv::Mat> frames = decode_frames(video, clip, step);
  const v4l2_format cap = wait_for_reader(cap_dev, w, h);
  v4l2_format fmt;
  const int ofd = open_output(out_dev, w, h, cap.fmt.pix.pixelformat, fmt);
  std::fprintf(stderr, "v4l2_feed: %s -> %s, %dx%d %s, every %d. frame at %.1f fps\n", clip.c_str(),
               out_dev.c_str(), w, h, fourcc_text(fmt.fmt.pix.pixelformat).c_str(), step, fps);
  v4l2_requestbuffers req;
  const std::vector<std::pair<uint8_t*, size_t>> maps = map_buffers(ofd, out_dev, req);
  // Encoded once too; then each write is a copy.
  std::vector<std::vector<uint8_t>> encoded(frames.size());
  for (size_t i = 0; i < frames.size(); ++i)
    encode(frames[i], fmt.fmt.pix.pixelformat, fmt.fmt.pix, encoded[i]);
  long written = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / fps);
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    const std::vector<uint8_t>& buf = encoded[static_cast<size_t>(written) % encoded.size()];
    v4l2_buffer b{};
    b.type = req.type;
    b.memory = V4L2_MEMORY_MMAP;
    if (written < static_cast<long>(req.count)) {
      b.index = static_cast<unsigned>(written);     // first use of each buffer
    } else if (ioctl(ofd, VIDIOC_DQBUF, &b) < 0) {  // blocks until the device is done with one
      die(out_dev + ": VIDIOC_DQBUF");
    }
    std::memcpy(maps[b.index].first, buf.data(), std::min(buf.size(), maps[b.index].second));
    b.bytesused = static_cast<unsigned>(std::min(buf.size(), maps[b.index].second));
    b.field = V4L2_FIELD_NONE;
    if (ioctl(ofd, VIDIOC_QBUF, &b) < 0) die(out_dev + ": VIDIOC_QBUF");
    if (written == 0) {  // the first buffer is queued: start
      int type = req.type;
      if (ioctl(ofd, VIDIOC_STREAMON, &type) < 0) die(out_dev + ": VIDIOC_STREAMON");
    }
    ++written;
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * written));
  }
  std::fprintf(stderr, "v4l2_feed: wrote %ld frames\n", written);
  close(ofd);
  return 0;
}
