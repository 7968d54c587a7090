// The firmware's core on the host's simulated board, command by command, against what
// docs/protocol.md fixes: the framing and its CRC, the error queue, the 4096-byte line, the
// DATA:FETCH? contract with the device-stated depth, the safety rule (-221), moves, stalls and
// spin-ups through *OPC?. Expected values come from the protocol text, not from the core.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dtg/hw/protocol/codec.h"
#include "host_device.h"

namespace dtg::firmware {
namespace {

using test::HostDevice;
using test::Reply;
using test::SplitReplies;

TEST(FirmwareProtocol, FramesRepliesAsTheProtocolsExamples) {
  HostDevice dev;
  EXPECT_EQ(dev.Exchange("*RST\n"), "OK*F952\n");  // docs/protocol.md
  const std::string idn = dev.Query("*IDN?");
  const std::vector<std::string> f = hw::protocol::ReplyFields(idn);
  ASSERT_EQ(f.size(), 4u) << idn;
  EXPECT_EQ(f[0], "DTGLAB");
  EXPECT_EQ(dev.Query("DATA:RATE?"), "100.000000000");
  EXPECT_EQ(dev.Query("SYST:TIMING?"), "16.363636000,20.000000000");
  EXPECT_EQ(dev.Query("SYST:ERR?"), "0,\"No error\"");
  EXPECT_EQ(dev.Query("GYRO:STAT?"), "0,0,0,0,0");
  EXPECT_EQ(dev.Query("STAND:POS?"), "0,0");
  EXPECT_EQ(dev.Query("STAND:LOCK?"), "1");
  EXPECT_EQ(dev.Query("DATA:DEPTH?"), "1884");  // 1900 slots less 16 guard (board_config.h)
  // headers are case-insensitive, a trailing '\r' is ignored
  EXPECT_EQ(dev.Query("stand:mot? z\r"), "IDLE");
}

TEST(FirmwareProtocol, ErrorQueueHoldsSixteenAndReportsItsOverflow) {
  HostDevice dev;
  // 20 errors: -113 for HEADER0 .. HEADER19
  for (int i = 0; i < 20; ++i) {
    const std::string reply = dev.Query("HEADER" + std::to_string(i));
    EXPECT_EQ(reply, "ERR -113,\"Undefined header; HEADER" + std::to_string(i) + "\"");
  }
  // oldest first; the oldest entry kept says that entries were lost, the newest are all there
  EXPECT_EQ(dev.Query("SYST:ERR?"), "-350,\"Queue overflow\"");
  for (int i = 5; i < 20; ++i)
    EXPECT_EQ(dev.Query("SYST:ERR?"), "-113,\"Undefined header; HEADER" + std::to_string(i) + "\"");
  EXPECT_EQ(dev.Query("SYST:ERR?"), "0,\"No error\"");
  dev.Query("FOO");
  EXPECT_EQ(dev.Query("*CLS"), "OK");
  EXPECT_EQ(dev.Query("SYST:ERR?"), "0,\"No error\"");
}

TEST(FirmwareProtocol, LinesUpTo4096BytesAreCommandsLongerOnesOneError) {
  HostDevice dev;
  // "*IDN?" and 4091 spaces: 4096 bytes, a command (its trailing spaces are ignored)
  EXPECT_EQ(hw::protocol::ReplyFields(dev.Query("*IDN?" + std::string(4091, ' '))).size(), 4u);
  // one byte more: one -223, at once, and nothing for the rest of the line
  const std::string too_long = "*IDN?" + std::string(4092, ' ');
  const std::vector<Reply> r = SplitReplies(dev.Exchange(too_long));  // no '\n' yet
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].crc_ok);
  EXPECT_EQ(r[0].payload,
            "ERR -223,\"Too much data; command line longer than 4096 bytes, discarded\"");
  EXPECT_EQ(dev.Exchange(std::string(100000, 'x')), "");
  EXPECT_EQ(dev.Exchange("STAND:POS?\n"), "");  // still the long line's: dropped up to its '\n'
  EXPECT_EQ(dev.Query("STAND:POS?"), "0,0");
  EXPECT_EQ(dev.Query("SYST:ERR?"),
            "-223,\"Too much data; command line longer than 4096 bytes, discarded\"");
  EXPECT_EQ(dev.Query("SYST:ERR?"), "0,\"No error\"");
  // a command padded inside to near the limit is still read: 4000 spaces before the index
  EXPECT_EQ(dev.Query("STAND:MOVE Z," + std::string(4000, ' ') + "0"), "OK");
  EXPECT_EQ(dev.Query("STAND:MOVE Z,0000000000000000000000000000000000000000000000002"), "OK");
}

