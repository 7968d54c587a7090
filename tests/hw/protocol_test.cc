// The stand protocol's framing and the emulator's firmware, without a socket; and the sim backend
// through the sequencer, checked against the physics model's own record of the safety rule.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/protocol/emulator_server.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "fake_rig.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using protocol::Crc16;
using protocol::FrameLine;
using protocol::UnframeLine;

TEST(Codec, CrcCheckValuesOfDocsProtocolMd) {
  EXPECT_EQ(Crc16("123456789", 9), 0x29B1);
  EXPECT_EQ(FrameLine("OK"), "OK*F952\n");
  EXPECT_EQ(FrameLine("DTGLAB,DTG-STAND-EMU,SIM-STAND-1,table2"),
            "DTGLAB,DTG-STAND-EMU,SIM-STAND-1,table2*4D5C\n");
}

TEST(Codec, DetectsEverySingleBitFlipOfALine) {
  const std::string framed = FrameLine("0,4");
  std::string payload;
  ASSERT_TRUE(UnframeLine(framed.substr(0, framed.size() - 1), &payload));
  EXPECT_EQ(payload, "0,4");
  for (std::size_t i = 0; i + 1 < framed.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = framed.substr(0, framed.size() - 1);
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      std::string p;
      EXPECT_FALSE(UnframeLine(bad, &p) && p == "0,4") << i << " " << bit;
    }
}

TEST(Codec, SampleRecordsRoundTrip) {
  const std::vector<CurrentSample> in = {{7, 1.25, 0.012, -0.3}, {8, 1.26, 1e-9, 2.5}};
  const std::string data = protocol::EncodeSamples(in);
  EXPECT_EQ(data.size(), 2 * protocol::kSampleRecordBytes);
  std::vector<CurrentSample> out;
  ASSERT_TRUE(protocol::DecodeSamples(data, &out));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].seq, 8u);
  EXPECT_EQ(out[1].Jx_mA, 1e-9);
  EXPECT_FALSE(protocol::DecodeSamples(data.substr(1), &out));
}

SimBackendOptions FastSim() {
  SimBackendOptions o;
  o.site = MakeSite(55.75, 0.0);
  o.model = "first-order";
  return o;
}

TestPlan SmallPlan() { return test::EightPositionTestPlan(20.0, 5.0, 5.0, "small"); }

std::string Payload(const std::string& framed) {
  std::string p;
  EXPECT_TRUE(UnframeLine(framed.substr(0, framed.size() - 1), &p)) << framed;
  return p;
}

TEST(DeviceFirmware, InterlockErrorsAndQueue) {
  std::unique_ptr<SimRig> rig = MakeSimRig(FastSim(), SmallPlan());
  protocol::DeviceFirmware fw(*rig);
  EXPECT_EQ(Payload(fw.Handle("*IDN?")).rfind("DTGLAB,DTG-STAND-EMU,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("GYRO:DRIVE ON")), "OK");
  EXPECT_EQ(Payload(fw.Handle("*OPC?")), "1");  // spun up
  EXPECT_EQ(Payload(fw.Handle("GYRO:STAT?")), "1,1,0,0,0");
  // The firmware's own interlock: no frame motion with the drive on.
  EXPECT_EQ(Payload(fw.Handle("STAND:MOVE XI,2")).rfind("ERR -221,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("STAND:MOVE Z,9")).rfind("ERR -222,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("FOO:BAR")).rfind("ERR -113,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")).rfind("-221,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")).rfind("-222,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")).rfind("-113,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")), "0,\"No error\"");
  EXPECT_EQ(Payload(fw.Handle("STAND:MOVE Z,2")), "OK");
  EXPECT_EQ(Payload(fw.Handle("*OPC?")), "1");
  EXPECT_EQ(Payload(fw.Handle("STAND:POS?")), "0,2");
  EXPECT_EQ(Payload(fw.Handle("*RST")), "OK");
  EXPECT_EQ(Payload(fw.Handle("GYRO:STAT?")).substr(0, 1), "0");
  const std::string block = fw.Handle("DATA:FETCH? 0,10,10");
  ASSERT_EQ(block[0], '#');
}

TEST(DeviceFirmware, StuckMotorIsAHardwareErrorReply) {
  SimBackendOptions o = FastSim();
  o.rig.faults = ParseFaultSpec("stuck:move=1");
  std::unique_ptr<SimRig> rig = MakeSimRig(o, SmallPlan());
  protocol::DeviceFirmware fw(*rig);
  EXPECT_EQ(Payload(fw.Handle("STAND:MOVE Z,2")), "OK");
  EXPECT_EQ(Payload(fw.Handle("*OPC?")).rfind("ERR -240,", 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("STAND:MOT? Z")), "STALLED");
}

