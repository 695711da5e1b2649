// Tensor allocation through the per-run recycler.
#include "pipeline/rnnet/tensor.h"

#include <algorithm>

namespace rig::rnnet {

namespace {
thread_local TensorRecycler* installed = nullptr;
}  // namespace

TensorRecycler::Scope::Scope(TensorRecycler* recycler) : previous_(installed) {
  installed = recycler;
}
TensorRecycler::Scope::~Scope() {
  installed = previous_;
}
TensorRecycler* TensorRecycler::current() {
  return installed;
}

template <typename T>
std::vector<T> TensorRecycler::take(std::vector<std::vector<T>>& free, size_t n) {
  // Smallest free buffer with room enough; a bigger one is better than a fresh allocation.
  // Resizing within the capacity writes only elements beyond the old size (none when
  // shrinking), so a recycled buffer costs no pass over its memory (its old contents remain:
  // every op overwrites all of its output).
  auto best = free.end();
  for (auto it = free.begin(); it != free.end(); ++it)
    if (it->capacity() >= n && (best == free.end() || it->capacity() < best->capacity())) best = it;
  if (best == free.end()) return std::vector<T>(n);
  std::vector<T> v = std::move(*best);
  free.erase(best);
  v.resize(n);
  return v;
}

std::vector<float> TensorRecycler::takeFloats(size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  return take(floats_, n);
}
std::vector<uint8_t> TensorRecycler::takeBytes(size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  return take(bytes_, n);
}
void TensorRecycler::give(std::vector<float>&& v) {
  if (v.capacity() < 4096) return;
  std::lock_guard<std::mutex> lock(mutex_);
  floats_.push_back(std::move(v));
}
void TensorRecycler::give(std::vector<uint8_t>&& v) {
  if (v.capacity() < 16384) return;
  std::lock_guard<std::mutex> lock(mutex_);
  bytes_.push_back(std::move(v));
}

void TensorRecycler::give(Tensor&& t) {
  give(std::move(t.f));
  give(std::move(t.u8));
  t = Tensor();
}

Tensor Tensor::makeFloat(int h, int w, int c) {
  const size_t n = static_cast<size_t>(h) * w * c;
  Tensor t;
  t.height = h;
  t.width = w;
  t.channels = c;
  t.f = installed ? installed->takeFloats(n) : std::vector<float>(n);
  return t;
}

Tensor Tensor::makeQuantized(int h, int w, int c, QuantParams q) {
  const size_t n = static_cast<size_t>(h) * w * c;
  Tensor t;
  t.height = h;
  t.width = w;
  t.channels = c;
  t.quantized = true;
  t.q = q;
  t.u8 = installed ? installed->takeBytes(n) : std::vector<uint8_t>(n);
  return t;
}

}  // namespace rig::rnnet