// The board's ADC codes: sample seq has codes (seq mod 1024, 1023 - seq mod 1024).
void Ramp(void*, std::uint64_t seq, std::uint16_t* a, std::uint16_t* b) {
  *a = static_cast<std::uint16_t>(seq % 1024);
  *b = static_cast<std::uint16_t>(1023 - seq % 1024);
}

std::vector<hw::CurrentSample> Block(HostDevice& dev, const std::string& command) {
  const std::vector<Reply> r = dev.Command(command);
  std::vector<hw::CurrentSample> s;
  if (r.size() != 1 || !r[0].block || !r[0].crc_ok ||
      !hw::protocol::DecodeSamples(r[0].payload, &s))
    ADD_FAILURE() << command << ": " << (r.empty() ? "no reply" : r[0].frame.substr(0, 100));
  return s;
}

TEST(FirmwareProtocol, FetchFollowsTheContract) {
  HostDevice dev;
  fw_host_set_sampler(&Ramp, nullptr);
  // waits for MIN: FIRST 0, MIN 250 at 100 Hz is 2.5 s of device time
  const std::vector<hw::CurrentSample> s = Block(dev, "DATA:FETCH? 0,250,250");
  ASSERT_EQ(s.size(), 250u);
  EXPECT_NEAR(dev.Time_s(), 2.5, 0.011);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].seq, i);
    EXPECT_EQ(s[i].t_s, static_cast<double>(i + 1) / 100.0);  // taken at (seq + 1) / rate
    // the board's conditioning: (code + 1/2 - 512) / 256 mA (docs/firmware.md)
    EXPECT_EQ(s[i].Jx_mA, (static_cast<double>(i % 1024) + 0.5 - 512.0) / 256.0);
    EXPECT_EQ(s[i].Jy_mA, (static_cast<double>(1023 - i % 1024) + 0.5 - 512.0) / 256.0);
  }
  // the same fetch again: the same samples (only samples before FIRST are discarded)
  EXPECT_EQ(dev.Exchange("DATA:FETCH? 0,250,250\n"), dev.Exchange("DATA:FETCH? 0,250,250\n"));
  EXPECT_EQ(dev.Query("DATA:NEXT?"), "250");
  // MIN 0 with FIRST not yet produced: an empty block, once FIRST is due (0.1 s later)
  EXPECT_EQ(dev.Exchange("DATA:FETCH? 260,0,10\n"), "#10*FFFF\n");
  EXPECT_NEAR(dev.Time_s(), 2.6, 0.011);
  // everything before 260 is discarded now
  EXPECT_EQ(dev.Query("DATA:FETCH? 100,1,1"),
            "ERR -230,\"Data corrupt or stale; samples 100..259 no longer held, oldest held 260\"");
  EXPECT_EQ(dev.Query("DATA:FETCH? 0,1885,2000"),
            "ERR -222,\"Data out of range; DATA:FETCH? MIN above the buffer of 1884 samples\"");
  EXPECT_EQ(dev.Query("DATA:FETCH? 350001,0,0"),
            "ERR -222,\"Data out of range; DATA:FETCH? FIRST beyond NEXT + 100000\"");
  for (const char* bad : {"DATA:FETCH? 1,2", "DATA:FETCH? -1,0,0", "DATA:FETCH? 0,5,4",
                          "DATA:FETCH? 0,0,100001", "DATA:FETCH? a,0,0", "DATA:FETCH? 0,0,0,0"})
    EXPECT_EQ(dev.Query(bad).substr(0, 9), "ERR -222,") << bad;
  // a refused fetch changes nothing: still 260 next, 260 oldest
  EXPECT_EQ(dev.Query("DATA:NEXT?"), "260");
  EXPECT_EQ(Block(dev, "DATA:FETCH? 260,0,0").size(), 0u);
  // the ring holds the newest 1884: after 20 s, FIRST 260 is gone, the gap is stated
  dev.Advance(20.0);
  const std::uint64_t next = std::stoull(dev.Query("DATA:NEXT?"));
  EXPECT_EQ(next, 2260u);
  EXPECT_EQ(dev.Query("DATA:FETCH? 260,1,1"),
            "ERR -230,\"Data corrupt or stale; samples 260..375 no longer held, oldest held 376\"");
  const std::vector<hw::CurrentSample> tail =
      Block(dev, "DATA:FETCH? " + std::to_string(next - 1884) + ",1884,1884");
  ASSERT_EQ(tail.size(), 1884u);
  EXPECT_EQ(tail.front().seq, next - 1884);
  EXPECT_EQ(tail.back().seq, next - 1);
}

