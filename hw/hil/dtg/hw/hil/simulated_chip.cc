#include "dtg/hw/hil/simulated_chip.h"

#include <avr_adc.h>
#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_irq.h>

#include <cmath>
#include <cstdarg>
#include <deque>
#include <fstream>
#include <map>

#include "dtg/error.h"

namespace dtg::hw::hil {

namespace {

// simavr logs through one global function; a server's stdout carries its address line, and a
// chip's warnings are not the operator's: dropped.
void QuietLogger(avr_t*, const int, const char*, va_list) {}

void NoSleep(avr_t*, avr_cycle_count_t) {}

}  // namespace

struct SimulatedChip::Impl {
  avr_t* avr = nullptr;
  bool stop = false;
  std::deque<std::uint8_t> uart_in;
  bool uart_room = true;  // the chip's receive FIFO has room (XON)
  avr_cycle_count_t byte_cycles = 0;
  std::function<void(std::uint8_t)> uart_out;
  std::map<std::pair<char, int>, std::function<void(bool)>> outputs;
  std::map<char, std::pair<std::uint8_t, std::uint8_t>> external;  // port: driven pins, levels
  std::function<std::uint32_t(int)> conversion;
  std::vector<std::pair<avr_cycle_count_t, std::function<void()>>> periodic;

  avr_irq_t* Irq(std::uint32_t ctl, int index) const { return avr_io_getirq(avr, ctl, index); }

  static void UartOut(avr_irq_t*, std::uint32_t value, void* p) {
    auto* self = static_cast<Impl*>(p);
    if (self->uart_out) self->uart_out(static_cast<std::uint8_t>(value));
  }
  static void Xon(avr_irq_t*, std::uint32_t, void* p) { static_cast<Impl*>(p)->uart_room = true; }
  static void Xoff(avr_irq_t*, std::uint32_t value, void* p) {
    if (value) static_cast<Impl*>(p)->uart_room = false;
  }
  // The wire: one byte per byte time while the chip takes them.
  static avr_cycle_count_t FeedByte(avr_t*, avr_cycle_count_t when, void* p) {
    auto* self = static_cast<Impl*>(p);
    if (self->uart_in.empty()) return 0;  // re-armed by SendToUart
    if (self->uart_room) {
      const std::uint8_t b = self->uart_in.front();
      self->uart_in.pop_front();
      avr_raise_irq(self->Irq(AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), b);
    }
    return self->uart_in.empty() ? 0 : when + self->byte_cycles;
  }
  static void Trigger(avr_irq_t*, std::uint32_t value, void* p) {
    auto* self = static_cast<Impl*>(p);
    union {
      avr_adc_mux_t mux;
      std::uint32_t v;
    } e;
    e.v = value;
    if (!self->conversion || e.mux.kind != ADC_MUX_SINGLE) return;
    const int channel = static_cast<int>(e.mux.src);
    avr_raise_irq(self->Irq(AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + channel),
                  self->conversion(channel));
  }
  static void Pin(avr_irq_t* irq, std::uint32_t value, void* p) {
    auto* f = static_cast<std::function<void(bool)>*>(p);
    (void)irq;
    (*f)((value & 0xFF) != 0);
  }
  static avr_cycle_count_t Periodic(avr_t*, avr_cycle_count_t when, void* p) {
    auto* entry = static_cast<std::pair<avr_cycle_count_t, std::function<void()>>*>(p);
    entry->second();
    return when + entry->first;
  }
};

namespace {

[[noreturn]] void NotAFirmware(const std::string& elf, const std::string& why) {
  ThrowBadField("request.firmware", RequestField("firmware") + " '" + elf + "' " + why,
                {"firmware", elf, "an AVR executable ELF (hw/firmware/avr)", "", {}});
}

// simavr loads whatever it is given (and says why not on stderr): the file is checked first, an
// ELF32 executable for the AVR (e_machine 83).
void CheckAvrElf(const std::string& elf) {
  std::ifstream in(elf, std::ios::binary);
  if (!in) NotAFirmware(elf, "cannot be read");
  unsigned char h[20] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const bool elf32_le = in.gcount() == sizeof h && h[0] == 0x7F && h[1] == 'E' && h[2] == 'L' &&
                        h[3] == 'F' && h[4] == 1 && h[5] == 1;
  if (!elf32_le || (h[16] | h[17] << 8) != 2 || (h[18] | h[19] << 8) != 83)
    NotAFirmware(elf, "is not an AVR executable (ELF32, EM_AVR)");
}

}  // namespace

SimulatedChip::SimulatedChip(const ChipOptions& options) : impl_(std::make_unique<Impl>()) {
  avr_global_logger_set(&QuietLogger);
  CheckAvrElf(options.elf);
  elf_firmware_t firmware{};
  if (elf_read_firmware(options.elf.c_str(), &firmware) != 0)
    NotAFirmware(options.elf, "cannot be loaded by simavr");
  impl_->avr = avr_make_mcu_by_name("atmega2560");
  if (!impl_->avr) ThrowBadInput("firmware.mcu", "simavr has no ATmega2560 core");
  avr_t* avr = impl_->avr;
  avr_init(avr);
  avr->log = LOG_NONE;
  avr->frequency = kClock_hz;
  avr->vcc = avr->avcc = 5000;
  avr->aref = 4096;  // the board's external reference (board_config.h)
  firmware.frequency = kClock_hz;
  avr_load_firmware(avr, &firmware);
  avr->frequency = kClock_hz;
  avr->sleep = &NoSleep;  // as fast as the host allows: time is the chip's
  if (!options.eeprom.empty()) {
    std::vector<std::uint8_t> bytes = options.eeprom;
    avr_eeprom_desc_t d{bytes.data(), 0, static_cast<std::uint32_t>(bytes.size())};
    avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &d);
  }
  std::uint32_t flags = 0;  // no console echo of the line, no polling sleep
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  impl_->byte_cycles = static_cast<avr_cycle_count_t>(std::ceil(10.0 * kClock_hz / options.baud));
  avr_irq_register_notify(impl_->Irq(AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), &Impl::UartOut,
                          impl_.get());
  avr_irq_register_notify(impl_->Irq(AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), &Impl::Xon,
                          impl_.get());
  avr_irq_register_notify(impl_->Irq(AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), &Impl::Xoff,
                          impl_.get());
  avr_irq_register_notify(impl_->Irq(AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER), &Impl::Trigger,
                          impl_.get());
}

