// Hardware in the loop: the reference firmware on its simulated chip (simulated_chip.h) wired to
// the physics model of the gyro on the stand (src/dtg/sim/physics/gyro_on_stand.h) as
// hw/firmware/avr/board_config.h wires the real board:
//
//   currents   the loop's torquer currents with the gyro's reading noise (the model's own ADC
//              switched off) through the board's conditioning: shunt 100 ohm, gain 10.24,
//              offset 2.048 V, so V = 2.048 V + 1.024 V/mA x J; the chip's 10-bit converter
//              with AREF = 4.096 V gives code = floor(1024 V / AREF) in 0..1023 (the data
//              sheet's transfer function): one code is 2^-8 mA = 3.906 uA over +-2 mA, and the
//              quantisation adds (3.906 uA)^2 / 12 to each sample's variance. simavr reads its
//              inputs in whole millivolts and converts with 1023 / AREF: the harness hands it
//              the millivolts that give back exactly the data sheet's code, so the chip sees the
//              real converter's codes (Conditioning::SimavrMillivolts)
//   stand      the model's Geneva axes: each motor runs while its run pin is high, towards
//              +index while its direction pin is high; the lock sensors and the microswitch
//              codes (3 bits an axis, active low) follow the model's axes
//   gyro       the drive and the loop follow their pins; the drive's synchronous-speed, rotor
//              stop and saturation signals follow the model (active low)
//   time       the model steps at its loop rate (1 kHz: every 16000 chip cycles); the pins it
//              drives are updated after each step
//
// Records what the tests judge, independently of the firmware: the model steps in which the
// frame turned with the drive on or the loop closed (the safety rule's physical record), the
// cycle at which every conversion started, and the code each conversion was given.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dtg/hw/hil/simulated_chip.h"
#include "dtg/sim/physics/gyro_on_stand.h"

namespace dtg::hw::hil {

struct Conditioning {
  double shunt_ohm = 100.0;
  double gain = 10.24;
  double offset_V = 2.048;
  double aref_V = 4.096;
  int bits = 10;
  double Volts(double J_mA) const { return offset_V + gain * shunt_ohm * J_mA * 1e-3; }
  // the data sheet's ADC = floor(2^bits Vin / AREF), clipped to the codes
  int Code(double J_mA) const;
  // the millivolts from which simavr's floor(mV x 1023 / AREF_mV) gives `code`
  std::uint32_t SimavrMillivolts(int code) const;
  double Step_mA() const;  // one code, mA
};

struct ChipOnStandOptions {
  std::string elf;
  sim::physics::GyroOnStandConfig physics;   // its gyro's adc_bits are ignored: the chip converts
  std::string stand_serial = "HIL-STAND-1";  // into the EEPROM, with the gyro's id (*IDN?)
  Conditioning conditioning;
};

class ChipOnStand {
 public:
  // Throws dtg::Error (bad input) for an ELF simavr cannot load and as the physics config does.
  explicit ChipOnStand(const ChipOnStandOptions& options);

  SimulatedChip& chip() { return chip_; }
  const SimulatedChip& chip() const { return chip_; }
  const sim::physics::GyroOnStand& model() const { return model_; }
  const Conditioning& conditioning() const { return conditioning_; }

  long XiMotionUnsafeSteps() const { return unsafe_steps_; }
  // the chip cycle at the start of each conversion of `channel` (0: Jx, 1: Jy), and its code
  const std::vector<std::uint64_t>& ConversionCycles(int channel) const { return starts_[channel]; }
  const std::vector<int>& ConversionCodes(int channel) const { return codes_[channel]; }
  void ClearRecords();
  // the stack's peak so far, bytes below the top of SRAM (from the painted SRAM)
  int StackPeakBytes() const;

 private:
  void StepPhysics();
  void DriveInputs();
  std::uint32_t Convert(int channel);

  Conditioning conditioning_;
  sim::physics::GyroOnStand model_;
  SimulatedChip chip_;
  int motor_run_[2] = {0, 0}, motor_up_[2] = {0, 0};
  long unsafe_steps_ = 0;
  std::vector<std::uint64_t> starts_[2];
  std::vector<int> codes_[2];
  std::uint8_t last_c_ = 0, last_l_ = 0;
  bool inputs_driven_ = false;
};

}  // namespace dtg::hw::hil
