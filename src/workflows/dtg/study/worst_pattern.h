// The adversarial misalignment of docs/physics.md section 10: +-eps on every angle of every
// position, with the signs that maximise the spectral radius of the iterative method's iteration
// matrix. Found by single-flip hill climbing from 12 seeded random starts over the 2^(3n) patterns;
// an independent numpy search (30 restarts) gives the same maximum for the seed's plan (0.3569 at
// 5 deg, tests/estimators/seed/seed_solvers_test.cc).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dtg/dtg_model.h"
#include "dtg/site.h"

namespace dtg::study {

struct LabelledPosition {
  std::string label, start;
  double theta_deg = 0, phi_deg = 0;
};

// Signs (+1/-1) per label and angle (alpha, beta, gamma), searched at `search_eps_deg`.
std::map<std::string, std::array<int, 3>> WorstSignPattern(
    const std::vector<LabelledPosition>& positions, const GyroParameters& gyro, const Site& site,
    double search_eps_deg = 5.0);

}  // namespace dtg::study