SimulatedChip::~SimulatedChip() {
  if (impl_->avr) avr_terminate(impl_->avr);
}

std::uint64_t SimulatedChip::cycle() const { return impl_->avr->cycle; }

bool SimulatedChip::Run(std::uint64_t cycles) {
  avr_t* avr = impl_->avr;
  const avr_cycle_count_t end = avr->cycle + cycles;
  impl_->stop = false;
  while (avr->cycle < end && !impl_->stop) {
    const int state = avr_run(avr);
    if (state == cpu_Done || state == cpu_Crashed) return false;
  }
  return true;
}

void SimulatedChip::Stop() { impl_->stop = true; }

void SimulatedChip::SendToUart(const std::string& bytes) {
  const bool idle = impl_->uart_in.empty();
  impl_->uart_in.insert(impl_->uart_in.end(), bytes.begin(), bytes.end());
  if (idle && !bytes.empty())
    avr_cycle_timer_register(impl_->avr, impl_->byte_cycles, &Impl::FeedByte, impl_.get());
}

bool SimulatedChip::UartInputPending() const { return !impl_->uart_in.empty(); }

void SimulatedChip::OnUartOutput(std::function<void(std::uint8_t)> f) {
  impl_->uart_out = std::move(f);
}

void SimulatedChip::OnOutput(char port, int pin, std::function<void(bool)> f) {
  std::function<void(bool)>& slot = impl_->outputs[{port, pin}];
  slot = std::move(f);
  avr_irq_register_notify(impl_->Irq(AVR_IOCTL_IOPORT_GETIRQ(port), pin), &Impl::Pin, &slot);
}

void SimulatedChip::SetInput(char port, int pin, bool level) {
  // Driven from outside: simavr then keeps the level when the firmware writes the port (its
  // pull-ups would otherwise raise every input pin to 1).
  std::pair<std::uint8_t, std::uint8_t>& e = impl_->external[port];
  const auto m = static_cast<std::uint8_t>(1u << pin);
  e.first = static_cast<std::uint8_t>(e.first | m);
  e.second = static_cast<std::uint8_t>(level ? (e.second | m) : (e.second & ~m));
  avr_ioport_external_t x{};
  x.name = static_cast<unsigned long>(port);
  x.mask = e.first;
  x.value = e.second;
  avr_ioctl(impl_->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(port), &x);
  avr_raise_irq(impl_->Irq(AVR_IOCTL_IOPORT_GETIRQ(port), pin), level ? 1 : 0);
}

void SimulatedChip::OnConversion(std::function<std::uint32_t(int)> millivolts) {
  impl_->conversion = std::move(millivolts);
}

void SimulatedChip::Every(std::uint64_t cycles, std::function<void()> f) {
  // a list whose elements never move: simavr keeps a pointer to each
  impl_->periodic.reserve(16);
  if (impl_->periodic.size() == impl_->periodic.capacity())
    ThrowBadInput("firmware.periodic", "at most 16 periodic callbacks");
  impl_->periodic.emplace_back(cycles, std::move(f));
  avr_cycle_timer_register(impl_->avr, cycles, &Impl::Periodic, &impl_->periodic.back());
}

void SimulatedChip::PaintSram(std::uint8_t pattern) {
  for (std::uint32_t a = kSramFirst; a <= kSramLast; ++a) impl_->avr->data[a] = pattern;
}

std::uint8_t SimulatedChip::Sram(std::uint16_t address) const { return impl_->avr->data[address]; }

}  // namespace dtg::hw::hil
