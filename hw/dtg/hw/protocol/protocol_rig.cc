#include "dtg/hw/protocol/protocol_rig.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>
#include <vector>

#include "dtg/error.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/link.h"
#include "dtg/text_number.h"

namespace dtg::hw {

namespace {

using Clock = std::chrono::steady_clock;

using protocol::ReplyFields;

// Why samples are lost, for hw.samples-lost: the exit-4 error leaves the session resumable, and
// the resume measures the incomplete position again.
constexpr const char* kFellBehind =
    ": the device's sample buffer moved past them because the host fell behind";

class ProtocolRig : public Rig, private Stand, private GyroElectronics {
 public:
  explicit ProtocolRig(const ProtocolRigOptions& o) : o_(o) {
    link_ = o.serial_device.empty() ? protocol::MakeTcpLink(o.tcp_host, o.tcp_port)
                                    : protocol::MakeSerialLink(o.serial_device, o.baud);
    WithLink([] { return 0; });  // connect (and read the identity) under the same rules
  }

  RigIdentity Identity() override { return identity_; }
  Stand& stand() override { return *this; }
  GyroElectronics& gyro() override { return *this; }
  RigTiming Timing() override {
    const std::vector<std::string> f = ReplyFields(Query("SYST:TIMING?"));
    RigTiming t;
    if (f.size() == 2) {
      t.index_step_s = Number(f[0]);
      t.spin_up_s = Number(f[1]);
    }
    return t;
  }
  double DeviceTime_s() override { return Number(Query("SYST:TIME?")); }
  void SetBaseAzimuth(double azimuth_deg) override {
    try {
      Command("STAND:BASE " + std::to_string(azimuth_deg));
    } catch (const dtg::Error& e) {
      // A real stand's controller does not know the emulator-only command: turned by hand.
      if (e.id() != "hw.device-undefined-header") throw;
      ThrowHardware("hw.base-manual",
                    "the stand's base is turned by hand (the device does not "
                    "know STAND:BASE)");
    }
  }
  void SetEventSink(EventSink events) override { events_ = std::move(events); }

  PositionCode ReadPositionCode() override {
    const PositionCode code = ParseCode(Query("STAND:POS?"));
    return code;
  }
  bool Locked() override { return Query("STAND:LOCK?") == "1"; }
  MotorState Motor(StandAxis axis) override {
    const std::string s = Query(std::string("STAND:MOT? ") + AxisName(axis));
    if (s == "IDLE") return MotorState::kIdle;
    if (s == "MOVING") return MotorState::kMoving;
    return MotorState::kStalled;
  }
  GyroStatus Status() override { return ParseStatus(Query("GYRO:STAT?")); }
  std::vector<CurrentSample> Read(std::uint64_t first_seq, std::size_t min_count,
                                  std::size_t max_count) override {
    // The device may need min_count / rate of its time to produce them; a real device runs at
    // time scale 1, the emulator at least as fast.
    const double wait_s = o_.reply_timeout_s + static_cast<double>(min_count) / rate_hz_;
    // A device that states its ring's depth (DATA:DEPTH?) can never hold more from FIRST at once.
    if (depth_ && min_count > *depth_)
      ThrowHardware("hw.device-buffer", "the device holds at most " + std::to_string(*depth_) +
                                            " samples, fewer than the " +
                                            std::to_string(min_count) + " needed at once");
    max_count = std::max(min_count, std::min(max_count, MaxFetch()));
    return WithLink([&] {
      const std::string data =
          Block("DATA:FETCH? " + std::to_string(first_seq) + "," + std::to_string(min_count) + "," +
                    std::to_string(max_count),
                wait_s);
      std::vector<CurrentSample> samples;
      if (!protocol::DecodeSamples(data, &samples))
        ThrowHardware("link.garbled", "sample block of " + std::to_string(data.size()) + " bytes");
      if (samples.size() < min_count)
        ThrowHardware("hw.samples-short", "the device returned " + std::to_string(samples.size()) +
                                              " samples, " + std::to_string(min_count) + " due");
      // The block starts at FIRST and has no gap (docs/protocol.md, DATA:FETCH?): a device that
      // sends what it has from a later seq instead of -230 loses samples all the same.
      for (std::size_t i = 0; i < samples.size(); ++i)
        if (samples[i].seq != first_seq + i)
          ThrowHardware("hw.samples-lost",
                        "the device returned seq " + std::to_string(samples[i].seq) + " where " +
                            std::to_string(first_seq + i) + " was due" + kFellBehind);
      return samples;
    });
  }
  std::uint64_t NextSeq() override {
    const std::optional<long> v = ParseLong(Query("DATA:NEXT?"));
    if (!v || *v < 0) ThrowHardware("hw.protocol", "bad DATA:NEXT? reply");
    return static_cast<std::uint64_t>(*v);
  }
  double SampleRate_hz() override { return rate_hz_; }

