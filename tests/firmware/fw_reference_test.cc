// The firmware's core against the reference device (hw/dtg/hw/protocol/device_firmware.cc) on the
// same command lines: random lines, hostile ones among them, go to both; every reply of the core
// carries a good CRC, and both give the same reply where the protocol fixes it (the error code and
// its message, OK, the state queries), the same kind where it leaves room (a block, a number).
// After each line both get *OPC?, so that the state the two devices keep differently on purpose (a
// move or a spin-up in progress, fw_device.h) never reaches the next line; the error queue, the
// sample ring, the stand's position and the gyro's state carry over.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/protocol/line_assembler.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "host_device.h"

namespace dtg::firmware {
namespace {

using test::HostDevice;
using test::Reply;
using test::SplitReplies;

// The reference device with the core's buffer (1884 samples) and a real stand's base (-113).
class ReferenceDevice {
 public:
  ReferenceDevice() {
    hw::SimBackendOptions o;
    o.site = Site{};
    o.rig.buffer_s = 18.845;  // x 100 Hz: 1884
    TestPlan plan;
    plan.sample_rate_hz = 100.0;
    rig_ = hw::MakeSimRig(o, plan);
    device_ = std::make_unique<hw::protocol::DeviceFirmware>(*rig_, false);
    device_->Reset();
  }
  // The bytes as the emulator serves them (emulator_server.cc): lines cut by its assembler.
  std::string Exchange(const std::string& bytes) {
    std::string out;
    for (const hw::protocol::AssembledLine& l : lines_.Feed(bytes.data(), bytes.size()))
      out += l.too_long ? device_->LineTooLong(hw::protocol::kMaxCommandLine)
                        : device_->Handle(l.text);
    return out;
  }

 private:
  std::unique_ptr<hw::SimRig> rig_;
  std::unique_ptr<hw::protocol::DeviceFirmware> device_;
  hw::protocol::LineAssembler lines_;
};

// The header as the reference device reads it: the line's trailing ' ' and '\r' stripped first.
std::string HeaderOf(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  std::string h = line.substr(0, line.find(' '));
  for (char& c : h) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return h;
}

// What must agree: an error reply's text (but the firmware quotes at most 24 header characters),
// the text of replies that only state the state both devices are in, the kind of the others.
std::string Meaning(const Reply& r, const std::string& header) {
  if (r.block) return "block";
  if (r.payload.rfind("ERR -113,", 0) == 0 && r.payload.size() > 40) return "ERR -113 (long)";
  // -230 names the oldest sample held: the two rings ran for slightly different times
  if (r.payload.rfind("ERR -230,", 0) == 0) return "ERR -230";
  if (r.payload.rfind("ERR ", 0) == 0) return r.payload;
  if (header == "SYST:ERR?") return r.payload.substr(0, r.payload.find(','));
  if (header == "*IDN?")
    return "identity " + std::to_string(hw::protocol::ReplyFields(r.payload).size());
  if (header == "SYST:TIME?" || header == "SYST:TIMING?" || header == "DATA:NEXT?") return "number";
  return r.payload;  // OK, 1, STAND:POS?, STAND:LOCK?, STAND:MOT?, GYRO:STAT?, DATA:RATE?, DEPTH?
}

// Lines built from the protocol's own words, bent the ways a client can bend them.
class LineMaker {
 public:
  explicit LineMaker(unsigned seed) : rng_(seed) {}
  std::string Line() {
    const std::string header = Pick(kHeaders);
    std::string line = Chance(0.1) ? Lower(header) : header;
    if (Chance(0.03))
      line.insert(rng_() % (line.size() + 1), Pick({"\r", "\t", ",", "*", std::string(1, '\0')}));
    if (Chance(0.02)) line = std::string(20 + rng_() % 20, 'A') + line;
    if (Chance(0.8)) {
      line += Chance(0.9) ? " " : Pick({"  ", " \r", "\r ", "\t"});
      std::vector<std::string> args = Chance(0.7) ? Grammar(header) : Random();
      for (std::size_t i = 0; i < args.size(); ++i) {
        if (i) line += Chance(0.8) ? "," : Pick({", ", " ,", ",\r", "\r,", ",,"});
        line += args[i];
      }
    }
    line += Pick({"", "", "", "", "\r", " ", " \r", "\r ", "\r\t", " \r \r"});
    if (Chance(0.03))
      line.insert(rng_() % (line.size() + 1), std::string(4000 + rng_() % 300, ' '));
    if (Chance(0.02)) line += std::string(rng_() % 6000, static_cast<char>('0' + rng_() % 10));
    if (Chance(0.03) && !line.empty())
      for (int i = 0; i < 3; ++i) line[rng_() % line.size()] = static_cast<char>(rng_() % 256);
    line.erase(std::remove(line.begin(), line.end(), '\n'), line.end());
    return line + "\n";
  }

