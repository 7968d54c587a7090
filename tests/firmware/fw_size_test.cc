// The ATmega2560 firmware as built (hw/firmware/avr): an AVR executable whose program fits the
// chip's 256 KiB of flash (less the Arduino Mega's 8 KiB bootloader) and whose static data leave
// the stack its budget of the 8 KiB of SRAM. The sections are read from the ELF itself and
// compared with what avr-size reported at build time and with what docs/firmware.md states.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace dtg::firmware {
namespace {

constexpr std::uint32_t kFlashBytes = 256 * 1024;
constexpr std::uint32_t kBootloaderBytes = 8 * 1024;  // stk500v2 of the Arduino Mega 2560
constexpr std::uint32_t kSramBytes = 8 * 1024;
// The stack's share of SRAM; docs/firmware.md gives the peak measured on the simulated chip.
constexpr std::uint32_t kStackBudgetBytes = 1024;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename T>
T At(const std::string& b, std::size_t offset) {
  T v{};
  if (offset + sizeof v <= b.size()) std::memcpy(&v, b.data() + offset, sizeof v);
  return v;  // ELF32 little-endian, as the host
}

// Section name -> size, from the ELF32 section headers.
std::map<std::string, std::uint32_t> Sections(const std::string& elf) {
  std::map<std::string, std::uint32_t> out;
  const auto shoff = At<std::uint32_t>(elf, 32);
  const auto shentsize = At<std::uint16_t>(elf, 46);
  const auto shnum = At<std::uint16_t>(elf, 48);
  const auto shstrndx = At<std::uint16_t>(elf, 50);
  const std::uint32_t names = At<std::uint32_t>(elf, shoff + shstrndx * shentsize + 16);
  for (std::uint16_t i = 0; i < shnum; ++i) {
    const std::size_t h = shoff + static_cast<std::size_t>(i) * shentsize;
    const std::string name = elf.c_str() + names + At<std::uint32_t>(elf, h);
    out[name] = At<std::uint32_t>(elf, h + 20);
  }
  return out;
}

// avr-size -A: "section  size  addr" lines.
std::map<std::string, std::uint32_t> AvrSize(const std::string& text) {
  std::map<std::string, std::uint32_t> out;
  std::istringstream in(text);
  std::string name;
  std::uint64_t size = 0, addr = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    if (l >> name >> size >> addr) out[name] = static_cast<std::uint32_t>(size);
  }
  return out;
}

TEST(FirmwareImage, IsAnAvrExecutableWithinTheChipsFlashAndSram) {
  const std::string elf = ReadBytes(DTG_FIRMWARE_ELF);
  ASSERT_GT(elf.size(), 52u);
  EXPECT_EQ(elf.substr(0, 4),
            "\x7f"
            "ELF");
  EXPECT_EQ(elf[4], 1);                       // 32-bit
  EXPECT_EQ(elf[5], 1);                       // little-endian
  EXPECT_EQ(At<std::uint16_t>(elf, 16), 2);   // ET_EXEC
  EXPECT_EQ(At<std::uint16_t>(elf, 18), 83);  // EM_AVR
  const std::map<std::string, std::uint32_t> s = Sections(elf);
  ASSERT_TRUE(s.count(".text") && s.count(".data") && s.count(".bss"));
  const std::uint32_t flash = s.at(".text") + s.at(".data");  // .data's initial values are in flash
  const std::uint32_t sram = s.at(".data") + s.at(".bss");
  EXPECT_LE(flash, kFlashBytes - kBootloaderBytes);
  EXPECT_LE(sram + kStackBudgetBytes, kSramBytes) << sram << " bytes of static data";
  // what avr-size said at build time is what the ELF holds
  const std::map<std::string, std::uint32_t> a = AvrSize(ReadBytes(DTG_FIRMWARE_SIZE));
  EXPECT_EQ(a.at(".text"), s.at(".text"));
  EXPECT_EQ(a.at(".data"), s.at(".data"));
  EXPECT_EQ(a.at(".bss"), s.at(".bss"));
  // docs/firmware.md states the figures (its "Size" table): within 5 % of the build's
  const std::string docs = ReadBytes(std::string(DTG_SOURCE_DIR) + "/docs/firmware.md");
  auto documented = [&](const std::string& row) {
    const std::size_t at = docs.find("| " + row + " | ");
    return at == std::string::npos ? 0.0 : std::stod(docs.substr(at + row.size() + 5));
  };
  EXPECT_NEAR(documented("flash (`.text` + `.data`)"), flash, 0.05 * flash);
  EXPECT_NEAR(documented("SRAM, static (`.data` + `.bss`)"), sram, 0.05 * sram);
  RecordProperty("flash_bytes", static_cast<int>(flash));
  RecordProperty("sram_static_bytes", static_cast<int>(sram));
}

}  // namespace
}  // namespace dtg::firmware
