// Objects no parameter was tuned on: random simple polygons with a random mass
// distribution and marker place, seeded, for the held-out test of the learned method.
#pragma once

#include <cstdint>

#include "engine/scene/object_def.h"

namespace pushbench {

struct RandomObjectParams {
  double min_across = 0.10, max_across = 0.25;  // the outline's largest extent (m)
  int min_vertices = 6, max_vertices = 12;
};

/// The `index`-th object of the set drawn from `seed`: a star-shaped outline (vertices at
/// jittered angles about a centre, each at its own radius, so always simple and
/// counter-clockwise), one mass region (lighter or heavier, 0.3-4x), a marker anywhere its
/// square fits (3-5 cm), mass 0.15-0.5 kg and frictions near the paper objects'. Valid by
/// `validate`; the same seed and index give the same object.
ObjectDef random_object(uint64_t seed, int index, const RandomObjectParams& params = {});

/// `object` scaled by `k` about its body origin: outline, mass regions and the marker's place
/// scaled, the marker's size kept (the same tag) unless it no longer fits (then scaled too),
/// the mass by k^2 (the same density). Named
/// "<name>-x<k>". Throws InputError when the copy is not a valid object (a tag that no longer
/// fits).
ObjectDef scaled_object(const ObjectDef& object, double k);

}  // namespace pushbench