 private:
  // A block must arrive within the reply timeout: over a serial line (10 bits a byte) at most
  // half the timeout's worth of 32-byte records; never more than the protocol's 100000, nor than
  // the device's ring holds (DATA:DEPTH?).
  std::size_t MaxFetch() const {
    constexpr std::size_t kProtocolMax = 100000;
    const std::size_t limit = depth_ ? std::min(*depth_, kProtocolMax) : kProtocolMax;
    if (o_.serial_device.empty()) return limit;
    const double records = 0.5 * o_.reply_timeout_s * (o_.baud / 10.0) / 32.0;
    return std::clamp<std::size_t>(static_cast<std::size_t>(records), 1, limit);
  }
  void Move(StandAxis axis, int index) override {
    known_code_.reset();  // unknown until read back after the move
    move_in_flight_ = true;
    WithLink([&] {
      Send(std::string("STAND:MOVE ") + AxisName(axis) + "," + std::to_string(index), "OK",
           o_.reply_timeout_s);
      Send("*OPC?", "1", o_.operation_timeout_s);
      return 0;
    });
    move_in_flight_ = false;
    known_code_ = ParseCode(Query("STAND:POS?"));
  }
  // While a switching command is under way its reply may be what the link lost, so the state
  // check after a reconnection cannot know which state to expect: it skips that item.
  void SetDrive(bool on) override {
    expected_drive_.reset();
    Command(std::string("GYRO:DRIVE ") + (on ? "ON" : "OFF"));
    expected_drive_ = on;
  }
  void WaitSpunUp() override {
    WithLink([&] {
      // Re-issuing DRIVE ON is harmless and restores the pending spin-up after a reconnection.
      Send("GYRO:DRIVE ON", "OK", o_.reply_timeout_s);
      Send("*OPC?", "1", o_.operation_timeout_s);
      return 0;
    });
  }
  void SetLoop(bool closed) override {
    expected_loop_.reset();
    Command(std::string("GYRO:LOOP ") + (closed ? "CLOSED" : "OPEN"));
    expected_loop_ = closed;
  }

  static double Number(const std::string& text) {
    const std::optional<double> v = ParseFiniteDouble(text);
    if (!v) ThrowHardware("hw.protocol", "expected a number, the device replied '" + text + "'");
    return *v;
  }
  static PositionCode ParseCode(const std::string& text) {
    const std::vector<std::string> f = ReplyFields(text);
    const std::optional<long> xi = f.size() == 2 ? ParseLong(f[0]) : std::nullopt;
    const std::optional<long> z = f.size() == 2 ? ParseLong(f[1]) : std::nullopt;
    if (!xi || !z) ThrowHardware("hw.protocol", "bad position code reply '" + text + "'");
    return {static_cast<int>(*xi), static_cast<int>(*z)};
  }
  static GyroStatus ParseStatus(const std::string& text) {
    const std::vector<std::string> f = ReplyFields(text);
    if (f.size() != 5) ThrowHardware("hw.protocol", "bad GYRO:STAT? reply '" + text + "'");
    GyroStatus s;
    s.drive_on = f[0] == "1";
    s.spun_up = f[1] == "1";
    s.loop_closed = f[2] == "1";
    s.rotor_at_stop = f[3] == "1";
    s.loop_saturated = f[4] == "1";
    return s;
  }