TEST(FirmwareProtocol, SafetyRuleRefusesXiWithTheDriveOnOrTheLoopClosed) {
  HostDevice dev;
  const std::string refused =
      "ERR -221,\"Settings conflict; xi move refused with the drive on or loop closed\"";
  EXPECT_EQ(dev.Query("GYRO:LOOP CLOSED"), "OK");
  EXPECT_EQ(dev.Query("STAND:MOVE XI,2"), refused);
  EXPECT_EQ(dev.Query("STAND:MOVE Z,2"), "OK");  // the platform may turn
  EXPECT_EQ(dev.Query("*OPC?"), "1");
  EXPECT_EQ(dev.Query("STAND:POS?"), "0,2");
  EXPECT_EQ(dev.Query("GYRO:LOOP OPEN"), "OK");
  EXPECT_EQ(dev.Query("GYRO:DRIVE ON"), "OK");
  EXPECT_EQ(dev.Query("STAND:MOVE XI,2"), refused);
  EXPECT_EQ(dev.Query("*OPC?", 30.0), "1");  // the spin-up: 20 s
  EXPECT_NEAR(dev.Time_s(), 36.4 + 20.0, 16.0);
  EXPECT_EQ(dev.Query("GYRO:STAT?"), "1,1,0,0,0");
  EXPECT_EQ(dev.Query("GYRO:DRIVE OFF"), "OK");
  EXPECT_EQ(dev.Query("STAND:MOVE XI,2"), "OK");
  // while the frame turns, neither the drive nor the loop may be switched on
  const std::string switching =
      "ERR -221,\"Settings conflict; drive on or loop closed refused while the frame (xi) "
      "moves\"";
  dev.Advance(7.0);  // unlocked after 112.5 deg of crank: 5.1 s
  EXPECT_EQ(dev.Query("STAND:MOT? XI"), "MOVING");
  EXPECT_EQ(dev.Query("STAND:POS?"), "99,2");
  EXPECT_EQ(dev.Query("GYRO:DRIVE ON"), switching);
  EXPECT_EQ(dev.Query("GYRO:LOOP CLOSED"), switching);
  EXPECT_EQ(dev.Query("GYRO:LOOP OPEN"), "OK");  // the safe direction always
  EXPECT_EQ(dev.Query("*OPC?"), "1");
  EXPECT_EQ(dev.Query("STAND:POS?"), "2,2");
  EXPECT_EQ(dev.Query("GYRO:DRIVE ON"), "OK");
  EXPECT_EQ(fw_host_unsafe_steps(), 0);
}

