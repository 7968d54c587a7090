// Validate() of the hardware library's options: a value outside its range is bad input naming
// the field (id request.<field>, or the area's established id: faults.*, sim.model), so that each
// front end words it with its own option, and the default options are valid.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "dtg/error.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/hw/sequencer/steady_state.h"
#include "dtg/hw/sim_backend/fault_spec.h"
#include "dtg/hw/sim_backend/first_order_world.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/hw/sim_backend/sim_rig.h"
#include "support/request_errors.h"

namespace dtg::hw {
namespace {

// The options `edit` makes of the defaults, validated: the error, or a failure when none.
template <typename Options>
Error ErrorOf(const std::function<void(Options&)>& edit) {
  Options o;
  edit(o);
  return test::ErrorOf([&] { o.Validate(); });
}

// As test::ExpectField, and the message starts with the field.
void ExpectField(const Error& e, const std::string& id, const std::string& field) {
  test::ExpectField(e, id, field);
  EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(HwOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(SequencerOptions{}.Validate());
  EXPECT_NO_THROW(SteadyStateOptions{}.Validate());
  EXPECT_NO_THROW(FaultSpec{}.Validate());
  EXPECT_NO_THROW(SimRigOptions{}.Validate());
  EXPECT_NO_THROW(SimBackendOptions{}.Validate());
  EXPECT_NO_THROW(FirstOrderWorldOptions{}.Validate());
  EXPECT_NO_THROW(ExportOptions{}.Validate());
  ProtocolRigOptions tcp;
  tcp.tcp_host = "127.0.0.1";
  tcp.tcp_port = "5025";
  EXPECT_NO_THROW(tcp.Validate());
}

TEST(HwOptions, SequencerAndSteadyState) {
  ExpectField(ErrorOf<SequencerOptions>([](auto& o) { o.settle_timeout_factor = 0.5; }),
              "request.settle_timeout_factor", "settle_timeout_factor");
  ExpectField(ErrorOf<SequencerOptions>([](auto& o) { o.settle_timeout_extra_s = -1; }),
              "request.settle_timeout_extra_s", "settle_timeout_extra_s");
  ExpectField(ErrorOf<SequencerOptions>([](auto& o) { o.chunk_s = 0; }), "request.chunk_s",
              "chunk_s");
  ExpectField(ErrorOf<SequencerOptions>([](auto& o) { o.max_chunks_per_commit = 0; }),
              "request.max_chunks_per_commit", "max_chunks_per_commit");
  ExpectField(ErrorOf<SteadyStateOptions>([](auto& o) { o.min_settle_s = -1; }),
              "request.min_settle_s", "min_settle_s");
  ExpectField(ErrorOf<SteadyStateOptions>([](auto& o) { o.block_s = kNaN; }), "request.block_s",
              "block_s");
  ExpectField(ErrorOf<SteadyStateOptions>([](auto& o) { o.window_blocks = 0; }),
              "request.window_blocks", "window_blocks");
  ExpectField(ErrorOf<SteadyStateOptions>([](auto& o) { o.threshold_sigmas = 0; }),
              "request.threshold_sigmas", "threshold_sigmas");
  // The detector refuses bad options itself.
  SteadyStateOptions bad;
  bad.block_s = 0;
  EXPECT_THROW(SteadyStateDetector(100.0, bad), Error);
}

TEST(HwOptions, SimRigBackendAndWorld) {
  ExpectField(ErrorOf<SimRigOptions>([](auto& o) { o.time_scale = -1; }), "request.time_scale",
              "time_scale");
  ExpectField(ErrorOf<SimRigOptions>([](auto& o) { o.sample_rate_hz = 20000; }),
              "request.sample_rate_hz", "sample_rate_hz");
  ExpectField(ErrorOf<SimRigOptions>([](auto& o) { o.buffer_s = 0; }), "request.buffer_s",
              "buffer_s");
  ExpectField(ErrorOf<SimRigOptions>([](auto& o) { o.faults.garble_probability = 1.5; }),
              "faults.bad-number", "faults");
  ExpectField(ErrorOf<SimBackendOptions>([](auto& o) { o.model = "quantum"; }), "sim.model",
              "sim_model");
  ExpectField(ErrorOf<SimBackendOptions>([](auto& o) { o.rig.stall_detect_s = 0; }),
              "request.stall_detect_s", "stall_detect_s");
  ExpectField(ErrorOf<FirstOrderWorldOptions>([](auto& o) { o.loop_tau_s = 0; }),
              "request.loop_tau_s", "loop_tau_s");
  ExpectField(ErrorOf<FirstOrderWorldOptions>([](auto& o) { o.crank_rate_deg_s = -22; }),
              "request.crank_rate_deg_s", "crank_rate_deg_s");
}

TEST(HwOptions, TimeScaleText) {
  EXPECT_EQ(ParseTimeScale("max"), 0.0);
  EXPECT_EQ(ParseTimeScale("250"), 250.0);
  for (const char* bad : {"0", "-3", "fast", "nan", ""}) {
    try {
      ParseTimeScale(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      ExpectField(e, "request.time_scale", "time_scale");
      EXPECT_EQ(e.facts().value, bad);
    }
  }
}

TEST(HwOptions, FaultSpecNamesTheFieldAndTheItem) {
  struct Case {
    const char* spec;
    const char* id;
  };
  for (const Case& c :
       {Case{"meteor", "faults.unknown"}, Case{"stuck", "faults.missing-key"},
        Case{"stuck:move=-1", "faults.bad-number"}, Case{"garble:p=1.5", "faults.bad-number"},
        Case{"garble:q=1", "faults.unknown-key"}}) {
    try {
      ParseFaultSpec(c.spec);
      ADD_FAILURE() << c.spec;
    } catch (const Error& e) {
      ExpectField(e, c.id, "faults");
      EXPECT_NE(std::string(e.what()).find(c.spec), std::string::npos) << e.what();
    }
  }
  const FaultSpec f = ParseFaultSpec("garble:p=1:seed=4,stuck:move=3");
  EXPECT_EQ(f.garble_probability, 1.0);
  EXPECT_EQ(f.garble_seed, 4u);
  EXPECT_EQ(*f.stuck_move, 3);
}

TEST(HwOptions, ProtocolAndExport) {
  ProtocolRigOptions p;
  p.tcp_host = "127.0.0.1";
  p.tcp_port = "5025";
  p.reply_timeout_s = 0;
  try {
    p.Validate();
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    ExpectField(e, "request.reply_timeout_s", "reply_timeout_s");
    EXPECT_EQ(e.facts().allowed, "(0, 86400]");
    EXPECT_EQ(e.facts().unit, "s");
  }
  ExpectField(ErrorOf<ProtocolRigOptions>([](auto& o) {
                o.serial_device = "/dev/null";
                o.baud = 0;
              }),
              "request.baud", "baud");
  ExpectField(ErrorOf<ProtocolRigOptions>([](auto&) {}), "request.backend", "backend");
  ExpectField(ErrorOf<ExportOptions>([](auto& o) { o.batches = 1; }), "request.batches", "batches");
  ExpectField(ErrorOf<ExportOptions>([](auto& o) { o.lock_repeatability_arcsec = 3601; }),
              "request.lock_repeatability_arcsec", "lock_repeatability_arcsec");
}

}  // namespace
}  // namespace dtg::hw
