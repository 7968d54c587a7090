#include "dtg/hw/sim_backend/sim_backend.h"

#include "dtg/error.h"
#include "dtg/hw/sim_backend/first_order_world.h"
#include "dtg/hw/sim_backend/physics_world.h"
#include "dtg/request_checks.h"

namespace dtg::hw {

extern const char* const kEmbeddedTable2GyroYaml;  // embedded_table2_gyro.cc.in

sim::GyroDescription Table2SimGyro() {
  return sim::ParseGyroDescriptionYaml(kEmbeddedTable2GyroYaml,
                                       "data/gyros/table2.yaml (built into dtgcal)");
}

sim::GyroDescription LoadSimGyro(const std::string& gyro_file) {
  return gyro_file.empty() ? Table2SimGyro() : sim::ReadGyroDescriptionYaml(gyro_file);
}

void SimBackendOptions::Validate() const {
  CheckOneOf("sim.model", "sim_model", model, {"physics", "first-order"});
  rig.Validate();
}

std::unique_ptr<SimRig> MakeSimRig(const SimBackendOptions& options, const TestPlan& plan) {
  options.Validate();
  const sim::GyroDescription gyro = LoadSimGyro(options.gyro_file);
  FirstOrderWorld::StandAngles angles;
  if (!options.passport_file.empty())
    angles = sim::physics::MakePassportByIndex(
        plan, PassportAtPositions(ReadStandFile(options.passport_file), StandStopsOf(plan),
                                  options.passport_file));
  SimRigOptions rig = options.rig;
  rig.sample_rate_hz = plan.sample_rate_hz;
  std::unique_ptr<SimWorld> world;
  if (options.model == "physics") {
    sim::physics::GyroOnStandConfig config;
    config.gyro = gyro;
    config.site = options.site;
    config.passport = angles;
    config.seed = options.seed;
    world = std::make_unique<PhysicsWorld>(config);
  } else {  // first-order (Validate)
    FirstOrderWorldOptions first_order;
    first_order.seed = options.seed;
    world = std::make_unique<FirstOrderWorld>(gyro, options.site, angles, first_order);
  }
  return std::make_unique<SimRig>(std::move(world), gyro.id, rig);
}

}  // namespace dtg::hw
