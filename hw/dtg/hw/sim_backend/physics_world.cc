#include "dtg/hw/sim_backend/physics_world.h"

namespace dtg::hw {

namespace {
sim::physics::Axis ToPhysics(StandAxis axis) {
  return axis == StandAxis::kXi ? sim::physics::Axis::kXi : sim::physics::Axis::kZ;
}
}  // namespace

PhysicsWorld::PhysicsWorld(const sim::physics::GyroOnStandConfig& config) : model_(config) {}

std::string PhysicsWorld::Description() const {
  return "dynamic sim (hw/physics: rate-sensor loop, drive, Geneva stand), gyro " +
         model_.config().gyro.id;
}

void PhysicsWorld::Step(double dt_s) {
  const double end_s = model_.time_s() + dt_s - 0.5 * model_.dt_s();
  while (model_.time_s() < end_s) {
    model_.Step();
    if (model_.AxisMoving(sim::physics::Axis::kXi) && (model_.LoopClosed() || model_.DriveOn()))
      ++unsafe_steps_;
  }
}

void PhysicsWorld::CommandMove(StandAxis axis, int index) {
  int target = index;
  if (axis == StandAxis::kZ) {
    // The platform turns without a stop: go the short way round the 8 slots.
    const int now = model_.AxisIndex(sim::physics::Axis::kZ);
    int d = ((index - now) % kZIndexCount + kZIndexCount) % kZIndexCount;
    if (d > kZIndexCount / 2) d -= kZIndexCount;
    target = now + d;
  }
  model_.MoveAxisToIndex(ToPhysics(axis), target);
}

PositionCode PhysicsWorld::Code() const {
  // The microswitches give the index modulo 8 (kNoCode between positions); the frame's range is
  // +-165 deg, so codes 5..7 are the negative indices -3..-1.
  const int xi = model_.PositionCode(sim::physics::Axis::kXi);
  const int z = model_.PositionCode(sim::physics::Axis::kZ);
  PositionCode code;
  code.xi_index = xi == sim::physics::StandAxisModel::kNoCode ? 99 : (xi > 4 ? xi - 8 : xi);
  code.z_index = z == sim::physics::StandAxisModel::kNoCode ? 99 : z;
  return code;
}

bool PhysicsWorld::Locked() const {
  return model_.Locked(sim::physics::Axis::kXi) && model_.Locked(sim::physics::Axis::kZ);
}

MotorState PhysicsWorld::Motor(StandAxis axis) const {
  return model_.AxisMoveDone(ToPhysics(axis)) ? MotorState::kIdle : MotorState::kMoving;
}

GyroStatus PhysicsWorld::Status() const {
  GyroStatus s;
  s.drive_on = model_.DriveOn();
  s.spun_up = model_.SpunUp();
  s.loop_closed = model_.LoopClosed();
  s.rotor_at_stop = model_.RotorAtStop();
  s.loop_saturated = model_.LoopSaturated();
  return s;
}

double PhysicsWorld::IndexStep_s() const {
  return 360.0 / model_.config().constants.stand.crank_rate_deg_s;
}

double PhysicsWorld::SpinUp_s() const { return model_.config().constants.drive.spin_up_s; }

}  // namespace dtg::hw
