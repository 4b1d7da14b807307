#include "render/view/snapshot.h"

#include <filesystem>

#include "media/image_io.h"

namespace pushbench::render {

namespace fs = std::filesystem;

SnapshotCheck check_snapshot(const std::string& name, const draw::Image& actual,
                             const std::string& golden_dir, const std::string& out_dir, bool update,
                             int threshold, double max_fraction) {
  SnapshotCheck r;
  const fs::path golden = fs::path(golden_dir) / (name + ".png");
  if (update) {
    fs::create_directories(golden_dir);
    media::write_png(golden.string(), actual);
    r.ok = r.exact = true;
    r.message = "updated " + golden.string();
    return r;
  }
  if (!fs::exists(golden)) {
    r.message = golden.string() + " is missing: run scripts/update-snapshots.sh";
    return r;
  }
  const draw::Image expected = media::read_image(golden.string());
  if (media::image_hash(actual) == media::image_hash(expected)) {
    r.ok = r.exact = true;
    return r;
  }
  const media::ImageDiff d = media::compare_images(actual, expected, threshold);
  if (d.same_size && d.fraction() <= max_fraction) {
    r.ok = true;
    return r;
  }
  const fs::path out(out_dir);
  fs::create_directories(out);
  const std::string a = (out / (name + ".actual.png")).string(),
                    e = (out / (name + ".expected.png")).string(),
                    df = (out / (name + ".diff.png")).string();
  media::write_png(a, actual);
  media::write_png(e, expected);
  if (d.same_size) media::write_png(df, d.diff);
  r.message = name + ": " +
              (d.same_size ? std::to_string(d.differing) + " of " + std::to_string(d.total) +
                                 " pixels differ by more than " + std::to_string(threshold) +
                                 "/255 (max " + std::to_string(d.max_delta) + ")"
                           : std::string("size differs")) +
              "; see " + a + ", " + e + (d.same_size ? " and " + df : std::string());
  return r;
}

}  // namespace pushbench::render
