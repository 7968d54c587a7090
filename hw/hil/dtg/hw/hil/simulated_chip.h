// The reference firmware's chip (an ATmega2560 at 16 MHz) simulated cycle by cycle by simavr
// (Debian's libsimavr): the real firmware ELF (hw/firmware/avr) runs its own instructions, and the
// harness sees the chip only at its pins, as the board's wiring would:
//
//   UART0     bytes go in at the line's rate (10 bits a byte at 115200 baud, one byte time
//             apart, and only while the chip's receive FIFO has room), bytes come out as the
//             chip writes UDR0 (simavr paces them at the chip's own baud rate)
//   GPIO      a callback per output pin, called with its level whenever the port is written;
//             input pins are driven by the harness (every input must be driven: simavr has no
//             pull-ups)
//   ADC       a callback at the start of every conversion gives the channel's input in mV
//             (simavr reads millivolts; see chip_on_stand.h for the 10-bit code it stands for)
//   time      `Every(cycles, f)` runs f at that period of chip time; Run* advance the chip, as
//             fast as the host allows (simavr's real-time sleeping is switched off)
//
// simavr stays behind this header (house rule 12).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dtg::hw::hil {

struct ChipOptions {
  std::string elf;                   // the firmware image
  std::vector<std::uint8_t> eeprom;  // written to the chip's EEPROM from address 0 before reset
  double baud = 115200.0;            // of the host's side of the line
};

class SimulatedChip {
 public:
  static constexpr std::uint32_t kClock_hz = 16000000;
  // Throws dtg::Error (bad input, request.firmware) when the ELF cannot be loaded.
  explicit SimulatedChip(const ChipOptions& options);
  ~SimulatedChip();
  SimulatedChip(const SimulatedChip&) = delete;
  SimulatedChip& operator=(const SimulatedChip&) = delete;

  std::uint64_t cycle() const;
  double seconds() const { return static_cast<double>(cycle()) / kClock_hz; }
  // Runs until `cycles` more have passed, or Stop() was called by a callback; false when the
  // chip stopped on its own (it crashed or slept with interrupts off).
  bool Run(std::uint64_t cycles);
  void Stop();  // from a callback: Run returns after the current instruction

  void SendToUart(const std::string& bytes);
  bool UartInputPending() const;
  void OnUartOutput(std::function<void(std::uint8_t)> f);

  void OnOutput(char port, int pin, std::function<void(bool)> f);
  void SetInput(char port, int pin, bool level);
  void OnConversion(std::function<std::uint32_t(int channel)> millivolts);
  void Every(std::uint64_t cycles, std::function<void()> f);

  // SRAM (0x200 .. 0x21FF) for the stack's measured peak: painted before the first instruction
  // (the start-up code initialises only .data and .bss), read after a run.
  static constexpr std::uint16_t kSramFirst = 0x200, kSramLast = 0x21FF;
  void PaintSram(std::uint8_t pattern);
  std::uint8_t Sram(std::uint16_t address) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtg::hw::hil
