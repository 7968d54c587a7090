// 300 random command lines, hostile ones among them, to the reference firmware on its simulated
// chip (issue 28): whatever arrives, every command line gets exactly one reply and every reply
// carries a good CRC; the frame never turns with the drive on or the loop closed (the physics
// model's own record, not the firmware's); the error queue holds what the error replies said,
// oldest first, 16 at most with -350 for the lost ones (the reference device's rule, fw_errq.h);
// and the firmware still answers *IDN? at the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "dtg/hw/protocol/codec.h"
#include "hil_support.h"

namespace dtg::hw::hil {
namespace {

using test::Ask;
using test::CleanGyroOptions;
using test::Query;

class Commands {
 public:
  explicit Commands(unsigned seed) : rng_(seed) {}
  std::string Next() {
    switch (rng_() % 12) {
      case 0:
        return Pick({"GYRO:DRIVE ON", "GYRO:DRIVE OFF", "gyro:drive on"});
      case 1:
        return Pick({"GYRO:LOOP CLOSED", "GYRO:LOOP OPEN"});
      case 2:
        return "STAND:MOVE XI," + std::to_string(static_cast<int>(rng_() % 9) - 4);
      case 3:
        return "STAND:MOVE Z," + std::to_string(static_cast<int>(rng_() % 10) - 1);
      case 4:
        return "*OPC?";
      case 5:
        return Pick({"STAND:POS?", "STAND:LOCK?", "STAND:MOT? XI", "STAND:MOT? Z", "GYRO:STAT?",
                     "SYST:TIME?", "DATA:NEXT?", "SYST:TIMING?"});
      case 6: {  // near NEXT (the test puts it in for {NEXT}), behind it or ahead
        const long offset = static_cast<long>(rng_() % 300) - 250;
        return "DATA:FETCH? {NEXT}" + std::string(offset < 0 ? "-" : "+") +
               std::to_string(std::labs(offset)) + "," + std::to_string(rng_() % 50) + "," +
               std::to_string(50 + rng_() % 200);
      }
      case 7:
        return Pick({"SYST:ERR?", "SYST:ERR?", "*CLS", "*RST"});
      case 8:
        return Pick({"STAND:BASE 90", "FOO:BAR?", "", "*IDN", "STAND:MOVE", "GYRO:LOOP 1",
                     "DATA:FETCH? -1,0,0", "DATA:FETCH? 0,5000,6000"});
      case 9: {  // bytes of any value but '\n'
        std::string s(rng_() % 40, ' ');
        for (char& c : s) c = static_cast<char>(rng_() % 255 + (rng_() % 255 >= 10 ? 1 : 0));
        s.erase(std::remove(s.begin(), s.end(), '\n'), s.end());
        return s;
      }
      case 10:
        return std::string(4097 + rng_() % 2000, static_cast<char>('A' + rng_() % 26));
      default:
        return "*IDN?";
    }
  }

 private:
  std::string Pick(const std::vector<std::string>& v) { return v[rng_() % v.size()]; }
  std::mt19937 rng_;
};

// The queue as docs/protocol.md and the reference device keep it: every error reply's text after
// "ERR ", 16 at most; on overflow the oldest goes and the next oldest reads -350.
class QueueModel {
 public:
  void Push(const std::string& entry) {
    q_.push_back(entry);
    if (q_.size() > 16) {
      q_.pop_front();
      q_.front() = "-350,\"Queue overflow\"";
    }
  }
  std::string Pop() {
    if (q_.empty()) return "0,\"No error\"";
    const std::string e = q_.front();
    q_.pop_front();
    return e;
  }
  void Clear() { q_.clear(); }

 private:
  std::deque<std::string> q_;
};

TEST(HilProperty, RandomCommandsKeepTheRulesOfTheProtocol) {
  FirmwareDevice device(CleanGyroOptions(7));
  Commands commands(28);
  QueueModel queue;
  int errors = 0, blocks = 0, interlocks = 0, too_long = 0;
  for (int n = 0; n < 300; ++n) {
    std::string line = commands.Next();
    if (const std::size_t at = line.find("{NEXT}"); at != std::string::npos) {
      // FIRST = NEXT -/+ offset, from the device's own DATA:NEXT? (itself a command of the run)
      const long next = std::stol(Query(device, "DATA:NEXT?"));
      const std::size_t comma = line.find(',', at);
      const long offset = std::stol(line.substr(at + 6, comma - at - 6));
      line = line.substr(0, at) + std::to_string(std::max(0L, next + offset)) + line.substr(comma);
    }
    SCOPED_TRACE("command " + std::to_string(n) + ": " +
                 ::testing::PrintToString(line.substr(0, 60)));
    const test::Reply r = Ask(device, line);
    ASSERT_TRUE(r.crc_ok) << "no reply with a good CRC";
    blocks += r.block;
    if (!r.block && r.payload.rfind("ERR ", 0) == 0) {
      ++errors;
      interlocks += r.payload.rfind("ERR -221,", 0) == 0;
      too_long += r.payload.rfind("ERR -223,", 0) == 0;
      queue.Push(r.payload.substr(4));
    }
    const std::string header = line.substr(0, line.find(' '));
    if (!r.block && header == "SYST:ERR?") {
      EXPECT_EQ(r.payload, queue.Pop());
    }
    if (!r.block && header == "*CLS" && r.payload == "OK") queue.Clear();
    ASSERT_EQ(device.stand().XiMotionUnsafeSteps(), 0) << "the frame turned unsafely";
  }
  for (int k = 0; k < 17; ++k) {
    EXPECT_EQ(Query(device, "SYST:ERR?"), queue.Pop());
  }
  EXPECT_EQ(hw::protocol::ReplyFields(Query(device, "*IDN?")).size(), 4u);
  // the mix reached the rules it tests
  EXPECT_GT(errors, 40);
  EXPECT_GT(blocks, 5);
  EXPECT_GT(interlocks, 0);
  EXPECT_GT(too_long, 5);
  RecordProperty("chip_seconds", std::to_string(device.ChipSeconds()));
}

}  // namespace
}  // namespace dtg::hw::hil
