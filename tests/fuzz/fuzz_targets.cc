#include "fuzz_targets.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "dtg/allan/allan_series.h"
#include "dtg/allan/rate_series.h"
#include "dtg/app/gyro_spec.h"
#include "dtg/app/session_site.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/report/lab_file.h"
#include "dtg/samples_csv.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/site.h"
#include "dtg/study/study_spec.h"
#include "dtg/text_number.h"
#include "fw_host.h"

namespace dtg::fuzz {

namespace {

void MeasurementsCsv(const std::string& in) { ParseMeasurementsCsv(in, "fuzz.csv"); }
void PassportJson(const std::string& in) { ParsePassportJson(in, "fuzz.json"); }
void PlanYaml(const std::string& in) { ParseTestPlanYaml(in, "fuzz.yaml"); }
void GyroYaml(const std::string& in) { sim::ParseGyroDescriptionYaml(in, "fuzz.yaml"); }
void SiteYaml(const std::string& in) { ParseSiteYaml(in, "fuzz.yaml"); }
void GyroSpecYaml(const std::string& in) { app::ParseGyroSpec(in, "fuzz.yaml"); }
void LabYaml(const std::string& in) { report::ParseLabFile(in, "fuzz.yaml"); }

// The raw-samples reader and what `dtgcal allan` does with what it accepts: the rate series (the
// spacing check) and the whole analysis of each, in mA and through a K.
void SamplesCsv(const std::string& in) {
  const std::vector<SampleBlock> blocks = ParseSamplesCsv(in, "fuzz.csv");
  Eigen::Matrix2d K;
  K << 75.0, 0.5, -0.5, 74.0;
  for (const auto& k : {std::optional<Eigen::Matrix2d>(), std::optional<Eigen::Matrix2d>(K)})
    for (const allan::RateSeries& s : allan::RateSeriesOf(blocks, k, "fuzz.csv"))
      allan::AnalyseSeries(s, {}, "fuzz.csv");
}

// A study names its plan and gyro files relative to itself: placed in data/studies/, the shipped
// ones ("../plans/eight-position.yaml") resolve.
void StudyYaml(const std::string& in) {
  study::ParseStudySpec(in, std::string(DTG_SOURCE_DIR) + "/data/studies/fuzz.yaml");
}

// The device's command parser (the emulator's firmware) on a fast simulated stand: one command per
// line, at most 32 lines. A fresh device per input, so that a finding reproduces from its file.
// The parser, not the physics, is under test: the stand samples at 10 Hz (the firmware's lowest
// useful rate) instead of 100 and buffers 60 s instead of 600, which makes a device-second ten
// times cheaper to simulate and a fetch (framed and CRC'd) a hundred times shorter.
void ProtocolCommand(const std::string& in) {
  static const TestPlan plan =
      ReadTestPlanYaml(std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml");
  hw::SimBackendOptions o;
  o.site = MakeSite(55.75, 0.0);
  o.model = "first-order";
  o.rig.sample_rate_hz = 10.0;
  o.rig.buffer_s = 60.0;
  std::unique_ptr<hw::SimRig> rig = hw::MakeSimRig(o, plan);
  hw::protocol::DeviceFirmware firmware(*rig);
  std::istringstream lines(in);
  std::string line;
  // Lawful commands may take the device minutes (a move up to 300 device-s, a fetch as long as
  // the samples it asks for): an input stops after 120 device-s (a few moves), so that one stays
  // cheap; every command is still reached from the first lines of an input.
  for (int n = 0; n < 32 && std::getline(lines, line) && rig->DeviceTime_s() < 120.0; ++n)
    firmware.Handle(line);
}

// The stand controller's firmware core (hw/firmware/core) on the host's simulated board: the bytes
// as a client sends them, at most 300 device-s of it. Beyond memory errors, two findings: a reply
// whose frame or CRC is wrong, and the frame (xi) turning with the drive on or the loop closed.
void FirmwareCommand(const std::string& in) {
  fw_host_options o;
  fw_host_default_options(&o);
  std::string out;
  fw_host_start(
      &o,
      [](void* context, std::uint8_t byte) {
        static_cast<std::string*>(context)->push_back(static_cast<char>(byte));
      },
      &out);
  fw_host_feed(reinterpret_cast<const std::uint8_t*>(in.data()), in.size());
  fw_host_run(300.0);
  while (!out.empty()) {
    const long length = hw::protocol::ReplyFrameLength(out);
    std::string payload;
    bool is_block = false;
    if (length <= 0 || !hw::protocol::UnframeReply(out.substr(0, static_cast<std::size_t>(length)),
                                                   &payload, &is_block))
      throw std::logic_error("firmware reply without a good frame: " + out.substr(0, 80));
    out.erase(0, static_cast<std::size_t>(length));
  }
  if (fw_host_unsafe_steps() != 0) throw std::logic_error("the frame turned unsafely");
}

// The host's reply parser: frames cut from the byte stream as the link does, their CRC checked,
// blocks decoded as sample records and line replies read as the protocol rig reads them.
void ProtocolReply(const std::string& in) {
  std::string buffer = in;
  for (int n = 0; n < 64; ++n) {
    const long length = hw::protocol::ReplyFrameLength(buffer);
    if (length <= 0) break;
    const std::string frame = buffer.substr(0, static_cast<std::size_t>(length));
    buffer.erase(0, static_cast<std::size_t>(length));
    std::string payload;
    bool is_block = false;
    if (!hw::protocol::UnframeReply(frame, &payload, &is_block)) continue;
    if (is_block) {
      std::vector<hw::CurrentSample> samples;
      hw::protocol::DecodeSamples(payload, &samples);
      continue;
    }
    ParseFiniteDouble(payload);
    ParseLong(payload);
    for (const std::string& f : hw::protocol::ReplyFields(payload)) {
      ParseFiniteDouble(f);
      ParseLong(f);
    }
  }
}

// What a resume reads back from a session's archived text (src/workflows/dtg/app/session_run.cc):
// the first byte picks the column, the rest is its text: '0' site_json, '1' backend_options_json,
// '2' plan_yaml.
void SessionMetadata(const std::string& in) {
  if (in.empty()) return;
  hw::SessionRecord s;
  s.name = "fuzz";
  const std::string text = in.substr(1);
  switch (in[0] % 3) {
    case 0:
      s.site_json = text;
      app::SessionSite(s);
      break;
    case 1:
      s.backend_options_json = text;
      app::SessionBackendOptions(s);
      app::SessionLockRepeatability_arcsec(s);
      break;
    default:
      s.plan_yaml = text;
      ParseTestPlanYaml(s.plan_yaml, "archive:fuzz:plan");
      break;
  }
}

// An archive file as found on disk, damaged or foreign in any way: every reader's query, then a
// writer's open (the damage check), must end in dtg::Error, never a crash or another exception.
// The bytes go to one file per process (SQLite reads files, not memory), with no WAL beside it.
void ArchiveFile(const std::string& in) {
  static const std::string path =
      (std::getenv("TMPDIR") ? std::string(std::getenv("TMPDIR")) : std::string("/tmp")) +
      "/dtg-fuzz-archive-" + std::to_string(getpid()) + ".db";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
  { std::ofstream(path, std::ios::binary) << in; }
  {
    hw::Archive reader(path, hw::OpenMode::kReadOnly);
    for (const hw::SessionRecord& s : reader.Sessions()) {
      reader.Events(s.id);
      reader.Results(s.id);
      reader.Owner(s.id);
      for (const hw::PositionRecord& p : reader.Positions(s.id))
        for (const hw::MeasurementRecord& m : reader.Measurements(p.id)) reader.Samples(m.id);
    }
    reader.Passports("");
    reader.Labs();
    reader.CertificateNumbers();
  }
  hw::Archive writer(path, hw::OpenMode::kReadWrite);
  writer.Sessions();
}

}  // namespace

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"measurements_csv", &MeasurementsCsv},
      {"passport_json", &PassportJson},
      {"plan_yaml", &PlanYaml},
      {"gyro_yaml", &GyroYaml},
      {"study_yaml", &StudyYaml},
      {"site_yaml", &SiteYaml},
      {"samples_csv", &SamplesCsv},
      {"protocol_command", &ProtocolCommand},
      {"protocol_reply", &ProtocolReply},
      {"session_metadata", &SessionMetadata},
      {"gyro_spec_yaml", &GyroSpecYaml},
      {"archive_file", &ArchiveFile},
      {"lab_yaml", &LabYaml},
      {"firmware_command", &FirmwareCommand},
  };
  return targets;
}

const FuzzTarget* FindFuzzTarget(const std::string& name) {
  for (const FuzzTarget& t : FuzzTargets())
    if (name == t.name) return &t;
  return nullptr;
}

void RunFuzzInput(const FuzzTarget& target, const std::string& input) {
  try {
    target.parse(input);
  } catch (const dtg::Error&) {
    // Rejected input: the parser's normal outcome.
  }
}

}  // namespace dtg::fuzz
