#include "dtg/hw/hil/chip_on_stand.h"

#include <algorithm>
#include <cmath>

namespace dtg::hw::hil {

namespace {

using sim::physics::Axis;
using sim::physics::StandAxisModel;

constexpr std::uint8_t kPaint = 0xA5;

sim::physics::GyroOnStandConfig WithoutModelAdc(sim::physics::GyroOnStandConfig c) {
  c.gyro.noise.adc_bits = 0;  // the chip's converter quantises (Conditioning)
  c.gyro.noise.adc_range_mA = 0.0;
  return c;
}

// EEPROM 0..3 "DTG1", 4..19 the stand's serial, 20..35 the gyro's (board_config.h).
std::vector<std::uint8_t> Eeprom(const std::string& stand, const std::string& gyro) {
  std::vector<std::uint8_t> e(36, 0);
  const std::string magic = "DTG1";
  std::copy(magic.begin(), magic.end(), e.begin());
  std::copy_n(stand.begin(), std::min<std::size_t>(stand.size(), 16), e.begin() + 4);
  std::copy_n(gyro.begin(), std::min<std::size_t>(gyro.size(), 16), e.begin() + 20);
  return e;
}

}  // namespace

int Conditioning::Code(double J_mA) const {
  const double full = std::ldexp(1.0, bits);
  const double code = std::floor(full * Volts(J_mA) / aref_V);
  return static_cast<int>(std::clamp(code, 0.0, full - 1.0));
}

std::uint32_t Conditioning::SimavrMillivolts(int code) const {
  const auto aref_mV = static_cast<std::uint32_t>(std::lround(aref_V * 1000.0));
  const std::uint32_t top = (1u << bits) - 1u;  // simavr scales by 1023, not 1024
  return (static_cast<std::uint32_t>(code) * aref_mV + top - 1u) / top;
}

double Conditioning::Step_mA() const {
  return aref_V / std::ldexp(1.0, bits) / (gain * shunt_ohm * 1e-3);
}

ChipOnStand::ChipOnStand(const ChipOnStandOptions& o)
    : conditioning_(o.conditioning),
      model_(WithoutModelAdc(o.physics)),
      chip_(ChipOptions{o.elf, Eeprom(o.stand_serial, o.physics.gyro.id)}) {
  chip_.PaintSram(kPaint);
  // every input driven before the first instruction reads it
  DriveInputs();
  chip_.OnOutput('A', 0, [this](bool on) { model_.SetDrive(on); });
  chip_.OnOutput('A', 1, [this](bool closed) { model_.SetLoopClosed(closed); });
  for (int a = 0; a < 2; ++a) {
    const Axis axis = a == 0 ? Axis::kXi : Axis::kZ;
    auto apply = [this, a, axis] {
      model_.SetAxisMotor(axis, motor_run_[a] ? (motor_up_[a] ? 1 : -1) : 0);
    };
    chip_.OnOutput('A', 2 + 2 * a, [this, a, apply](bool run) {
      motor_run_[a] = run;
      apply();
    });
    chip_.OnOutput('A', 3 + 2 * a, [this, a, apply](bool up) {
      motor_up_[a] = up;
      apply();
    });
  }
  chip_.OnConversion([this](int channel) { return Convert(channel); });
  const auto step_cycles =
      static_cast<std::uint64_t>(std::lround(SimulatedChip::kClock_hz * model_.dt_s()));
  chip_.Every(step_cycles, [this] { StepPhysics(); });
}

void ChipOnStand::StepPhysics() {
  model_.Step();
  if (model_.AxisMoving(Axis::kXi) && (model_.LoopClosed() || model_.DriveOn())) ++unsafe_steps_;
  DriveInputs();
}

void ChipOnStand::DriveInputs() {
  // PORTC: xi code bits 0..2, xi lock 3, z code 4..6, z lock 7; PORTL: spun 0, stop 1, sat 2.
  // Active low; between positions the code switches are all open.
  std::uint8_t c = 0;
  for (int a = 0; a < 2; ++a) {
    const Axis axis = a == 0 ? Axis::kXi : Axis::kZ;
    const int code = model_.PositionCode(axis);
    std::uint8_t bits = code == StandAxisModel::kNoCode ? 0 : static_cast<std::uint8_t>(code & 7);
    if (model_.Locked(axis)) bits |= 0x08;
    c = static_cast<std::uint8_t>(c | (bits << (4 * a)));
  }
  const std::uint8_t l =
      static_cast<std::uint8_t>((model_.SpunUp() ? 1 : 0) | (model_.RotorAtStop() ? 2 : 0) |
                                (model_.LoopSaturated() ? 4 : 0));
  for (int pin = 0; pin < 8; ++pin) {
    const std::uint8_t m = static_cast<std::uint8_t>(1u << pin);
    if (!inputs_driven_ || ((c ^ last_c_) & m)) chip_.SetInput('C', pin, !(c & m));
    if (pin < 3 && (!inputs_driven_ || ((l ^ last_l_) & m))) chip_.SetInput('L', pin, !(l & m));
  }
  last_c_ = c;
  last_l_ = l;
  inputs_driven_ = true;
}

std::uint32_t ChipOnStand::Convert(int channel) {
  if (channel < 0 || channel > 1) return 0;
  const double J_mA = model_.ReadCurrents_mA()(channel);  // with the gyro's reading noise
  const int code = conditioning_.Code(J_mA);
  starts_[channel].push_back(chip_.cycle());
  codes_[channel].push_back(code);
  return conditioning_.SimavrMillivolts(code);
}

void ChipOnStand::ClearRecords() {
  for (int c = 0; c < 2; ++c) {
    starts_[c].clear();
    codes_[c].clear();
  }
}

int ChipOnStand::StackPeakBytes() const {
  // from the top of SRAM down to the first 32 painted bytes in a row: the stack never got there
  int run = 0;
  for (int a = SimulatedChip::kSramLast; a >= SimulatedChip::kSramFirst; --a) {
    run = chip_.Sram(static_cast<std::uint16_t>(a)) == kPaint ? run + 1 : 0;
    if (run == 32) return SimulatedChip::kSramLast - (a + 31);
  }
  return SimulatedChip::kSramLast - SimulatedChip::kSramFirst + 1;
}

}  // namespace dtg::hw::hil
