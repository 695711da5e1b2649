// SHA-256 checksums of files and buffers (OpenSSL), for manifests a user can verify with sha256sum.
#pragma once

#include <string>

namespace rig {

// Lower-case hex SHA-256 of the file's bytes; throws rig::Error naming the file if unreadable.
std::string sha256OfFile(const std::string& path);
std::string sha256OfBytes(const void* data, size_t size);

}  // namespace rig