  void Event(const std::string& kind, const std::string& message) {
    if (events_) events_(kind, message);
  }

  // One exchange, no retry: send, read one reply; device errors become hw.device-error, or
  // hw.device-undefined-header (-113) when the device does not know the command, or
  // hw.samples-lost (-230) when it no longer holds the samples asked for.
  std::string Exchange(const std::string& command, double timeout_s, bool block) {
    link_->Write(command + "\n", o_.reply_timeout_s);
    bool is_block = false;
    const std::string reply = link_->ReadReply(timeout_s, &is_block);
    if (!is_block && reply == protocol::kBusyPayload)
      ThrowHardware("link.busy", link_->Name() + " serves another client");
    if (!is_block && reply.rfind("ERR -230,", 0) == 0)  // DATA:FETCH?: FIRST no longer held
      ThrowHardware("hw.samples-lost",
                    "the device refused '" + command + "': " + reply.substr(4) + kFellBehind);
    if (!is_block && reply.rfind("ERR ", 0) == 0)
      ThrowHardware(
          reply.rfind("ERR -113,", 0) == 0 ? "hw.device-undefined-header" : "hw.device-error",
          "the device refused '" + command + "': " + reply.substr(4));
    if (is_block != block)
      ThrowHardware("link.garbled", "unexpected reply kind to '" + command + "'");
    return reply;
  }
  void Send(const std::string& command, const std::string& expected, double timeout_s) {
    const std::string reply = Exchange(command, timeout_s, false);
    if (reply != expected)
      ThrowHardware("hw.protocol",
                    "'" + command + "' answered '" + reply + "', not '" + expected + "'");
  }
  std::string Block(const std::string& command, double timeout_s) {
    return Exchange(command, timeout_s, true);
  }
  std::string Query(const std::string& command) {
    return WithLink([&] { return Exchange(command, o_.reply_timeout_s, false); });
  }
  void Command(const std::string& command) {
    WithLink([&] {
      Send(command, "OK", o_.reply_timeout_s);
      return 0;
    });
  }

  // Connects and checks that the device is the one we were talking to, in the state we left it.
  void Connect() {
    link_->Open(o_.reply_timeout_s);
    const std::vector<std::string> idn = ReplyFields(Exchange("*IDN?", o_.reply_timeout_s, false));
    if (idn.size() < 4) ThrowHardware("hw.protocol", "bad *IDN? reply");
    RigIdentity id{idn[2], idn[3], idn[0] + "," + idn[1]};
    if (connected_once_ &&
        (id.stand_serial != identity_.stand_serial || id.gyro_serial != identity_.gyro_serial))
      ThrowHardware("hw.state-changed", "after reconnecting, the device identifies as " +
                                            id.stand_serial + "/" + id.gyro_serial + ", not " +
                                            identity_.stand_serial + "/" + identity_.gyro_serial);
    identity_ = id;
    rate_hz_ = Number(Exchange("DATA:RATE?", o_.reply_timeout_s, false));
    if (!(rate_hz_ > 0)) ThrowHardware("hw.protocol", "the device reports no sample rate");
    depth_ = Depth();
    if (connected_once_) {
      const PositionCode code = ParseCode(Exchange("STAND:POS?", o_.reply_timeout_s, false));
      if (known_code_ && !move_in_flight_ && code != *known_code_)
        ThrowHardware("hw.state-changed", "after reconnecting, the stand reports " +
                                              ToString(code) + ", expected " +
                                              ToString(*known_code_));
      const GyroStatus s = ParseStatus(Exchange("GYRO:STAT?", o_.reply_timeout_s, false));
      if ((expected_drive_ && s.drive_on != *expected_drive_) ||
          (expected_loop_ && s.loop_closed != *expected_loop_))
        ThrowHardware("hw.state-changed",
                      "after reconnecting, the gyro's drive/loop state differs from the last "
                      "commanded one (device reset?)");
      Event("link", "reconnected to " + link_->Name() + "; identity, position " + ToString(code) +
                        " and gyro state verified");
    }
    connected_once_ = true;
    connected_ = true;
  }