TEST(FirmwareProtocol, MovesReachEveryIndexTheShortWay) {
  HostDevice dev;
  const double step_s = 360.0 / 22.0;
  for (int from = -3; from <= 3; ++from)
    for (int to = -3; to <= 3; ++to) {
      ASSERT_EQ(dev.Query("STAND:MOVE XI," + std::to_string(from)), "OK");
      ASSERT_EQ(dev.Query("*OPC?"), "1");
      const double t0 = dev.Time_s();
      ASSERT_EQ(dev.Query("STAND:MOVE XI," + std::to_string(to)), "OK");
      ASSERT_EQ(dev.Query("*OPC?"), "1");
      EXPECT_EQ(dev.Query("STAND:POS?"), std::to_string(to) + ",0");
      // the board's stand stops as it locks, 112.5 deg of crank (0.3125 index) before the
      // middle of the dwell, on whichever side it came from; a move that ran waits 1 s more for
      // the motor to come to rest
      const double t = dev.Time_s() - t0, steps = std::abs(to - from);
      if (to == from) {
        EXPECT_LE(t, 0.011);  // one control step sees it there
      } else {
        EXPECT_GE(t, (steps - 0.625) * step_s + 1.0 - 0.02) << from << "->" << to;
        EXPECT_LE(t, steps * step_s + 1.0 + 0.02) << from << "->" << to;
      }
    }
  for (int from = 0; from < 8; ++from)
    for (int to = 0; to < 8; ++to) {
      ASSERT_EQ(dev.Query("STAND:MOVE Z," + std::to_string(from)), "OK");
      ASSERT_EQ(dev.Query("*OPC?"), "1");
      const double crank0 = fw_host_crank(FW_Z);
      ASSERT_EQ(dev.Query("STAND:MOVE Z," + std::to_string(to)), "OK");
      ASSERT_EQ(dev.Query("*OPC?"), "1");
      EXPECT_EQ(dev.Query("STAND:POS?"),
                "3," + std::to_string(to));     // xi where the loop above left it
      const int d = ((to - from) % 8 + 8) % 8;  // the shorter way, +4 on a tie
      EXPECT_NEAR(fw_host_crank(FW_Z) - crank0, d > 4 ? d - 8 : d, 0.63) << from << "->" << to;
    }
}

TEST(FirmwareProtocol, StallAndSpinUpFailuresReachOpc) {
  HostDevice dev;
  fw_host_jam(FW_Z, 1);
  EXPECT_EQ(dev.Query("STAND:MOVE Z,3"), "OK");
  EXPECT_EQ(dev.Query("*OPC?"),
            "ERR -240,\"Hardware error; the Z motor stalled (no microswitch change within 20 "
            "s)\"");
  EXPECT_NEAR(dev.Time_s(), 20.0, 0.05);
  EXPECT_EQ(dev.Query("STAND:MOT? Z"), "STALLED");
  EXPECT_EQ(fw_host_motor(FW_Z), 0);
  EXPECT_EQ(dev.Query("*OPC?"), "1");  // reported once
  EXPECT_EQ(dev.Query("SYST:ERR?").substr(0, 5), "-240,");
  fw_host_jam(FW_Z, 0);
  EXPECT_EQ(dev.Query("STAND:MOVE Z,3"), "OK");
  EXPECT_EQ(dev.Query("*OPC?"), "1");
  EXPECT_EQ(dev.Query("STAND:MOT? Z"), "IDLE");
  EXPECT_EQ(dev.Query("STAND:POS?"), "0,3");

  fw_host_options slow = test::DefaultHostOptions();
  slow.spin_up_s = 500.0;  // a drive that never comes up within the firmware's 120 s
  HostDevice late(slow);
  EXPECT_EQ(late.Query("GYRO:DRIVE ON"), "OK");
  EXPECT_EQ(late.Query("*OPC?"),
            "ERR -240,\"Hardware error; the rotor did not spin up within 120 s\"");
  EXPECT_NEAR(late.Time_s(), 120.0, 0.05);
  EXPECT_EQ(late.Query("GYRO:STAT?"), "1,0,0,0,0");
  EXPECT_EQ(late.Query("*RST"), "OK");
  EXPECT_EQ(late.Query("GYRO:STAT?"), "0,0,0,0,0");
}

TEST(FirmwareProtocol, ResetStopsAMoveWhereItIs) {
  HostDevice dev;
  EXPECT_EQ(dev.Query("STAND:MOVE Z,4"), "OK");
  dev.Advance(10.0);
  EXPECT_EQ(dev.Query("*RST"), "OK");
  const double crank = fw_host_crank(FW_Z);
  dev.Advance(10.0);
  EXPECT_EQ(fw_host_crank(FW_Z), crank);
  EXPECT_EQ(dev.Query("STAND:MOT? Z"), "IDLE");
  EXPECT_EQ(dev.Query("*OPC?"), "1");
}

}  // namespace
}  // namespace dtg::firmware
