#include "support/test_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "support/child_process.h"

#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg::test {

namespace fs = std::filesystem;

namespace {
std::string Drain(int fd) {
  std::string s;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<size_t>(n));
  return s;
}
}  // namespace

CommandResult RunDtgcal(const std::vector<std::string>& args, const std::string& stdin_text) {
  int out_pipe[2], err_pipe[2], in_pipe[2];
  if (::pipe(out_pipe) || ::pipe(err_pipe) || ::pipe(in_pipe)) throw std::runtime_error("pipe");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork");
  if (pid == 0) {
    ::dup2(in_pipe[0], 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1], in_pipe[0], in_pipe[1]})
      ::close(fd);
    hw::test::ExecDtgcal(args);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ::close(in_pipe[0]);
  std::thread feeder([&] {
    size_t done = 0;
    while (done < stdin_text.size()) {
      const ssize_t n = ::write(in_pipe[1], stdin_text.data() + done, stdin_text.size() - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::close(in_pipe[1]);
  });
  CommandResult r;
  std::thread err_reader([&] { r.err = Drain(err_pipe[0]); });
  r.out = Drain(out_pipe[0]);
  err_reader.join();
  feeder.join();
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

ScratchDir::ScratchDir() {
  std::string tmpl = (fs::temp_directory_path() / "dtgtest-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp");
  path_ = tmpl;
}
ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}
void ScratchDir::Write(const std::string& name, const std::string& contents) const {
  std::ofstream(File(name), std::ios::binary) << contents;
}
std::vector<std::string> ScratchDir::Files() const {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
bool FileExists(const std::string& path) { return fs::exists(path); }

GyroParameters Table2Gyro() {
  GyroParameters g;
  g.scale_deg_h_mA[kKx] = 74.932;
  g.scale_deg_h_mA[kKy] = 74.437;
  g.scale_deg_h_mA[kKxy] = 1.502;
  g.scale_deg_h_mA[kKyx] = -1.436;
  g.gdrift_deg_h_g[kWgx] = 2.050;
  g.gdrift_deg_h_g[kWgy] = 2.070;
  g.gdrift_deg_h_g[kWkvx] = 0.279;
  g.gdrift_deg_h_g[kWkvy] = 0.260;
  return g;
}

std::vector<SyntheticPosition> EightPositionPlan(double base_azimuth_deg,
                                                 const std::string& start_suffix) {
  std::vector<SyntheticPosition> plan;
  const char* letters = "ABCD";
  for (int group = 1; group <= 2; ++group)
    for (int k = 0; k < 4; ++k)
      plan.push_back({std::to_string(group) + letters[k],
                      "s" + std::to_string(group) + start_suffix, group == 1 ? 0.0 : 90.0, 90.0 * k,
                      base_azimuth_deg});
  return plan;
}

TestPlan EightPositionTestPlan(double sample_rate_hz, double dwell_s, double settle_s,
                               const std::string& name) {
  TestPlan plan;
  plan.name = name;
  plan.sample_rate_hz = sample_rate_hz;
  for (const SyntheticPosition& sp : EightPositionPlan()) {
    if (plan.starts.empty() || plan.starts.back().id != sp.start) {
      plan.starts.emplace_back();
      plan.starts.back().id = sp.start;
    }
    PlannedPosition p;
    p.label = sp.label;
    p.theta_deg = sp.theta_deg;
    p.phi_deg = sp.phi_deg;
    p.dwell_s = dwell_s;
    p.settle_s = settle_s;
    plan.starts.back().positions.push_back(p);
  }
  return plan;
}

MeasurementSet SyntheticMeasurements(const std::vector<SyntheticPosition>& plan,
                                     const GyroParameters& gyro,
                                     const std::map<std::string, Eigen::Vector2d>& w0_deg_h,
                                     const StandPassport& passport, const Site& site,
                                     const std::string& gyro_id) {
  MeasurementSet set;
  set.source = "synthetic";
  for (const SyntheticPosition& p : plan) {
    const std::array<double, 3> e = passport.AnglesRad(p.label);
    const Mat3<double> At = CaseFromGeo(p.theta_deg * kDegToRad, p.phi_deg * kDegToRad,
                                        p.base_azimuth_deg * kDegToRad, e[0], e[1], e[2]);
    const CaseInputs<double> in = CaseInputsOf(At, site.EarthRate_g_deg_h());
    const Eigen::Vector2d w0 =
        w0_deg_h.count(p.start) ? w0_deg_h.at(p.start) : Eigen::Vector2d::Zero();
    MeasurementRow r;
    r.gyro = gyro_id;
    r.start = p.start;
    r.position = p.label;
    r.theta_deg = p.theta_deg;
    r.phi_deg = p.phi_deg;
    r.base_azimuth_deg = p.base_azimuth_deg;
    r.J_mA = PredictCurrents_mA(gyro.scale_deg_h_mA.data(), gyro.gdrift_deg_h_g.data(),
                                gyro.wh_deg_h_g2, w0.data(), in);
    set.rows.push_back(r);
  }
  return set;
}

GyroParameters RandomGyro(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> scale(60, 90), small(-3, 3);
  GyroParameters g;
  g.scale_deg_h_mA = {scale(rng), small(rng), small(rng), scale(rng)};
  g.gdrift_deg_h_g = {small(rng), small(rng), small(rng), small(rng)};
  return g;
}

StandPassport RandomPassport(const std::vector<SyntheticPosition>& plan, double max_deg,
                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> a(-max_deg, max_deg);
  StandPassport p;
  p.stand = "random";
  for (const SyntheticPosition& s : plan) {
    PassportEntry& e = p.positions[s.label];
    e.angles_rad = {a(rng) * kDegToRad, a(rng) * kDegToRad, a(rng) * kDegToRad};
  }
  return p;
}

}  // namespace dtg::test