  // DATA:DEPTH? (docs/protocol.md); a device without it (-113) keeps at least 10 minutes' worth.
  std::optional<std::size_t> Depth() {
    try {
      const std::optional<long> v = ParseLong(Exchange("DATA:DEPTH?", o_.reply_timeout_s, false));
      if (!v || *v < 1) ThrowHardware("hw.protocol", "bad DATA:DEPTH? reply");
      return static_cast<std::size_t>(*v);
    } catch (const dtg::Error& e) {
      if (e.id() != "hw.device-undefined-header") throw;
      return std::nullopt;
    }
  }

  template <typename F>
  auto WithLink(F f) -> decltype(f()) {
    std::optional<Clock::time_point> lost_since;
    int garbled = 0;
    for (;;) {
      try {
        if (!connected_) Connect();
        return f();
      } catch (const dtg::Error& e) {
        if (!IsLinkError(e)) throw;
        if (e.id() == "link.garbled" && connected_ && ++garbled <= o_.garbled_retries) {
          Event("retry", std::string("garbled reply, repeating the command: ") + e.what());
          // A partial frame may still arrive; a fresh connection is the only clean resync.
          link_->Close();
          connected_ = false;
          continue;
        }
        link_->Close();
        connected_ = false;
        const Clock::time_point now = Clock::now();
        if (!lost_since) {
          lost_since = now;
          Event("link", std::string("link lost, reconnecting: ") + e.what());
        }
        if (now - *lost_since > std::chrono::duration<double>(o_.link_timeout_s))
          ThrowHardware("link.lost", "no working link to " + link_->Name() + " for " +
                                         std::to_string(o_.link_timeout_s) +
                                         " s; last error: " + e.what());
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
      }
    }
  }

  ProtocolRigOptions o_;
  std::unique_ptr<protocol::Link> link_;
  EventSink events_;
  RigIdentity identity_;
  double rate_hz_ = 100.0;
  std::optional<std::size_t> depth_;  // the device's ring (DATA:DEPTH?); none: 10 minutes' worth
  bool connected_ = false, connected_once_ = false, move_in_flight_ = false;
  std::optional<PositionCode> known_code_;
  std::optional<bool> expected_drive_, expected_loop_;
};

}  // namespace

void ProtocolRigOptions::Validate() const {
  if (serial_device.empty() == tcp_host.empty())
    ThrowBadField("request.backend",
                  RequestField("backend") +
                      " names one link: a TCP host and port, or a serial "
                      "device",
                  {"backend", "", "tcp:HOST:PORT, serial:DEV", "", {}});
  CheckInRange("request.baud", "baud", baud, kBaudRange, "");
  CheckInRange("request.reply_timeout_s", "reply_timeout_s", reply_timeout_s, kTimeoutRange_s, "s");
  CheckInRange("request.operation_timeout_s", "operation_timeout_s", operation_timeout_s,
               kTimeoutRange_s, "s");
  CheckInRange("request.link_timeout_s", "link_timeout_s", link_timeout_s, kTimeoutRange_s, "s");
  CheckInRange("request.garbled_retries", "garbled_retries", garbled_retries, kGarbledRetriesRange,
               "");
}

std::unique_ptr<Rig> MakeProtocolRig(const ProtocolRigOptions& options) {
  options.Validate();
  return std::make_unique<ProtocolRig>(options);
}

}  // namespace dtg::hw
