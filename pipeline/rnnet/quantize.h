// The post-training int8 quantizer: calibrates activation ranges on representative inputs
// with the float model, then rewrites the graph with int8 weights and uint8 activations.
#pragma once

#include <string>
#include <vector>

#include "pipeline/rnnet/graph.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/tensor.h"

namespace rig::rnnet {

// Scheme (pipeline/rnnet/README.md, "Quantization"): inside the two U-Nets every activation is
// uint8, asymmetric, range = [min(0, observed min), max(0, observed max)] over all
// calibration inputs, scale = range / 255; weights int8 symmetric per output channel
// (scale = max |w| / 127, values in [-127, 127]); biases int32 in units of input scale x
// weight scale. The 3-channel head convolutions output float, so the pyramid sum, sigmoid
// and normalisation stay float. Quantize nodes are inserted where float values enter a net.
//
// The net's input channels (colour, depth, normals) share the first Quantize node's range. The
// depth channel (channel 3, x 0.25 - 1 after the input normalisation) can reach much further
// than the calibration rooms do: our stereo depth of glossy black surfaces triangulates the
// reflection, 25-40 m behind them, and the float net uses that as a cue. With depthMax > 0 the
// depth channel is scaled down in the input normalisation, by as much as it takes for depths
// up to depthMax to fit in the other channels' range, and the first convolution of each net
// takes the inverse scale on that channel's weights: the float graph computes the same, but int8
// no longer clips far depth (at the cost of a coarser depth step). 0 keeps the calibrated range.
struct QuantizeOptions {
  int threads = 1;
  float depthMax = 0;  // metres
};

Graph quantizeGraph(const Model& floatModel, const std::vector<Tensor>& calibrationInputs,
                    const QuantizeOptions& options);
inline Graph quantizeGraph(const Model& floatModel, const std::vector<Tensor>& calibrationInputs,
                           int threads = 1) {
  return quantizeGraph(floatModel, calibrationInputs, QuantizeOptions{threads, 0});
}

// The input rescaling described above on a float graph, returned as a new float graph; `scales`
// has one factor per input channel (1 = unchanged). Exposed for tests. Throws rig::Error when the
// normalised input feeds anything but the nets' first convolutions (directly or through an
// average pool).
Graph rescaleInputChannels(const Graph& floatGraph, const std::vector<float>& scales);

// The same, written to a model file (atomically).
void quantizeModelFile(const std::string& floatModelPath,
                       const std::vector<Tensor>& calibrationInputs, const std::string& outPath,
                       const QuantizeOptions& options);
inline void quantizeModelFile(const std::string& floatModelPath,
                              const std::vector<Tensor>& calibrationInputs,
                              const std::string& outPath, int threads = 1) {
  quantizeModelFile(floatModelPath, calibrationInputs, outPath, QuantizeOptions{threads, 0});
}

// Real range -> uint8 parameters (the rule above); exposed for tests.
QuantParams chooseQuantParams(float minValue, float maxValue);

}  // namespace rig::rnnet
