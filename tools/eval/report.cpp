// The outputs of `rig eval`: a plain-text table (metric x region) and a JSON file of every number.
#include "tools/eval/report.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"

namespace rig::eval {

namespace {

using nlohmann::json;

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

class Table {
 public:
  void row(const std::string& metric, const char* region, const std::string& value) {
    char line[256];
    std::snprintf(line, sizeof line, "%-40s %-6s %12s\n", metric.c_str(), region, value.c_str());
    text_ += line;
  }
  template <typename Score, typename Value>
  void regions(const std::string& metric, const RegionScores<Score>& scores, Value value) {
    row(metric, "full", value(scores.full));
    row(metric, "mid", value(scores.mid));
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

json filesJson(const FilePair& files) {
  return {{"pred", files.pred}, {"gt", files.gt}};
}

json depthJson(const DepthScores& scores) {
  return {{"abs_rel", scores.absRel},
          {"rmse_m", scores.rmse},
          {"delta1", scores.delta1},
          {"valid_share", scores.validShare},
          {"pixels", scores.pixels}};
}

}  // namespace

std::string formatReport(const EvalReport& report) {
  std::ostringstream out;
  const EvalFiles& files = report.files;
  out << "found:\n";
  auto found = [&out](const std::string& what, const FilePair& pair) {
    out << "  " << what << ": " << pair.pred << "  vs ground truth  " << pair.gt << "\n";
  };
  if (files.depth) found("depth", *files.depth);
  if (files.normal) found("normal", *files.normal);
  for (const NamedPair& entry : files.reflectance) found("reflectance " + entry.name, entry.files);
  for (const NamedPair& entry : files.lights) found("illumination " + entry.name, entry.files);
  if (!files.missing.empty()) {
    out << "not evaluated:\n";
    for (const std::string& line : files.missing) out << "  " << line << "\n";
  }

  Table table;
  table.row("metric", "region", "value");
  if (report.normalMae) {
    table.regions("normal MAE (degrees)", *report.normalMae,
                  [](double mae) { return fixed(mae, 3); });
  }
  for (const ReflectanceScore& score : report.reflectance) {
    table.regions("reflectance sMSE, " + score.name + " (sRGB [0,1])", score.smse,
                  [](double smse) { return fixed(smse, 5); });
    for (const SurfaceError& part : score.bySurface) {
      if (part.share == 0) continue;
      table.row("  of which " + part.surface + " (" + fixed(100 * part.share, 1) +
                    " % of pixels, truth " + fixed(part.truthMean, 3) + ", prediction " +
                    fixed(part.predictionMean, 3) + ")",
                "full", fixed(part.contribution, 5));
    }
  }
  if (report.depth) {
    table.regions("depth AbsRel", *report.depth,
                  [](const DepthScores& s) { return fixed(s.absRel, 4); });
    table.regions("depth RMSE (m)", *report.depth,
                  [](const DepthScores& s) { return fixed(s.rmse, 4); });
    table.regions("depth delta1 (share < 1.25)", *report.depth,
                  [](const DepthScores& s) { return fixed(s.delta1, 4); });
    table.regions("depth valid share", *report.depth,
                  [](const DepthScores& s) { return fixed(s.validShare, 4); });
  }
  for (const LightScore& score : report.lights) {
    const bool capped = score.psnrDb >= kPsnrCapDb;
    table.row("illumination PSNR (dB), " + score.name, "full",
              capped ? "cap " + fixed(kPsnrCapDb, 2) : fixed(score.psnrDb, 2));
  }
  out << "\n" << table.text();
  return out.str();
}

std::string reportJson(const EvalReport& report) {
  json root = json::object();
  if (report.depth) {
    json depth = filesJson(*report.files.depth);
    depth["full"] = depthJson(report.depth->full);
    depth["mid"] = depthJson(report.depth->mid);
    root["depth"] = depth;
  }
  if (report.normalMae) {
    json normal = filesJson(*report.files.normal);
    normal["mae_deg"] = {{"full", report.normalMae->full}, {"mid", report.normalMae->mid}};
    root["normal"] = normal;
  }
  json reflectance = json::object();
  for (const ReflectanceScore& score : report.reflectance) {
    json entry = filesJson(score.files);
    entry["smse"] = {{"full", score.smse.full}, {"mid", score.smse.mid}};
    if (!score.bySurface.empty()) {
      json split = json::object();
      for (const SurfaceError& part : score.bySurface) {
        split[part.surface] = {{"share", part.share},
                               {"truth_mean", part.truthMean},
                               {"prediction_mean", part.predictionMean},
                               {"smse_full", part.contribution}};
      }
      entry["smse_by_surface"] = split;
    }
    reflectance[score.name] = entry;
  }
  root["reflectance"] = reflectance;
  json lights = json::object();
  for (const LightScore& score : report.lights) {
    json entry = filesJson(score.files);
    entry["psnr_db"] = score.psnrDb;
    lights[score.name] = entry;
  }
  root["illumination"] = lights;
  root["psnr_cap_db"] = kPsnrCapDb;
  root["mid_rows_of_512"] = {72, 439};
  root["missing"] = report.files.missing;
  return root.dump(2) + "\n";
}

void writeReportJson(const std::string& path, const EvalReport& report) {
  const std::string text = reportJson(report);
  writeAtomically(path, [&](const std::string& temp) {
    std::ofstream file(temp, std::ios::binary);
    file << text;
    file.close();
    if (!file) throw Error(path + ": cannot write");
  });
}

}  // namespace rig::eval
