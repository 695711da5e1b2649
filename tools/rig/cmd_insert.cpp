// `rig insert`: a mirror and/or diffuse sphere rendered into the top image at a 3D point.
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/short_number.h"
#include "pipeline/envlight/near_field_light.h"
#include "pipeline/insert/sphere_insert.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"
#include "tools/rig/light_inputs.h"

namespace {

// The map a sphere reflects: the paper's working size; its diffuse irradiance is derived from
// the same map.
const cv::Size kMapSize(1024, 512);

// For --material both: the diffuse sphere sits beside the mirror one, 2.5 radii away sideways
// (horizontal, perpendicular to the line of sight), so the two can be compared in one picture.
Eigen::Vector3d besideCentre(const Eigen::Vector3d& at, double radius) {
  Eigen::Vector3d side = Eigen::Vector3d(0, -1, 0).cross(at);
  if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
  return at + side.normalized() * (2.5 * radius);
}

int runInsert(int argc, char** argv) {
  rig::cli::Options options(
      "insert",
      "Renders a mirror sphere, a diffuse grey sphere (albedo 0.8), or both side by side, of a "
      "given radius at a 3D point (top camera frame, metres) into the top image, lit by the "
      "illumination map at the sphere centre and occluded by nearer scene depth; sRGB PNG out.");
  options.required("top", "IMAGE", "top equirect image: linear EXR, or 8-bit sRGB PNG")
      .required("depth", "EXR", "radial depth of the top image (one channel, metres, 0 = none)")
      .required("at", "X,Y,Z", "sphere centre, in free space")
      .value("radius", "M", "sphere radius in metres", "0.1")
      .value("material", "mirror|diffuse|both", "what to insert", "both")
      .required("out", "COMPOSITE.PNG", "output composite (8-bit sRGB PNG)");
  if (!options.parse(argc, argv)) return 0;
  const std::string out = options.text("out");
  if (rig::cli::withExtension(out, ".png") != out) {
    throw rig::cli::UsageError("--out: '" + out + "' must end in .png");
  }
  const Eigen::Vector3d at = options.vector3("at");
  const double radius = options.positive("radius");
  const std::string material = options.text("material");
  if (material != "mirror" && material != "diffuse" && material != "both") {
    throw rig::cli::UsageError("--material: '" + material + "' is not mirror, diffuse or both");
  }
  const rig::cli::LightInputs in =
      rig::cli::loadLightInputs(options.text("top"), options.text("depth"));
  const rig::envlight::NearFieldLight light(in.linearTop, in.depth);

  std::vector<rig::insert::Sphere> spheres;
  const auto add = [&](const Eigen::Vector3d& centre, rig::insert::Material kind) {
    if (centre.norm() <= radius) {
      throw rig::Error("--radius " + rig::shortNumber(radius) +
                       " m: the sphere would contain the camera");
    }
    light.requireProbePoint(centre, radius);
    rig::insert::Sphere sphere;
    sphere.centre = centre;
    sphere.radius = radius;
    sphere.material = kind;
    // Splats: a mirror shows nearby surfaces magnified, where plain nearest lights leave the
    // background showing through; the cost (a few tens of ms) does not matter here.
    rig::envlight::MapOptions mapOptions;
    mapOptions.splat = true;
    sphere.illumination = light.illuminationMap(centre, kMapSize, mapOptions);
    spheres.push_back(std::move(sphere));
  };
  if (material != "diffuse") add(at, rig::insert::Material::Mirror);
  if (material == "diffuse") add(at, rig::insert::Material::Diffuse);
  if (material == "both") add(besideCentre(at, radius), rig::insert::Material::Diffuse);

  const cv::Mat composite = rig::insert::insertSpheres(in.linearTop, in.depth, spheres);
  rig::writePng(out, rig::linearToSrgb8(composite));
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("insert", "render mirror / diffuse spheres into the top image", runInsert);
