// Binary PLY point-cloud writer (x, y, z float; red, green, blue uchar).
#pragma once

#include <string>

#include "pipeline/core/point_cloud.h"

namespace rig {

// Writes binary little-endian PLY; colours (linear RGB) are sRGB-encoded to 8 bits. Points
// without colours are written white.
void writePly(const std::string& path, const PointCloud& cloud);

}  // namespace rig