TEST(FaultSpec, ParsesAndRejects) {
  const FaultSpec f = ParseFaultSpec("link-drop:after=3:for=5,garble:p=0.1:seed=2,rotor-stop:at=9");
  EXPECT_EQ(*f.link_drop_after_requests, 3);
  EXPECT_EQ(f.link_drop_for_s, 5.0);
  EXPECT_EQ(f.garble_seed, 2u);
  EXPECT_EQ(*f.rotor_stop_at_s, 9.0);
  EXPECT_THROW(ParseFaultSpec("garble:p=2"), dtg::Error);
  EXPECT_THROW(ParseFaultSpec("stuck:when=1"), dtg::Error);
  EXPECT_THROW(ParseFaultSpec("quake"), dtg::Error);
}

// Both sim models through the real sequencer: the physics' own count of xi motion with the loop
// closed or the drive on must stay 0, and a rotor-stop fault must stop the run with exit 4.
TEST(SimBackend, SequencerNeverTurnsTheFrameUnsafelyOnEitherModel) {
  for (const std::string model : {"first-order", "physics"}) {
    dtg::test::ScratchDir dir;
    Archive archive(dir.File("a.db"), true);
    SimBackendOptions o = FastSim();
    o.model = model;
    std::unique_ptr<SimRig> rig = MakeSimRig(o, SmallPlan());
    const std::int64_t id =
        CreatePlannedSession(archive, fake::TestSession("s"), SmallPlan(), *rig);
    Sequencer seq(*rig, archive, id);
    const SequencerReport r = seq.Run();
    EXPECT_EQ(r.outcome, SequencerOutcome::kComplete) << model;
    EXPECT_EQ(rig->world().XiMotionUnsafeSteps(), 0) << model;
    EXPECT_FALSE(rig->world().Status().drive_on) << model;
    EXPECT_NEAR(r.actual_s, r.planned_s, 0.25 * r.planned_s) << model;
  }
}

// A time scale the physics cannot compute must not leave the host stuck in one ever longer
// catch-up (it could not react to Ctrl-C or faults): one call computes for at most ~0.2 s, then
// the device clock slips and the device runs as fast as it can.
TEST(SimBackend, UncomputableTimeScaleSlipsInsteadOfBlocking) {
  SimBackendOptions o = FastSim();
  o.model = "physics";
  o.rig.time_scale = 1e7;  // 1e7 device-s per wall-s: far beyond the model's ~5e3
  std::unique_ptr<SimRig> rig = MakeSimRig(o, SmallPlan());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // now ~3e6 device-s are due
  const auto t0 = std::chrono::steady_clock::now();
  const double device_s = rig->DeviceTime_s();
  const double call_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(call_s, 2.0);  // bounded by the 0.2 s compute cap (generous for a loaded machine)
  EXPECT_TRUE(rig->ClockSlipped());
  EXPECT_LT(device_s, 1e5);  // it did not pretend to have simulated what it could not
}

TEST(SimBackend, RotorAtStopStopsTheRun) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  SimBackendOptions o = FastSim();
  o.rig.faults = ParseFaultSpec("rotor-stop:at=60");
  std::unique_ptr<SimRig> rig = MakeSimRig(o, SmallPlan());
  const std::int64_t id = CreatePlannedSession(archive, fake::TestSession("s"), SmallPlan(), *rig);
  Sequencer seq(*rig, archive, id);
  try {
    seq.Run();
    FAIL();
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.exit_code(), 4);
    EXPECT_NE(std::string(e.what()).find("stop"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rig->world().Status().drive_on);
}

// The emulator and the protocol rig in one process, the server on a thread of its own (in use they
// are two processes): a whole session over loopback TCP. Under DTG_TSAN (scripts/test.sh --tsan)
// this is the race check of the link, the firmware, the sim backend and the sequencer together.
TEST(EmulatorLink, SessionOverLoopbackTcpWithTheServerOnAThread) {
  auto server =
      std::make_unique<protocol::EmulatorServer>(MakeSimRig(FastSim(), SmallPlan()), FaultSpec{});
  const std::string address = server->ListenTcp("127.0.0.1:0");
  // Serve() never returns: the thread and its server live until the test process ends.
  std::thread([s = server.release()] { s->Serve(); }).detach();
  ProtocolRigOptions o;
  o.tcp_host = address.substr(0, address.rfind(':'));
  o.tcp_port = address.substr(address.rfind(':') + 1);
  std::unique_ptr<Rig> rig = MakeProtocolRig(o);
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  const std::int64_t id = CreatePlannedSession(archive, fake::TestSession("s"), SmallPlan(), *rig);
  Sequencer seq(*rig, archive, id);
  const SequencerReport r = seq.Run();
  EXPECT_EQ(r.outcome, SequencerOutcome::kComplete);
  EXPECT_EQ(rig->Identity().stand_serial, "SIM-STAND-1");
}

}  // namespace
}  // namespace dtg::hw
