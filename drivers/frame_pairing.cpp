// Mutual-nearest-neighbour pairing of two sorted timestamp lists.
#include "drivers/frame_pairing.h"

#include <algorithm>
#include <cstdlib>

namespace rig::drivers {
namespace {

// Index of the element of `sorted` nearest to t (sorted must not be empty).
size_t nearest(const std::vector<int64_t>& sorted, int64_t t) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (it == sorted.begin()) return 0;
  if (it == sorted.end()) return sorted.size() - 1;
  const size_t after = static_cast<size_t>(it - sorted.begin());
  return (*it - t) < (t - *(it - 1)) ? after : after - 1;
}

}  // namespace

std::vector<FramePair> pairFrames(const std::vector<int64_t>& topNs,
                                  const std::vector<int64_t>& bottomNs, int64_t maxSkewNs) {
  std::vector<FramePair> pairs;
  if (topNs.empty() || bottomNs.empty()) return pairs;
  for (size_t t = 0; t < topNs.size(); ++t) {
    const size_t b = nearest(bottomNs, topNs[t]);
    if (nearest(topNs, bottomNs[b]) != t) continue;
    const int64_t skew = bottomNs[b] - topNs[t];
    if (std::llabs(skew) > maxSkewNs) continue;
    pairs.push_back({t, b, skew});
  }
  return pairs;
}

}  // namespace rig::drivers
