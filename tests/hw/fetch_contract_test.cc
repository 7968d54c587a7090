// DATA:FETCH? FIRST,MIN,MAX as docs/protocol.md states it (issue 29, item 8): a block is FIRST,
// FIRST+1, ... without a gap, at least MIN and at most MAX records; a MIN the buffer cannot hold
// is -222 and a FIRST it no longer holds is -230, both before anything is produced or discarded;
// the host reads -230, and a block that does not start at FIRST, as hw.samples-lost. The
// expected seqs follow from the buffer's size (buffer_s x sample rate), not from the firmware.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dtg/error.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/protocol/emulator_server.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using protocol::DeviceFirmware;

constexpr double kRate_hz = 100.0;

// A first-order sim at 100 Hz with a buffer of `buffer_s` s of samples; time scale max unless
// given.
std::unique_ptr<SimRig> Sim(double buffer_s, double time_scale = 0.0) {
  SimBackendOptions o;
  o.site = MakeSite(55.75, 0.0);
  o.model = "first-order";
  o.rig.buffer_s = buffer_s;
  o.rig.time_scale = time_scale;
  return MakeSimRig(o, dtg::test::EightPositionTestPlan(kRate_hz, 5.0, 5.0, "small"));
}

std::string Payload(const std::string& framed) {
  std::string p;
  EXPECT_TRUE(protocol::UnframeLine(framed.substr(0, framed.size() - 1), &p)) << framed;
  return p;
}

// The records of a block reply; fails the test for anything else.
std::vector<CurrentSample> Records(const std::string& reply) {
  std::string data;
  bool is_block = false;
  EXPECT_TRUE(protocol::UnframeReply(reply, &data, &is_block)) << reply.substr(0, 120);
  EXPECT_TRUE(is_block) << reply.substr(0, 120);
  std::vector<CurrentSample> out;
  EXPECT_TRUE(protocol::DecodeSamples(data, &out));
  return out;
}

// Every record's seq, checked against first, first+1, ...: the count of those that differ.
std::size_t Gaps(const std::vector<CurrentSample>& s, std::uint64_t first) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < s.size(); ++i) bad += s[i].seq != first + i;
  return bad;
}

TEST(FetchContract, AMinAboveTheBufferIsRefusedBeforeAnythingIsLost) {
  std::unique_ptr<SimRig> rig = Sim(600.0);  // the default: 600 s x 100 Hz = 60000 samples
  DeviceFirmware fw(*rig);
  // The campaign's request: it used to return 60000 records from seq 40000, without an error.
  const std::string refused = Payload(fw.Handle("DATA:FETCH? 0,100000,100000"));
  EXPECT_EQ(refused.rfind("ERR -222,", 0), 0u) << refused;
  EXPECT_NE(refused.find("60000"), std::string::npos) << refused;  // the buffer it has
  EXPECT_EQ(Payload(fw.Handle("DATA:NEXT?")), "0");  // nothing produced, nothing discarded
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")).rfind("-222,", 0), 0u);
  // MIN = the whole buffer is the most a fetch can wait for: all 60000 from FIRST.
  const std::vector<CurrentSample> all = Records(fw.Handle("DATA:FETCH? 0,60000,100000"));
  ASSERT_EQ(all.size(), 60000u);
  EXPECT_EQ(Gaps(all, 0), 0u);
  EXPECT_EQ(Payload(fw.Handle("DATA:FETCH? 0,60001,100000")).rfind("ERR -222,", 0), 0u);
  // The same fetch again (a host repeating it after a lost reply) gets the same samples.
  const std::vector<CurrentSample> again = Records(fw.Handle("DATA:FETCH? 0,1,10"));
  ASSERT_EQ(again.size(), 10u);
  EXPECT_EQ(Gaps(again, 0), 0u);
}

