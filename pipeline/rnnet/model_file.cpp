// RN-Net model file: header (magic, version, CRC-32, length) + JSON graph + tensor blob.
#include "pipeline/rnnet/model_file.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/crc32.h"

namespace rig::rnnet {

namespace {

using nlohmann::json;

const std::map<std::string, OpType>& opsByName() {
  static const std::map<std::string, OpType> ops = {
      {"input_norm", OpType::InputNorm}, {"conv", OpType::Conv},
      {"maxpool", OpType::MaxPool},      {"avgpool", OpType::AvgPool},
      {"upsample", OpType::Upsample},    {"add", OpType::Add},
      {"sigmoid", OpType::Sigmoid},      {"normalize_facing", OpType::NormalizeFacing},
      {"quantize", OpType::Quantize}};
  return ops;
}

template <typename T>
const char* dtypeName();
template <>
const char* dtypeName<float>() {
  return "f32";
}
template <>
const char* dtypeName<int8_t>() {
  return "i8";
}
template <>
const char* dtypeName<int32_t>() {
  return "i32";
}

uint64_t readU64(const char* p) {
  uint64_t v = 0;
  std::memcpy(&v, p, 8);  // the format is little endian, as are x86-64 and ARM64 Linux
  return v;
}
uint32_t readU32(const char* p) {
  uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return v;
}

class Reader {
 public:
  Reader(const std::string& path, const char* blob, size_t blobSize)
      : path_(path), blob_(blob), blobSize_(blobSize) {}

  template <typename T>
  std::vector<T> tensor(const json& node, const char* key) const {
    if (!node.contains(key)) throw Error(path_ + ": node lacks tensor '" + key + "'");
    const json& ref = node.at(key);
    if (ref.at("dtype").get<std::string>() != dtypeName<T>())
      throw Error(path_ + ": tensor '" + key + "' must have dtype " + dtypeName<T>());
    uint64_t count = 1;
    for (const json& d : ref.at("shape")) {
      const auto extent = d.get<int64_t>();
      if (extent < 0 || extent > (int64_t{1} << 31)) throw Error(path_ + ": bad tensor shape");
      count *= static_cast<uint64_t>(extent);
    }
    const auto offset = ref.at("offset").get<uint64_t>();
    const auto bytes = ref.at("bytes").get<uint64_t>();
    if (bytes != count * sizeof(T) || offset > blobSize_ || bytes > blobSize_ - offset)
      throw Error(path_ + ": tensor '" + key + "' lies outside the file or has a wrong size");
    std::vector<T> values(count);
    if (bytes) std::memcpy(values.data(), blob_ + offset, bytes);
    return values;
  }

