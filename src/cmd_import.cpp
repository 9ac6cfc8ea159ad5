// rpr import: a URDF robot of R-P-R form as a model file of the scheme it has (docs/interop.md).
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "urdf_xml.hpp"

namespace rpr_tool {

namespace {

struct ImportOptions {
  std::string urdf;
  std::string out;
  std::string tip;
  std::string payload = "payload";
  std::string gravity;
  double tolerance = 1e-6;
};

std::string vector_text(const rpr::Vector3d& v) { return rpr::detail::format_vector(v); }

/// The joint bounds the file gives, for the report (the model file has no joint limits).
std::string bounds_text(const rpr::UrdfImport& im) {
  std::string out;
  static const char* const kUnits[3][3] = {{"rad", "rad/s", "N m"}, {"m", "m/s", "N"}, {"rad", "rad/s", "N m"}};
  for (int j = 0; j < 3; ++j) {
    const rpr::JointBounds& b = im.bounds;
    std::string joint;
    if (std::isfinite(b.position.lower(j)) || std::isfinite(b.position.upper(j)))
      joint += " range [" + format_g(b.position.lower(j)) + ", " + format_g(b.position.upper(j)) + "] " + kUnits[j][0];
    if (std::isfinite(b.velocity(j))) joint += " velocity " + format_g(b.velocity(j)) + " " + kUnits[j][1];
    if (std::isfinite(b.effort(j))) joint += " effort " + format_g(b.effort(j)) + " " + kUnits[j][2];
    if (!joint.empty()) out += "\n  '" + im.joints[j] + "':" + joint;
  }
  return out;
}

}  // namespace

void add_import_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<ImportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Read a URDF robot of R-P-R form (revolute, prismatic, revolute) and write the model file of the scheme whose "
      "geometry it has (docs/interop.md)");
  cmd->add_option("--urdf", opt->urdf, "URDF file")->required();
  cmd->add_option("--out", opt->out, "Model file to write (JSON)")->required();
  cmd->add_option("--tip", opt->tip,
                  "The link whose origin is the gripper (default: the one link fixed to link 3 that carries nothing "
                  "but the payload)");
  cmd->add_option("--payload", opt->payload, "The payload's link, fixed to link 3 (default: payload; absent: none)");
  cmd->add_option("--gravity", opt->gravity,
                  "gx,gy,gz: gravity in the URDF's root frame where the file has no <rpr:model> (default 0,0,-9.81)");
  cmd->add_option("--tolerance", opt->tolerance,
                  "How far the geometry may be from a scheme's: angles [rad], distances relative to the arm's size "
                  "(default 1e-6)");
  cmd->callback([&action, opt]() {
    action = [opt]() {
      require_positive_option(opt->tolerance, "--tolerance");
      rpr::UrdfImportOptions o;
      o.tip_link = opt->tip;
      o.payload_link = opt->payload;
      o.tolerance = opt->tolerance;
      if (!opt->gravity.empty()) o.gravity = parse_triplet(opt->gravity, "--gravity");
      const rpr::UrdfRobot robot = read_urdf_file(opt->urdf);
      rpr::UrdfImport im;
      try {
        im = rpr::from_urdf(robot, o);
      } catch (const rpr::UrdfError& e) {
        throw InputError(opt->urdf + ": " + e.what());
      }
      const ModelDescription m{im.scheme, im.parameters};
      AtomicOutput out(opt->out);
      std::fputs(pretty_json(model_to_json(m)).c_str(), out.file());
      out.commit();
      const std::string payload = im.payload.empty() ? "none" : "link '" + im.payload + "'";
      std::printf(
          "%s: scheme %d (within %s of its geometry); q1, q2, q3: joints '%s', '%s', '%s'; gripper: link "
          "'%s'; payload: %s\n",
          opt->urdf.c_str(), im.scheme, format_g(im.departure).c_str(), im.joints[0].c_str(), im.joints[1].c_str(),
          im.joints[2].c_str(), im.tip.c_str(), payload.c_str());
      std::printf("rpr's base frame in link '%s': origin %s, x0 %s, y0 %s, z0 %s; gravity %s in the base frame%s\n",
                  im.root.c_str(), vector_text(im.base.translation).c_str(),
                  vector_text(im.base.rotation.col(0)).c_str(), vector_text(im.base.rotation.col(1)).c_str(),
                  vector_text(im.base.rotation.col(2)).c_str(), vector_text(m.parameters.gravity).c_str(),
                  robot.rpr ? " (from <rpr:model>)" : "");
      // The model file has no joint limits: the bounds the URDF gives are reported, not written.
      const std::string bounds = bounds_text(im);
      if (!bounds.empty())
        std::printf("joint limits in the URDF (a model file has none; not written):%s\n", bounds.c_str());
      std::printf("wrote %s\n", opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace rpr_tool
