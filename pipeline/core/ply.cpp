// Binary PLY point-cloud writer.
#include "pipeline/core/ply.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"

namespace rig {

namespace {
uint8_t encode8(float linear) {
  const float c = std::isfinite(linear) ? std::clamp(linear, 0.f, 1.f) : 0.f;
  return static_cast<uint8_t>(std::lround(linearToSrgb(c) * 255.f));
}
}  // namespace

void writePly(const std::string& path, const PointCloud& cloud) {
  const bool hasColor = cloud.colors.size() == cloud.points.size();
  writeAtomically(path, [&](const std::string& tempPath) {
    std::ofstream out(tempPath, std::ios::binary);
    if (!out) throw Error(path + ": cannot open for writing");
    out << "ply\nformat binary_little_endian 1.0\ncomment 360 stereo rig point cloud, metres, "
           "top camera frame (x right, y down, z forward)\n"
        << "element vertex " << cloud.points.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    // PLY binary_little_endian: this writer assumes a little-endian host (x86-64, ARM64 Linux).
    std::vector<char> record(15);
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      std::memcpy(record.data(), cloud.points[i].data(), 12);
      for (int c = 0; c < 3; ++c) {
        record[12 + c] = static_cast<char>(hasColor ? encode8(cloud.colors[i][c]) : 255);
      }
      out.write(record.data(), 15);
    }
    out.flush();
    if (!out) throw Error(path + ": write failed");
  });
}

}  // namespace rig