 private:
  std::string path_;
  const char* blob_;
  size_t blobSize_;
};

QuantParams quantParams(const json& j, const char* scaleKey, const char* zpKey) {
  return {j.at(scaleKey).get<float>(), j.at(zpKey).get<int32_t>()};
}

Node parseNode(const json& j, const Reader& reader, const std::string& path) {
  Node n;
  const auto name = j.at("op").get<std::string>();
  const auto it = opsByName().find(name);
  if (it == opsByName().end()) throw Error(path + ": unknown op '" + name + "'");
  n.op = it->second;
  n.inputs = j.at("in").get<std::vector<int>>();
  n.output = j.at("out").get<int>();
  n.net = j.value("net", std::string());
  n.k = j.value("k", 0);
  n.stride = j.value("stride", 1);
  n.pad = j.value("pad", 0);
  n.cin = j.value("cin", 0);
  n.cout = j.value("cout", 0);
  n.factor = j.value("factor", 0);
  n.relu = j.value("relu", false);
  n.eps = j.value("eps", 0.0f);
  switch (n.op) {
    case OpType::InputNorm:
      n.scale = j.at("scale").get<std::vector<float>>();
      n.shift = j.at("shift").get<std::vector<float>>();
      break;
    case OpType::Conv:
      n.quantized = j.value("quantized", false);
      if (n.quantized) {
        n.qweight = reader.tensor<int8_t>(j, "weight_q");
        n.qbias = reader.tensor<int32_t>(j, "bias_q");
        n.weightScale = reader.tensor<float>(j, "weight_scale");
        n.floatOutput = j.value("float_output", false);
        if (!n.floatOutput) n.outQ = quantParams(j, "out_scale", "out_zero_point");
      } else {
        n.weight = reader.tensor<float>(j, "weight");
        n.bias = reader.tensor<float>(j, "bias");
      }
      break;
    case OpType::Add:
      if (j.contains("out_scale")) n.outQ = quantParams(j, "out_scale", "out_zero_point");
      break;
    case OpType::Quantize:
      n.outQ = quantParams(j, "out_scale", "out_zero_point");
      break;
    default:
      break;
  }
  return n;
}

class Writer {
 public:
  template <typename T>
  json tensor(const std::vector<T>& values, std::vector<int64_t> shape) {
    json ref = {{"dtype", dtypeName<T>()},
                {"shape", shape},
                {"offset", blob.size()},
                {"bytes", values.size() * sizeof(T)}};
    const auto* bytes = reinterpret_cast<const char*>(values.data());
    blob.insert(blob.end(), bytes, bytes + values.size() * sizeof(T));
    return ref;
  }
  std::vector<char> blob;
};

json nodeJson(const Node& n, Writer& writer) {
  json j = {{"op", opName(n.op)}, {"in", n.inputs}, {"out", n.output}};
  if (!n.net.empty()) j["net"] = n.net;
  switch (n.op) {
    case OpType::InputNorm:
      j["scale"] = n.scale;
      j["shift"] = n.shift;
      break;
    case OpType::Conv: {
      j.update({{"k", n.k},
                {"stride", n.stride},
                {"pad", n.pad},
                {"cin", n.cin},
                {"cout", n.cout},
                {"relu", n.relu}});
      const std::vector<int64_t> wshape = {n.cout, n.k, n.k, n.cin};
      if (n.quantized) {
        j["quantized"] = true;
        j["weight_q"] = writer.tensor(n.qweight, wshape);
        j["bias_q"] = writer.tensor(n.qbias, {n.cout});
        j["weight_scale"] = writer.tensor(n.weightScale, {n.cout});
        j["float_output"] = n.floatOutput;
        if (!n.floatOutput)
          j.update({{"out_scale", n.outQ.scale}, {"out_zero_point", n.outQ.zeroPoint}});
      } else {
        j["weight"] = writer.tensor(n.weight, wshape);
        j["bias"] = writer.tensor(n.bias, {n.cout});
      }
      break;
    }
    case OpType::MaxPool:
      j.update({{"k", n.k}, {"stride", n.stride}, {"pad", n.pad}});
      break;
    case OpType::AvgPool:
      j["k"] = n.k;
      break;
    case OpType::Upsample:
      j["factor"] = n.factor;
      break;
    case OpType::Add:
      j["relu"] = n.relu;
      if (n.outQ.scale > 0)
        j.update({{"out_scale", n.outQ.scale}, {"out_zero_point", n.outQ.zeroPoint}});
      break;
    case OpType::NormalizeFacing:
      j["eps"] = n.eps;
      break;
    case OpType::Quantize:
      j.update({{"out_scale", n.outQ.scale}, {"out_zero_point", n.outQ.zeroPoint}});
      break;
    case OpType::Sigmoid:
      break;
  }
  return j;
}

}  // namespace

Graph readModelFile(const std::string& path) {
  requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw Error(path + ": read error");
  if (data.size() < kModelHeaderSize || std::memcmp(data.data(), kModelMagic, 8) != 0)
    throw Error(path + ": not an RN-Net model file (bad magic number)");
  const uint32_t version = readU32(data.data() + 8);
  if (version != kModelVersion)
    throw Error(path + ": unsupported RN-Net model file version " + std::to_string(version) +
                " (this build reads version " + std::to_string(kModelVersion) + ")");
  const uint32_t crc = readU32(data.data() + 12);
  const uint64_t payloadSize = readU64(data.data() + 16);
  const uint64_t actual = data.size() - kModelHeaderSize;
  if (payloadSize != actual)
    throw Error(path + ": truncated or over-long model file (header says " +
                std::to_string(payloadSize) + " payload bytes, file has " + std::to_string(actual) +
                ")");
  const char* payload = data.data() + kModelHeaderSize;
  if (crc32(payload, payloadSize) != crc)
    throw Error(path + ": model file is corrupted (CRC-32 mismatch)");
  if (payloadSize < 8) throw Error(path + ": model file payload too short");
  const uint64_t jsonSize = readU64(payload);
  if (jsonSize > payloadSize - 8) throw Error(path + ": bad JSON length in model file");

  Graph graph;
  try {
    const json j = json::parse(payload + 8, payload + 8 + jsonSize);
    const Reader reader(path, payload + 8 + jsonSize, payloadSize - 8 - jsonSize);
    graph.numValues = j.at("values").get<int>();
    graph.input = j.at("input").get<int>();
    graph.inputChannels = j.at("input_channels").get<int>();
    graph.reflectance = j.at("outputs").at("reflectance").get<int>();
    graph.normal = j.at("outputs").at("normal").get<int>();
    if (j.contains("config")) graph.configJson = j.at("config").dump();
    for (const json& node : j.at("nodes")) graph.nodes.push_back(parseNode(node, reader, path));
  } catch (const json::exception& e) {
    throw Error(path + ": malformed model graph: " + e.what());
  }
  validateGraph(graph, path);
  return graph;
}

void writeModelFile(const std::string& path, const Graph& graph) {
  validateGraph(graph, path);
  Writer writer;
  json j = {{"values", graph.numValues},
            {"input", graph.input},
            {"input_channels", graph.inputChannels},
            {"outputs", {{"reflectance", graph.reflectance}, {"normal", graph.normal}}},
            {"dtype", graph.isInt8() ? "int8" : "float"},
            {"config", json::parse(graph.configJson)}};
  json nodes = json::array();
  for (const Node& n : graph.nodes) nodes.push_back(nodeJson(n, writer));
  j["nodes"] = std::move(nodes);
  const std::string text = j.dump();

  std::vector<char> payload(8 + text.size() + writer.blob.size());
  const uint64_t jsonSize = text.size();
  std::memcpy(payload.data(), &jsonSize, 8);
  std::memcpy(payload.data() + 8, text.data(), text.size());
  if (!writer.blob.empty())
    std::memcpy(payload.data() + 8 + text.size(), writer.blob.data(), writer.blob.size());
  char header[kModelHeaderSize];
  std::memcpy(header, kModelMagic, 8);
  const uint32_t version = kModelVersion, crc = crc32(payload.data(), payload.size());
  const uint64_t payloadSize = payload.size();
  std::memcpy(header + 8, &version, 4);
  std::memcpy(header + 12, &crc, 4);
  std::memcpy(header + 16, &payloadSize, 8);
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(header, sizeof header);
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.close();
    if (!out) throw Error(tmp + ": write failed");
  });
}

}  // namespace rig::rnnet
