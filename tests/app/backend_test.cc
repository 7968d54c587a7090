// Backend specs (dtg/app/backend.h): what the request field `backend` accepts, and the ids of what
// it rejects.
#include "dtg/app/backend.h"

#include <gtest/gtest.h>

#include "dtg/error.h"

namespace dtg::app {
namespace {

TEST(BackendSpec, SimSerialAndTcp) {
  EXPECT_EQ(ParseBackendSpec("sim").kind, BackendSpec::Kind::kSim);

  const BackendSpec serial = ParseBackendSpec("serial:/dev/ttyUSB0");
  EXPECT_EQ(serial.kind, BackendSpec::Kind::kSerial);
  EXPECT_EQ(serial.serial_device, "/dev/ttyUSB0");

  const BackendSpec tcp = ParseBackendSpec("tcp:127.0.0.1:5025");
  EXPECT_EQ(tcp.kind, BackendSpec::Kind::kTcp);
  EXPECT_EQ(tcp.tcp_host, "127.0.0.1");
  EXPECT_EQ(tcp.tcp_port, "5025");

  // The last ':' splits, so an IPv6-looking host keeps its colons.
  const BackendSpec v6 = ParseBackendSpec("tcp:::1:5025");
  EXPECT_EQ(v6.tcp_host, "::1");
  EXPECT_EQ(v6.tcp_port, "5025");
}

// The id, kind and message of the error that `spec` is rejected with.
Error RejectionOf(const std::string& spec) {
  try {
    ParseBackendSpec(spec);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "'" << spec << "' was accepted";
  return Error(ErrorKind::kBadInput, "", "");
}

// The request field `backend` is named (its facts: the value and what is allowed), in no front
// end's words.
TEST(BackendSpec, BadSpecsAreBadInputNamingTheBackendField) {
  for (const std::string spec : {"", "simulator", "serial:", "serial", "usb:/dev/x", "SIM"}) {
    const Error e = RejectionOf(spec);
    EXPECT_EQ(e.id(), "request.backend") << spec;
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << spec;
    EXPECT_EQ(
        std::string(e.what()),
        "backend '" + spec + "' is not one of sim, serial:DEV, tcp:HOST:PORT [request.backend]");
    EXPECT_EQ(e.facts().field, "backend");
    EXPECT_EQ(e.facts().value, spec);
  }
  for (const std::string spec : {"tcp:", "tcp:host", "tcp::5025", "tcp:host:"}) {
    const Error e = RejectionOf(spec);
    EXPECT_EQ(e.id(), "request.backend") << spec;
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << spec;
    EXPECT_NE(std::string(e.what()).find("tcp:HOST:PORT needs a host and a port"),
              std::string::npos)
        << e.what();
  }
}

TEST(BackendSpec, MakeRigRejectsABadSpecBeforeConnecting) {
  try {
    MakeRig("tcp:nohost", BackendOptions{}, TestPlan{}, MakeSite(55.75, 0.0));
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "request.backend");
  }
}

}  // namespace
}  // namespace dtg::app