TEST(FetchContract, AFirstTheBufferNoLongerHoldsIsMinus230NamingTheOldest) {
  std::unique_ptr<SimRig> rig = Sim(1.0);  // 1 s x 100 Hz = 100 samples
  constexpr std::uint64_t kCapacity = 100;
  DeviceFirmware fw(*rig);
  ASSERT_EQ(Records(fw.Handle("DATA:FETCH? 0,1,1")).front().seq, 0u);
  // A platform move takes one Geneva step of device time (16 s and more): the device samples on
  // while nobody fetches, and its buffer keeps only the last 100.
  ASSERT_EQ(Payload(fw.Handle("STAND:MOVE Z,1")), "OK");
  ASSERT_EQ(Payload(fw.Handle("*OPC?")), "1");
  const std::uint64_t next = std::stoull(Payload(fw.Handle("DATA:NEXT?")));
  ASSERT_GT(next, 10 * kCapacity);
  const std::uint64_t oldest = next - kCapacity;
  const std::string stale = Payload(fw.Handle("DATA:FETCH? 0,1,10"));
  EXPECT_EQ(stale, "ERR -230,\"Data corrupt or stale; samples 0.." + std::to_string(oldest - 1) +
                       " no longer held, oldest held " + std::to_string(oldest) + "\"");
  EXPECT_EQ(Payload(fw.Handle("SYST:ERR?")).rfind("-230,", 0), 0u);
  // Nothing was discarded by the refusal: the oldest sample is still there, and after it the
  // rest without a gap (time scale max: as many as MAX asks, up to the buffer).
  const std::vector<CurrentSample> from_oldest =
      Records(fw.Handle("DATA:FETCH? " + std::to_string(oldest) + ",1,1000"));
  ASSERT_EQ(from_oldest.size(), kCapacity);
  EXPECT_EQ(Gaps(from_oldest, oldest), 0u);
  // Samples below an acknowledged FIRST are discarded as documented: asking for them again is
  // the same explicit gap.
  EXPECT_EQ(Records(fw.Handle("DATA:FETCH? " + std::to_string(oldest + 50) + ",1,1")).size(), 1u);
  EXPECT_EQ(Payload(fw.Handle("DATA:FETCH? " + std::to_string(oldest + 10) + ",0,1")),
            "ERR -230,\"Data corrupt or stale; samples " + std::to_string(oldest + 10) + ".." +
                std::to_string(oldest + 49) + " no longer held, oldest held " +
                std::to_string(oldest + 50) + "\"");
}

// A device that runs on the wall clock (time scale 1000: 100 samples a wall second x 1000): the
// fetch waits for MIN samples that are not produced yet and returns them from FIRST.
TEST(FetchContract, MinSamplesNotYetProducedAreWaitedFor) {
  std::unique_ptr<SimRig> rig = Sim(600.0, 1000.0);
  DeviceFirmware fw(*rig);
  const std::uint64_t next = std::stoull(Payload(fw.Handle("DATA:NEXT?")));
  const std::vector<CurrentSample> s =
      Records(fw.Handle("DATA:FETCH? " + std::to_string(next) + ",3000,3000"));
  ASSERT_EQ(s.size(), 3000u);
  EXPECT_EQ(Gaps(s, next), 0u);
  EXPECT_GE(std::stoull(Payload(fw.Handle("DATA:NEXT?"))), next + 3000);
}

ProtocolRigOptions HostOn(const std::string& address) {
  ProtocolRigOptions o;
  o.tcp_host = address.substr(0, address.rfind(':'));
  o.tcp_port = address.substr(address.rfind(':') + 1);
  o.link_timeout_s = 2.0;
  return o;
}

