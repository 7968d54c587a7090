// Builds the sim backend (the run's backend `sim`, and the emulator's device) from a gyro
// description, a site, an optional stand passport and a seed.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "dtg/hw/sim_backend/sim_rig.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/physics/gyro_on_stand.h"
#include "dtg/site.h"

namespace dtg::hw {

struct SimBackendOptions {
  std::string gyro_file;      // gyro description YAML; empty: the Table 2 gyro below
  std::string passport_file;  // stand passport JSON (dtg-stand-passport/1); empty: ideal stand
  Site site;
  std::uint64_t seed = 1;  // every random draw of the simulation comes from it
  // "physics": the dynamic model of src/dtg/sim/physics (default); "first-order": the static model
  // with a first-order loop (hw/dtg/hw/sim_backend/first_order_world.h), 10x faster, for long
  // studies.
  std::string model = "physics";
  SimRigOptions rig;  // its sample rate is the plan's (MakeSimRig)
  // Throws dtg::Error (bad input): `sim.model` naming the request field sim_model, and as
  // SimRigOptions::Validate does. MakeSimRig calls it.
  void Validate() const;
};

// The seed's Table 2 gyro: data/gyros/table2.yaml, compiled in at build time (hw/CMakeLists.txt),
// so that the simulator has it without the source tree and it cannot differ from the file.
sim::GyroDescription Table2SimGyro();

sim::GyroDescription LoadSimGyro(const std::string& gyro_file);

// `plan` maps the passport's labels to position codes; positions of the passport not in the plan
// are ignored (the stand has no labels of its own).
std::unique_ptr<SimRig> MakeSimRig(const SimBackendOptions& options, const TestPlan& plan);

// The dynamic model's configuration that MakeSimRig uses for the model "physics" (the gyro, the
// site, the passport by stand index, the seed); also what the emulator's simulated chip is wired
// to (hw/hil). Throws dtg::Error as MakeSimRig does for the files.
sim::physics::GyroOnStandConfig PhysicsConfigOf(const SimBackendOptions& options,
                                                const TestPlan& plan);

}  // namespace dtg::hw
