// An activation tensor of the RN-Net runtime: NHWC (channels innermost), float or uint8.
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

#include "pipeline/rnnet/graph.h"

namespace rig::rnnet {

// Keeps the storage of freed tensors for the next ones of a run (and of later runs), so big
// activations do not return to the OS and fault their pages in again each time (which costs
// more than the arithmetic of the cheap full-resolution layers). Model::runTensor installs one
// on its thread for the duration of a run; Tensor::make* take from it when installed.
struct Tensor;

class TensorRecycler {
 public:
  std::vector<float> takeFloats(size_t n);
  std::vector<uint8_t> takeBytes(size_t n);
  void give(std::vector<float>&& v);
  void give(std::vector<uint8_t>&& v);
  void give(Tensor&& t);

  // Installs `recycler` for the calling thread until the scope ends.
  class Scope {
   public:
    explicit Scope(TensorRecycler* recycler);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    TensorRecycler* previous_;
  };
  static TensorRecycler* current();

 private:
  template <typename T>
  static std::vector<T> take(std::vector<std::vector<T>>& free, size_t n);
  std::mutex mutex_;
  std::vector<std::vector<float>> floats_;
  std::vector<std::vector<uint8_t>> bytes_;
};

struct Tensor {
  int height = 0, width = 0, channels = 0;
  bool quantized = false;
  QuantParams q;            // when quantized: real = q.scale * (u8 - q.zeroPoint)
  std::vector<float> f;     // float data, [y][x][c]
  std::vector<uint8_t> u8;  // quantized data, [y][x][c]

  size_t elements() const { return static_cast<size_t>(height) * width * channels; }
  // Zero-filled, except when a TensorRecycler is installed: then the contents are unspecified
  // (recycled), which is fine for the graph ops since each writes every output element.
  static Tensor makeFloat(int h, int w, int c);
  static Tensor makeQuantized(int h, int w, int c, QuantParams q);
};

}  // namespace rig::rnnet