// The error a call throws; fails the test when it throws none.
template <typename F>
dtg::Error Thrown(F f) {
  try {
    f();
  } catch (const dtg::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no dtg::Error";
  return dtg::Error(ErrorKind::kHardware, "test.none", "");
}

TEST(FetchContract, TheHostReportsMinus230AsSamplesLost) {
  auto server = std::make_unique<protocol::EmulatorServer>(Sim(1.0), FaultSpec{});
  const std::string address = server->ListenTcp("127.0.0.1:0");
  std::thread([s = server.release()] { s->Serve(); }).detach();  // lives until the process ends
  std::unique_ptr<Rig> host = MakeProtocolRig(HostOn(address));
  GyroElectronics& gyro = host->gyro();
  // Seq 5000 at time scale max: the device produces up to it and one past, and its 100-sample
  // buffer then holds 4901..5000.
  ASSERT_EQ(gyro.Read(5000, 1, 1).front().seq, 5000u);
  const dtg::Error lost = Thrown([&] { gyro.Read(4900, 1, 1); });
  EXPECT_EQ(lost.id(), "hw.samples-lost");
  EXPECT_EQ(lost.exit_code(), 4);  // a hardware condition: the session stays resumable
  EXPECT_NE(std::string(lost.what()).find("samples 4900..4900 no longer held, oldest held 4901"),
            std::string::npos)
      << lost.what();
  EXPECT_EQ(gyro.Read(4901, 1, 1).front().seq, 4901u);  // the link is still good
}

// The device states its ring (DATA:DEPTH?, here 100 samples): the host refuses a MIN it can
// never get at once before it asks, and takes a whole ring at once.
TEST(FetchContract, TheHostKeepsWithinTheDeviceStatedDepth) {
  auto server = std::make_unique<protocol::EmulatorServer>(Sim(1.0), FaultSpec{});
  const std::string address = server->ListenTcp("127.0.0.1:0");
  std::thread([s = server.release()] { s->Serve(); }).detach();  // lives until the process ends
  std::unique_ptr<Rig> host = MakeProtocolRig(HostOn(address));
  const dtg::Error refused = Thrown([&] { host->gyro().Read(0, 101, 200); });
  EXPECT_EQ(refused.id(), "hw.device-buffer");
  EXPECT_NE(std::string(refused.what()).find("at most 100 samples, fewer than the 101"),
            std::string::npos)
      << refused.what();
  EXPECT_EQ(host->gyro().Read(0, 100, 100000).size(), 100u);  // a whole ring at once
}

// A one-connection device that answers *IDN?, DATA:RATE? and any DATA:FETCH? with a block of
// `records` from `block_first`, whatever FIRST was: a firmware that sends what it has. It knows
// no other command (-113).
std::string ServeGappyDevice(std::uint64_t block_first, std::size_t records) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(listener, 4) != 0 ||
      getsockname(listener, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("cannot listen");
  std::thread([listener, block_first, records] {
    const int fd = accept(listener, nullptr, nullptr);
    std::string in;
    char chunk[4096];
    for (ssize_t n; (n = read(fd, chunk, sizeof chunk)) > 0;) {
      in.append(chunk, static_cast<std::size_t>(n));
      for (std::size_t eol; (eol = in.find('\n')) != std::string::npos; in.erase(0, eol + 1)) {
        const std::string line = in.substr(0, eol);
        std::string reply;
        if (line == "*IDN?") reply = protocol::FrameLine("DTGLAB,GAPPY,S1,G1");
        if (line == "DATA:RATE?") reply = protocol::FrameLine("100");
        if (line.rfind("DATA:FETCH?", 0) == 0) {
          std::vector<CurrentSample> s(records);
          for (std::size_t i = 0; i < records; ++i) s[i].seq = block_first + i;
          reply = protocol::FrameBlock(protocol::EncodeSamples(s));
        }
        // every other command (DATA:DEPTH? among them): undefined, as on any protocol device
        if (reply.empty())
          reply = protocol::FrameLine("ERR -113,\"Undefined header; " + line + "\"");
        if (write(fd, reply.data(), reply.size()) < 0) return;
      }
    }
    close(fd);
    close(listener);
  }).detach();
  return "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
}

TEST(FetchContract, TheHostRefusesABlockThatDoesNotStartAtFirst) {
  std::unique_ptr<Rig> host = MakeProtocolRig(HostOn(ServeGappyDevice(40000, 200)));
  const dtg::Error lost = Thrown([&] { host->gyro().Read(0, 100, 1000); });
  EXPECT_EQ(lost.id(), "hw.samples-lost");
  EXPECT_NE(std::string(lost.what()).find("seq 40000 where 0 was due"), std::string::npos)
      << lost.what();
}

}  // namespace
}  // namespace dtg::hw
