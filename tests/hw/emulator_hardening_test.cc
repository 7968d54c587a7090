// The emulator against hostile or careless clients (issue 14, item 6): a 64 MB command line is
// answered with one -223 error and memory stays bounded; a second client is told the device is
// busy instead of waiting unseen; an idle client is dropped after --idle-timeout-s, after which
// the next client is served; and a host that meets a busy device keeps reconnecting and
// completes its session once the stale client is gone. Plus the line assembler on its own.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/line_assembler.h"
#include "support/child_process.h"
#include "support/test_support.h"
#include "tcp_test_client.h"

namespace dtg::hw {
namespace {

using protocol::AssembledLine;
using protocol::FrameLine;
using protocol::kMaxCommandLine;
using protocol::LineAssembler;
using test::ChildProcess;
using test::StartEmulator;
using test::TcpTestClient;

TEST(LineAssembler, SplitsLinesAcrossReadsAndDiscardsTheRestOfATooLongOne) {
  LineAssembler a(8);
  EXPECT_TRUE(a.Feed("*ID", 3).empty());
  std::vector<AssembledLine> out = a.Feed("N?\n12345678\n", 12);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].text, "*IDN?");
  EXPECT_EQ(out[1].text, "12345678");  // exactly the limit: a command
  out = a.Feed("123456789", 9);        // one byte over: reported at once, once
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].too_long);
  EXPECT_TRUE(out[0].text.empty());
  EXPECT_TRUE(a.Feed(std::string(100000, 'x').data(), 100000).empty());
  EXPECT_EQ(a.buffered(), 0u);  // nothing of the long line is kept
  out = a.Feed("xx\nOK?\n", 7);
  ASSERT_EQ(out.size(), 1u);  // the end of the long line is dropped, the next line is whole
  EXPECT_EQ(out[0].text, "OK?");
}

// Kilobytes of the process's peak resident set (VmHWM in /proc/PID/status).
long PeakRss_kB(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long value = -1;
  while (in >> key) {
    if (key == "VmHWM:") {
      in >> value;
      return value;
    }
    in.ignore(1 << 20, '\n');
  }
  return value;
}

std::string Payload(const std::string& line) {
  std::string p;
  EXPECT_TRUE(protocol::UnframeLine(line.substr(0, line.size() - 1), &p)) << line;
  return p;
}

TEST(EmulatorHardening, A64MegabyteLineGetsOneErrorAndMemoryStaysBounded) {
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order"});
  const std::string address = StartEmulator(emulator);
  TcpTestClient client(address);
  ASSERT_TRUE(client.Send("*IDN?\n"));
  ASSERT_EQ(Payload(client.ReadLine(10)).rfind("DTGLAB,", 0), 0u);
  const long before_kB = PeakRss_kB(emulator.pid());
  ASSERT_GT(before_kB, 0);
  const std::string mb(1 << 20, 'A');
  ASSERT_TRUE(client.Send("*IDN? "));
  for (int i = 0; i < 64; ++i) ASSERT_TRUE(client.Send(mb));
  ASSERT_TRUE(client.Send("\n*IDN?\nSYST:ERR?\nSYST:ERR?\n"));
  const std::string error = client.ReadLine(30);
  EXPECT_EQ(Payload(error).rfind("ERR -223,", 0), 0u) << error.substr(0, 200);
  EXPECT_LT(error.size(), 200u);                                    // nothing of the line echoed
  EXPECT_EQ(Payload(client.ReadLine(10)).rfind("DTGLAB,", 0), 0u);  // the next line is served
  const std::string queued = Payload(client.ReadLine(10));
  EXPECT_EQ(queued.rfind("-223,", 0), 0u) << queued;
  EXPECT_LT(queued.size(), 200u);
  EXPECT_EQ(Payload(client.ReadLine(10)), "0,\"No error\"");  // one entry for the whole line
  // Bounded: the 64 MB went through without being kept (the unbounded emulator peaked at
  // 650 MB); 16 MB of slack covers allocator noise.
  EXPECT_LT(PeakRss_kB(emulator.pid()) - before_kB, 16 * 1024);
}

TEST(EmulatorHardening, ASecondClientIsToldBusyAndServedOnceTheFirstLeaves) {
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order"});
  const std::string address = StartEmulator(emulator);
  auto first = std::make_unique<TcpTestClient>(address);
  ASSERT_TRUE(first->Send("*IDN?\n"));
  ASSERT_EQ(Payload(first->ReadLine(10)).rfind("DTGLAB,", 0), 0u);
  TcpTestClient second(address);
  EXPECT_EQ(second.ReadLine(10), FrameLine(protocol::kBusyPayload));
  EXPECT_EQ(second.ReadLine(10), "");
  EXPECT_TRUE(second.eof());
  // The first client was not disturbed.
  ASSERT_TRUE(first->Send("STAND:LOCK?\n"));
  EXPECT_EQ(Payload(first->ReadLine(10)), "1");
  first.reset();
  bool served = false;
  for (int attempt = 0; attempt < 50 && !served; ++attempt) {
    TcpTestClient third(address);
    ASSERT_TRUE(third.Send("*IDN?\n"));
    served = Payload(third.ReadLine(10)).rfind("DTGLAB,", 0) == 0;
    if (!served) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(served);
}

TEST(EmulatorHardening, AnIdleClientIsDroppedAfterTheTimeout) {
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order",
                         "--idle-timeout-s", "0.5"});
  const std::string address = StartEmulator(emulator);
  TcpTestClient idle(address);
  ASSERT_TRUE(idle.Send("*IDN?\n"));
  ASSERT_EQ(Payload(idle.ReadLine(10)).rfind("DTGLAB,", 0), 0u);
  // Sends nothing more: the emulator closes the connection (EOF), well inside 30 s.
  EXPECT_EQ(idle.ReadLine(30), "");
  EXPECT_TRUE(idle.eof());
  TcpTestClient next(address);
  ASSERT_TRUE(next.Send("*IDN?\n"));
  EXPECT_EQ(Payload(next.ReadLine(10)).rfind("DTGLAB,", 0), 0u);
}

TEST(EmulatorHardening, AHostMeetingABusyDeviceReconnectsAndCompletes) {
  dtg::test::ScratchDir dir;
  ChildProcess emulator(
      {"emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order", "--idle-timeout-s", "2"});
  const std::string address = StartEmulator(emulator);
  TcpTestClient stale(address);  // a host that went silent holding the connection
  ASSERT_TRUE(stale.Send("*IDN?\n"));
  ASSERT_EQ(Payload(stale.ReadLine(10)).rfind("DTGLAB,", 0), 0u);
  const dtg::test::CommandResult r = dtg::test::RunDtgcal(
      {"run", "--lat", "55.75", "--backend", "tcp:" + address, "--operator", "tester", "--archive",
       dir.File("a.db"), "--session", "b", "--link-timeout", "20"});
  // Without the busy reply the host would wait in the backlog, and without reading it as a
  // link that is not there yet it would stop at *IDN? with a device error: exit 4 either way.
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(stale.ReadLine(1), "");
  EXPECT_TRUE(stale.eof());
}

}  // namespace
}  // namespace dtg::hw
