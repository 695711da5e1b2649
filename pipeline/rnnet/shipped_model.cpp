// The shipped-model search: the installed copy first, then the source tree's models/.
#include "pipeline/rnnet/shipped_model.h"

#include <filesystem>
#include <vector>

#include "pipeline/core/error.h"

namespace rig::rnnet {

std::string findShippedModel(const std::string& name, const std::string& context,
                             const std::string& advice) {
  std::vector<std::filesystem::path> places;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) places.push_back(exe.parent_path() / ".." / "share" / "rig" / "models" / name);
  places.push_back(std::filesystem::path(RIG_MODELS_DIR) / name);
  std::string tried;
  for (const auto& place : places) {
    if (std::filesystem::is_regular_file(place, ec)) return place.lexically_normal().string();
    tried += (tried.empty() ? "" : ", ") + place.lexically_normal().string();
  }
  throw Error(context + ": shipped model " + name + " not found (tried " + tried + ")" +
              (advice.empty() ? "" : "; " + advice));
}

}  // namespace rig::rnnet
