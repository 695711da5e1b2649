// RAII for C library handles: one deleter template, so every handle type is a unique_ptr.
#pragma once

#include <memory>

namespace rig::drivers {

// CHandle<gpiod_chip, gpiod_chip_close> owns a gpiod_chip* and closes it exactly once.
template <auto Release>
struct CDeleter {
  template <typename T>
  void operator()(T* handle) const {
    if (handle) Release(handle);
  }
};

template <typename T, auto Release>
using CHandle = std::unique_ptr<T, CDeleter<Release>>;

}  // namespace rig::drivers
