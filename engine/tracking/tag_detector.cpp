#include "engine/tracking/tag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include <algorithm>
#include <mutex>

#include "engine/core/error.h"

namespace pushbench {

namespace {

struct Family {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

Family family_of(const std::string& name) {
  if (name == "tag36h11") return {tag36h11_create, tag36h11_destroy};
  if (name == "tag36h10") return {tag36h10_create, tag36h10_destroy};
  if (name == "tag25h9") return {tag25h9_create, tag25h9_destroy};
  if (name == "tagStandard41h12") return {tagStandard41h12_create, tagStandard41h12_destroy};
  if (name == "tag16h5")
    throw InputError("family 'tag16h5' is refused: its false-positive rate is high");
  throw InputError("unknown AprilTag family '" + name +
                   "' (tag36h11, tag36h10, tag25h9, tagStandard41h12)");
}

}  // namespace

struct TagDetector::Impl {
  Family fam{};
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* td = nullptr;
  std::vector<uint8_t> scratch;  // region copies
};

TagDetector::TagDetector(const DetectorOptions& o) : options_(o), impl_(std::make_unique<Impl>()) {
  impl_->fam = family_of(o.family);
  if (!(o.decimate >= 1.0f && o.decimate <= 8.0f))
    throw InputError("quad_decimate: must be in [1, 8]");
  if (o.max_hamming < 0 || o.max_hamming > 2) throw InputError("max_hamming: must be 0, 1 or 2");
  if (o.min_contrast < 0 || o.min_contrast > 255)
    throw InputError("min_contrast: must be in [0, 255] grey levels");
  impl_->family = impl_->fam.create();
  impl_->td = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->td, impl_->family, o.max_hamming);
  impl_->td->quad_decimate = o.decimate;
  impl_->td->quad_sigma = o.sigma;
  impl_->td->refine_edges = o.refine_edges;
  impl_->td->qtp.min_white_black_diff = o.min_contrast;
  impl_->td->nthreads = std::max(1, o.threads);
}

TagDetector::~TagDetector() {
  apriltag_detector_destroy(impl_->td);
  impl_->fam.destroy(impl_->family);
}

namespace {

std::vector<TagDetection> run(apriltag_detector_t* td, const uint8_t* buf, int w, int h, int stride,
                              Vec2 offset) {
  image_u8_t im{w, h, stride, const_cast<uint8_t*>(buf)};
  zarray_t* found = apriltag_detector_detect(td, &im);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    TagDetection t;
    t.id = d->id;
    t.family = d->family->name;
    for (int k = 0; k < 4; ++k) t.corners[k] = Vec2{d->p[k][0], d->p[k][1]} + offset;
    t.centre = Vec2{d->c[0], d->c[1]} + offset;
    t.margin = d->decision_margin;
    t.hamming = d->hamming;
    out.push_back(t);
  }
  apriltag_detections_destroy(found);
  return out;
}

}  // namespace

std::vector<TagDetection> TagDetector::detect(const GrayImage& img) {
  // libapriltag crashes on frames under 3 px high; no tag fits in under 8 px anyway.
  if (img.width < kMinFrameSide || img.height < kMinFrameSide ||
      img.pixels.size() < size_t(img.width) * img.height)
    return {};
  return run(impl_->td, img.pixels.data(), img.width, img.height, img.width, {});
}

std::vector<TagDetection> TagDetector::detect(const GrayImage& img, PixelRect r) {
  r.x0 = std::clamp(r.x0, 0, img.width);
  r.x1 = std::clamp(r.x1, 0, img.width);
  r.y0 = std::clamp(r.y0, 0, img.height);
  r.y1 = std::clamp(r.y1, 0, img.height);
  if (r.x1 - r.x0 < 8 || r.y1 - r.y0 < 8) return {};
  // apriltag wants the region's rows contiguous in a buffer of its own (it may write padding).
  const int w = r.x1 - r.x0, h = r.y1 - r.y0;
  impl_->scratch.resize(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    std::copy_n(&img.pixels[static_cast<size_t>(r.y0 + y) * img.width + r.x0], w,
                &impl_->scratch[static_cast<size_t>(y) * w]);
  return run(impl_->td, impl_->scratch.data(), w, h, w, {double(r.x0), double(r.y0)});
}

TagPattern tag_pattern(const std::string& name, int id) {
  const Family fam = family_of(name);
  apriltag_family_t* f = fam.create();
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    const int n = static_cast<int>(f->ncodes);
    fam.destroy(f);
    throw InputError("marker id " + std::to_string(id) + " is outside family " + name + " (0.." +
                     std::to_string(n - 1) + ")");
  }
  // The library draws the tag from its code bits (white = 255); we keep its layout exactly.
  image_u8_t* im = apriltag_to_image(f, id);
  TagPattern p;
  p.width = f->total_width;
  p.border_width = f->width_at_border;
  p.cells.resize(static_cast<size_t>(p.width) * p.width);
  for (int y = 0; y < p.width; ++y)
    for (int x = 0; x < p.width; ++x) p.cells[y * p.width + x] = im->buf[y * im->stride + x] > 127;
  image_u8_destroy(im);
  fam.destroy(f);
  return p;
}

}  // namespace pushbench
