// Reading and writing RN-Net model files (format: pipeline/rnnet/README.md, "Model file").
#pragma once

#include <cstdint>
#include <string>

#include "pipeline/rnnet/graph.h"

namespace rig::rnnet {

inline constexpr char kModelMagic[8] = {'R', 'N', 'N', 'E', 'T', 'M', 'D', 'L'};
inline constexpr uint32_t kModelVersion = 1;
inline constexpr size_t kModelHeaderSize = 24;  // magic, version, crc32, payload length

// Throws rig::Error naming `path` for a missing file, wrong magic, unsupported version,
// truncated or over-long file, checksum mismatch, malformed JSON or an inconsistent graph.
Graph readModelFile(const std::string& path);

// Writes atomically (temporary file + rename).
void writeModelFile(const std::string& path, const Graph& graph);

}  // namespace rig::rnnet
