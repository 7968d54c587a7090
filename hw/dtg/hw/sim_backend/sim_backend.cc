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

namespace {
FirstOrderWorld::StandAngles AnglesOf(const SimBackendOptions& options, const TestPlan& plan) {
  if (options.passport_file.empty()) return {};
  return sim::physics::MakePassportByIndex(
      plan, PassportAtPositions(ReadStandFile(options.passport_file), StandStopsOf(plan),
                                options.passport_file));
}
}  // namespace

sim::physics::GyroOnStandConfig PhysicsConfigOf(const SimBackendOptions& options,
                                                const TestPlan& plan) {
  sim::physics::GyroOnStandConfig config;
  config.gyro = LoadSimGyro(options.gyro_file);
  config.site = options.site;
  config.passport = AnglesOf(options, plan);
  config.seed = options.seed;
  return config;
}

std::unique_ptr<SimRig> MakeSimRig(const SimBackendOptions& options, const TestPlan& plan) {
  options.Validate();
  SimRigOptions rig = options.rig;
  rig.sample_rate_hz = plan.sample_rate_hz;
  std::unique_ptr<SimWorld> world;
  std::string gyro_id;
  if (options.model == "physics") {
    const sim::physics::GyroOnStandConfig config = PhysicsConfigOf(options, plan);
    gyro_id = config.gyro.id;
    world = std::make_unique<PhysicsWorld>(config);
  } else {  // first-order (Validate)
    const sim::GyroDescription gyro = LoadSimGyro(options.gyro_file);
    gyro_id = gyro.id;
    FirstOrderWorldOptions first_order;
    first_order.seed = options.seed;
    world =
        std::make_unique<FirstOrderWorld>(gyro, options.site, AnglesOf(options, plan), first_order);
  }
  return std::make_unique<SimRig>(std::move(world), gyro_id, rig);
}

}  // namespace dtg::hw
