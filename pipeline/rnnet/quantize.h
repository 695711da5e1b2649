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
Graph quantizeGraph(const Model& floatModel, const std::vector<Tensor>& calibrationInputs,
                    int threads = 1);

// The same, written to a model file (atomically).
void quantizeModelFile(const std::string& floatModelPath,
                       const std::vector<Tensor>& calibrationInputs, const std::string& outPath,
                       int threads = 1);

// Real range -> uint8 parameters (the rule above); exposed for tests.
QuantParams chooseQuantParams(float minValue, float maxValue);

}  // namespace rig::rnnet
