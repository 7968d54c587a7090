// A reference session on the dynamic model, following the seed's procedure (docs/physics.md section
// 13): per start, with the drive off and the rotor run down, turn the frame (xi) to the start's
// theta; spin up; close the loop; then for each position turn the platform (z, loop closed),
// settle, sample the currents at the plan's rate for the dwell; at the end open the loop and
// switch the drive off. The row means carry sigma = noise / sqrt(N) (white noise and dithered
// ADC only: use it with the random walk off).
//
// For tests and benchmarks only: the production sequencer is hw/dtg/hw/sequencer's, on the sim
// backend.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dtg/measurements.h"
#include "dtg/plan.h"
#include "dtg/sim/current_adc.h"
#include "dtg/sim/physics/gyro_on_stand.h"
#include "dtg/units.h"

namespace dtg::sim::test {

struct DynamicSession {
  MeasurementSet set;
  std::vector<Eigen::Vector2d> w0_deg_h;  // truth per start
  double simulated_s = 0.0;
  int stop_hits = 0;
};

inline void WaitMoveDone(sim::physics::GyroOnStand& g, sim::physics::Axis axis) {
  while (!g.AxisMoveDone(axis)) g.Step();
}

inline DynamicSession RunDynamicSession(const TestPlan& plan, sim::physics::GyroOnStand& g) {
  using sim::physics::Axis;
  DynamicSession out;
  const int steps_per_sample = std::max(
      1, static_cast<int>(std::lround(g.config().constants.loop_rate_hz / plan.sample_rate_hz)));
  const GyroNoise& noise = g.config().gyro.noise;
  const CurrentAdc adc(noise.adc_bits, noise.adc_range_mA);
  for (const PlannedStart& start : plan.starts) {
    const int xi = static_cast<int>(std::lround(start.positions.front().theta_deg / 45.0));
    g.SetBaseAzimuth(start.base_azimuth_deg);
    if (g.AxisIndex(Axis::kXi) != xi) {
      g.SetLoopClosed(false);
      g.SetDrive(false);
      while (g.SpinFraction() >= g.config().constants.drive.caged_spin_fraction) g.Step();
      g.MoveAxisToIndex(Axis::kXi, xi);
      WaitMoveDone(g, Axis::kXi);
    }
    g.SetDrive(true);
    while (!g.SpunUp()) g.Step();
    g.SetLoopClosed(true);
    out.w0_deg_h.push_back(g.StartDrift_deg_h());
    for (const PlannedPosition& p : start.positions) {
      const int z_now = g.AxisIndex(Axis::kZ);
      const int z_want = static_cast<int>(std::lround(p.phi_deg / 45.0));
      const int diff = ((z_want - z_now) % 8 + 12) % 8 - 4;  // shortest way round, [-4, 3]
      if (diff != 0) {
        g.MoveAxisToIndex(Axis::kZ, z_now + diff);
        WaitMoveDone(g, Axis::kZ);
      }
      g.Advance(p.settle_s);
      const long n = std::max(1L, std::lround(p.dwell_s * plan.sample_rate_hz));
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (long i = 0; i < n; ++i) {
        for (int k = 0; k < steps_per_sample; ++k) g.Step();
        sum += g.ReadCurrents_mA();
      }
      MeasurementRow row;
      row.gyro = g.config().gyro.id;
      row.start = start.id;
      row.position = p.label;
      row.theta_deg = p.theta_deg;
      row.phi_deg = p.phi_deg;
      row.base_azimuth_deg = start.base_azimuth_deg;
      row.J_mA = sum / static_cast<double>(n);
      const double s = noise.noise_current_sigma_mA;
      const double sigma = std::sqrt(s * s / static_cast<double>(n) + adc.MeanVariance_mA2(s, n));
      if (sigma > 0) row.sigma_J_mA = Eigen::Vector2d::Constant(sigma);
      row.samples = n;
      row.duration_s = p.dwell_s;
      out.set.rows.push_back(row);
    }
    g.SetLoopClosed(false);
    g.SetDrive(false);
  }
  out.simulated_s = g.time_s();
  out.stop_hits = g.RotorStopHits();
  return out;
}

}  // namespace dtg::sim::test
