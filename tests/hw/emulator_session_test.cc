// The emulator's one-client-at-a-time rule at the moment of a reconnection (issue 29, item 8): a
// client that has closed its socket must never make the next one hear "busy", while a client
// that is really still connected must. The server runs in this process on a thread of its own.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <memory>
#include <string>
#include <thread>

#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/emulator_server.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "support/test_support.h"
#include "tcp_test_client.h"

namespace dtg::hw {
namespace {

using protocol::FrameLine;
using test::TcpTestClient;

// A served emulator on loopback; returns its "127.0.0.1:PORT".
std::string StartServer() {
  SimBackendOptions o;
  o.site = MakeSite(55.75, 0.0);
  o.model = "first-order";
  auto server = std::make_unique<protocol::EmulatorServer>(
      MakeSimRig(o, dtg::test::EightPositionTestPlan(20.0, 5.0, 5.0, "small")), FaultSpec{});
  const std::string address = server->ListenTcp("127.0.0.1:0");
  // Serve() never returns: the thread and its server live until the test process ends.
  std::thread([s = server.release()] { s->Serve(); }).detach();
  return address;
}

// The payload of one framed reply line; "" when there is none or its CRC fails.
std::string Payload(const std::string& framed) {
  std::string payload;
  if (framed.empty() || !protocol::UnframeLine(framed.substr(0, framed.size() - 1), &payload))
    return "";
  return payload;
}

bool IsIdentity(const std::string& framed) { return Payload(framed).rfind("DTGLAB,", 0) == 0; }

// Before the fix, 8 to 20 of 200 such reconnections were told busy: the new connection was
// accepted before the server had read the old one's end of stream.
TEST(EmulatorSession, ReconnectingRightAfterACloseIsNeverToldBusy) {
  const std::string address = StartServer();
  const std::string busy = FrameLine(protocol::kBusyPayload);
  constexpr int kCycles = 300;
  int served = 0, told_busy = 0;
  for (int i = 0; i < kCycles; ++i) {
    TcpTestClient client(address);
    ASSERT_TRUE(client.Send("*IDN?\n")) << "cycle " << i;
    const std::string reply = client.ReadLine(10);
    if (reply == busy) ++told_busy;
    if (IsIdentity(reply)) ++served;
    // The destructor closes the socket; the next cycle connects at once.
  }
  EXPECT_EQ(told_busy, 0);
  EXPECT_EQ(served, kCycles);
}

TEST(EmulatorSession, AClientThatIsStillConnectedMakesTheNextOneHearBusy) {
  const std::string address = StartServer();
  TcpTestClient first(address);
  ASSERT_TRUE(first.Send("*IDN?\n"));
  ASSERT_TRUE(IsIdentity(first.ReadLine(10)));
  for (int i = 0; i < 20; ++i) {
    TcpTestClient second(address);
    EXPECT_EQ(second.ReadLine(10), FrameLine(protocol::kBusyPayload)) << "attempt " << i;
    EXPECT_EQ(second.ReadLine(10), "");
    EXPECT_TRUE(second.eof());
  }
  ASSERT_TRUE(first.Send("*IDN?\n"));  // undisturbed
  EXPECT_TRUE(IsIdentity(first.ReadLine(10)));
}

// A client that sends its commands and then shuts down its sending side (`printf ... | nc`) is
// still owed its replies: the next client waits for them to be written instead of being refused
// or cutting them off.
TEST(EmulatorSession, AHalfClosedClientGetsItsRepliesAndTheNextOneIsServedAfter) {
  const std::string address = StartServer();
  TcpTestClient first(address);
  ASSERT_TRUE(first.Send("*IDN?\n"));
  ASSERT_TRUE(IsIdentity(first.ReadLine(10)));  // the first one is the active client
  ASSERT_TRUE(first.Send("STAND:LOCK?\n*IDN?\n"));
  first.ShutdownSending();
  TcpTestClient second(address);
  ASSERT_TRUE(second.Send("*IDN?\n"));
  EXPECT_EQ(Payload(first.ReadLine(10)), "1");  // both Geneva drives locked at power-up
  EXPECT_TRUE(IsIdentity(first.ReadLine(10)));
  EXPECT_EQ(first.ReadLine(10), "");  // then the server closes it
  EXPECT_TRUE(first.eof());
  EXPECT_TRUE(IsIdentity(second.ReadLine(10)));
}

// A session held open by replies its half-closed client has not read yet (32 MB of sample
// blocks, more than the sockets buffer): a client that connects meanwhile waits for it, and if
// that one leaves without a command, the next one takes its place instead of hearing busy.
TEST(EmulatorSession, AWaitingClientThatLeavesGivesUpItsPlace) {
  const std::string address = StartServer();
  TcpTestClient first(address);
  ASSERT_TRUE(first.Send("*IDN?\n"));
  ASSERT_TRUE(IsIdentity(first.ReadLine(10)));
  std::string fetches;
  for (int i = 0; i < 1000; ++i) fetches += "DATA:FETCH? 0,1000,1000\n";  // 32 kB each
  ASSERT_TRUE(first.Send(fetches));
  first.ShutdownSending();
  { TcpTestClient left(address); }  // connects, waits, leaves without a command
  TcpTestClient next(address);
  ASSERT_TRUE(next.Send("*IDN?\n"));
  while (!first.eof()) first.ReadLine(10);  // the first session's replies, to the end
  EXPECT_TRUE(IsIdentity(next.ReadLine(10)));
}

}  // namespace
}  // namespace dtg::hw