 private:
  bool Chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
  std::string Pick(const std::vector<std::string>& v) { return v[rng_() % v.size()]; }
  static std::string Lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }
  // Arguments as the command takes them, mostly in range.
  std::vector<std::string> Grammar(const std::string& header) {
    auto small = [&](int lo, int hi) {
      return std::to_string(lo + static_cast<int>(rng_() % (hi - lo + 1)));
    };
    if (header == "STAND:MOVE")
      return {Pick({"XI", "Z", "xi", "z"}), Chance(0.8) ? small(-4, 8) : Integer()};
    if (header == "STAND:MOT?") return {Pick({"XI", "Z", "z", "Q"})};
    if (header == "GYRO:DRIVE") return {Pick({"ON", "OFF", "on", "Off"})};
    if (header == "GYRO:LOOP") return {Pick({"CLOSED", "OPEN", "closed", "open"})};
    if (header == "DATA:FETCH?")
      return {Chance(0.5) ? small(0, 40) : Integer(), Chance(0.8) ? small(0, 50) : Integer(),
              Chance(0.8) ? small(0, 120) : Integer()};
    return Random();
  }
  std::vector<std::string> Random() {
    std::vector<std::string> v(rng_() % 5);
    for (std::string& a : v) a = Chance(0.5) ? Pick(kWords) : Integer();
    return v;
  }
  std::string Integer() {
    std::string n = Pick({"0",
                          "1",
                          "2",
                          "3",
                          "-3",
                          "4",
                          "7",
                          "8",
                          "-4",
                          "5",
                          "20",
                          "1883",
                          "1884",
                          "1885",
                          "99999",
                          "100000",
                          "100001",
                          "9223372036854775807",
                          "9223372036854775808",
                          "-9223372036854775808",
                          "-9223372036854775809",
                          "99999999999999999999",
                          "0x10",
                          "1e3",
                          "1.5",
                          "",
                          "+",
                          "-"});
    if (Chance(0.1)) n = "000" + n;
    if (Chance(0.1)) n = Pick({"+", "-", " ", "\t", "\v", "\f", "\r", "  "}) + n;
    if (Chance(0.1)) n += Pick({" ", "\t", "\r", "\v", "x", " 1"});
    return n;
  }
  const std::vector<std::string> kHeaders = {
      "*IDN?",      "*RST",         "*CLS",        "*OPC?",       "SYST:ERR?",   "SYST:ERR?",
      "SYST:TIME?", "SYST:TIMING?", "STAND:MOVE",  "STAND:MOVE",  "STAND:POS?",  "STAND:LOCK?",
      "STAND:MOT?", "STAND:BASE",   "GYRO:DRIVE",  "GYRO:LOOP",   "GYRO:STAT?",  "DATA:RATE?",
      "GYRO:DRIVE", "GYRO:LOOP",    "STAND:MOVE",  "STAND:MOVE",  "STAND:MOT?",  "GYRO:STAT?",
      "DATA:NEXT?", "DATA:DEPTH?",  "DATA:FETCH?", "DATA:FETCH?", "DATA:FETCH?", "FOO:BAR?",
      "",           "*IDN"};
  const std::vector<std::string> kWords = {
      "XI",   "xi",  "Z",    "z",  "ON",  "on",      "OFF",  "CLOSED", "open", "OPEN",
      " XI ", "X I", "XI\r", "Zz", "ONE", "CLOSEDX", "\rON", "ON\t",   ""};
  std::mt19937 rng_;
};

// A fetch's samples depend on how far each device's time ran: one fetch per script, before any
// line has let time run.
TEST(FirmwareAgainstReference, RandomLinesGetTheSameReplies) {
  // FW_SEED=N in the environment tries other lines (the default is the one CI runs)
  LineMaker maker(std::getenv("FW_SEED") ? std::atoi(std::getenv("FW_SEED")) : 2024);
  int compared = 0, errors = 0;
  std::map<std::string, int> kinds;
  for (int script = 0; script < 400; ++script) {
    HostDevice core;
    ReferenceDevice reference;
    bool fetched = false;
    std::string history;
    for (int n = 0; n < 12; ++n) {
      std::string line = maker.Line();
      const std::string header = HeaderOf(line.substr(0, line.size() - 1));
      if (header == "DATA:FETCH?") {
        // only on devices whose time has not run yet (a move, a spin-up): the reference device's
        // time and its ring run otherwise than the core's simulated board's
        if (fetched || core.Time_s() > 0.0) continue;
        fetched = true;
      }
      SCOPED_TRACE("line " + ::testing::PrintToString(line.substr(0, 200)));
      history += ::testing::PrintToString(line.substr(0, 80)) + "\n";
      const std::vector<Reply> mine = SplitReplies(core.Exchange(line));
      const std::vector<Reply> theirs = SplitReplies(reference.Exchange(line));
      ASSERT_EQ(mine.size(), theirs.size());
      for (std::size_t i = 0; i < mine.size(); ++i) {
        ASSERT_TRUE(mine[i].crc_ok) << mine[i].frame;
        ASSERT_TRUE(theirs[i].crc_ok);
        EXPECT_EQ(Meaning(mine[i], header), Meaning(theirs[i], header)) << history;
        errors += mine[i].payload.rfind("ERR ", 0) == 0;
        kinds[Meaning(mine[i], header).substr(0, 8)]++;
        ++compared;
      }
      // a move or a spin-up the line started completes on both (the reference device would
      // complete it before its next reply anyway); now and then both are reset
      EXPECT_EQ(core.Query("*OPC?"), SplitReplies(reference.Exchange("*OPC?\n")).at(0).payload);
      if (n % 8 == 7) {
        EXPECT_EQ(core.Query("*RST"), SplitReplies(reference.Exchange("*RST\n")).at(0).payload);
      }
    }
    // the queues agree too, to the last entry (with -350 after an overflow)
    for (int k = 0; k < 17; ++k) {
      const std::string mine = core.Query("SYST:ERR?");
      const std::string theirs = SplitReplies(reference.Exchange("SYST:ERR?\n")).at(0).payload;
      EXPECT_EQ(mine.substr(0, mine.find(',')), theirs.substr(0, theirs.find(',')));
    }
  }
  // the mix reaches both sides of every check: every error the lines can cause, blocks, moves
  // (-230 needs a ring that moved on: fw_protocol_test.cc)
  for (const char* kind : {"ERR -104", "ERR -109", "ERR -113", "ERR -221", "ERR -222", "ERR -223",
                           "block", "OK", "IDLE", "1,1,0,0,", "0,0,1,0,"})
    EXPECT_GE(kinds[kind], 1) << kind;
  EXPECT_GE(kinds["2,0"] + kinds["-1,0"] + kinds["0,4"] + kinds["0,7"], 1);
  EXPECT_GT(compared, 4000);
  EXPECT_GT(errors, compared / 5);
  EXPECT_LT(errors, compared * 4 / 5);
}

}  // namespace
}  // namespace dtg::firmware
