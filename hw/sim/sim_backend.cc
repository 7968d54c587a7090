#include "hw/sim/sim_backend.h"

#include "dtg/error.h"
#include "hw/sim/first_order_world.h"
#include "hw/sim/physics_world.h"

namespace dtg::hw {

sim::GyroDescription Table2SimGyro() {
  sim::GyroDescription g;
  g.id = "table2";
  g.description = "seed Table 2 gyro (model.md section 7)";
  g.parameters.SetK((Eigen::Matrix2d() << 74.932, 1.502, -1.436, 74.437).finished());
  g.parameters.gdrift_deg_h_g = {2.050, 2.070, 0.279, 0.260};  // wgx, wgy, wkvx, wkvy
  g.w0_mean_deg_h = Eigen::Vector2d(-1.101, -0.881);
  g.noise.noise_current_sigma_mA = 0.002;
  g.noise.turn_on_spread_deg_h = 0.02;
  return g;
}

sim::GyroDescription LoadSimGyro(const std::string& gyro_file) {
  return gyro_file.empty() ? Table2SimGyro() : sim::ReadGyroDescriptionYaml(gyro_file);
}

std::unique_ptr<SimRig> MakeSimRig(const SimBackendOptions& options, const TestPlan& plan) {
  const sim::GyroDescription gyro = LoadSimGyro(options.gyro_file);
  FirstOrderWorld::StandAngles angles;
  if (!options.passport_file.empty())
    angles = physics::MakePassportByIndex(plan, ReadPassportJson(options.passport_file));
  SimRigOptions rig = options.rig;
  rig.sample_rate_hz = plan.sample_rate_hz;
  std::unique_ptr<SimWorld> world;
  if (options.model == "physics") {
    physics::GyroOnStandConfig config;
    config.gyro = gyro;
    config.site = options.site;
    config.passport = angles;
    config.seed = options.seed;
    world = std::make_unique<PhysicsWorld>(config);
  } else if (options.model == "first-order") {
    FirstOrderWorldOptions first_order;
    first_order.seed = options.seed;
    world = std::make_unique<FirstOrderWorld>(gyro, options.site, angles, first_order);
  } else {
    ThrowBadInput("sim.model", "sim model must be physics or first-order, not '" + options.model + "'");
  }
  return std::make_unique<SimRig>(std::move(world), gyro.id, rig);
}

}  // namespace dtg::hw
