// Pairing the top and bottom cameras' frames by timestamp: pure logic, shared by the capture
// commands and the daemon.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rig::drivers {

struct FramePair {
  size_t top = 0;      // index into the top timestamps
  size_t bottom = 0;   // index into the bottom timestamps
  int64_t skewNs = 0;  // bottom - top
};

// Pairs frames that are each other's nearest neighbour in time and at most maxSkewNs apart.
// Both lists must be sorted. Each frame is in at most one pair; pairs come in time order.
std::vector<FramePair> pairFrames(const std::vector<int64_t>& topNs,
                                  const std::vector<int64_t>& bottomNs, int64_t maxSkewNs);

}  // namespace rig::drivers
