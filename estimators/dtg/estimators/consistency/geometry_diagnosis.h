// Diagnoses that name causes (docs/physics.md, "Consistency gate"): when the rows do not fit the
// model (fit.inconsistent) or the joint fit fails on them (joint.no-convergence,
// joint.unobservable), the likely cause is often a fault of the stand's geometry, not of the
// gyro: the base was not turned between base azimuths, the frame was not turned between
// starts, or two positions were swapped (a label swap in the plan, or in one start). Each such
// fault is a hypothesis about where the rows were really measured. The diagnosis rewrites the
// rows under each hypothesis:
//   base not turned   every row at the first base azimuth, or the rows of one azimuth at the
//                     previous one (the turn to it failed)
//   frame not turned  every row at the first frame angle theta, or the rows of one start at the
//                     previous start's theta; a row then stands where the label with that
//                     (theta, phi) stands and takes that label (its passport angles)
//   X and Y swapped   the rows of X at Y's stop with Y's label and vice versa, in every start
//                     or in one start
// and re-fits each by the joint least-squares fit in the failing fit's configuration (angles
// held or estimated, the same priors; unobservable directions admitted), testing its chi2
// against the stated noise as the gate does (chi2(dof), or F(dof, nu) with sigmas from the
// samples). A hypothesis is named only when its rows are consistent (p >= alpha) while the rows
// as labelled are not; when several are, the data cannot tell them apart and the diagnosis says
// so; without sigma columns nothing can be tested against the noise and it says that too.
//
// Pure: no state, no output; it calls JointCalibration on copies of the rows. A call made from
// inside a diagnosis (a hypothesis' own re-fit failing) returns "not run", so that the joint
// fit's error paths may call it.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

enum class GeometryFault { kBaseNotTurned, kFrameNotTurned, kPositionsSwapped };

// One hypothesis: what it says, in words for a message, and the rows as they would have been
// measured under it (labels, theta, phi and base azimuth changed; currents and sigmas as read).
struct GeometryHypothesis {
  GeometryFault fault = GeometryFault::kBaseNotTurned;
  std::string description;  // e.g. "the base was not turned (every row at base azimuth 0 deg)"
  MeasurementSet rows;
};

// The hypotheses the rows allow, in a fixed order (base, frame, swaps; each in the order the rows
// name azimuths, starts and labels), none repeated (two hypotheses giving the same rows are one),
// at most `max_hypotheses` (the first ones). Rows are taken in their file order, which is the
// order of execution in the files dtgcal writes.
std::vector<GeometryHypothesis> GeometryHypotheses(const MeasurementSet& set, int max_hypotheses);

// A chi2 and its degrees of freedom (of the whitened residuals, priors included).
struct Misfit {
  double chi2 = 0.0;
  int dof = 0;
};

// How one set of rows fitted.
struct FitVerdict {
  bool fitted = false;  // false: the re-fit failed (`failure`: its error id) or left no dof
  std::string failure;
  Misfit misfit;
  double p_value = 0.0;
  bool consistent = false;  // p_value >= alpha
};

struct HypothesisVerdict {
  GeometryFault fault = GeometryFault::kBaseNotTurned;
  std::string description;
  FitVerdict fit;
};

struct GeometryDiagnosisInput {
  GeometryDiagnosisInput(const MeasurementSet& rows, StandPassport given, Site at,
                         JointOptions options = {})
      : set(&rows), passport(std::move(given)), site(at), fit(std::move(options)) {}
  const MeasurementSet* set = nullptr;  // the rows as the failing fit weighted them
  StandPassport passport;               // as that fit was given it (priors when estimated)
  Site site;
  // The failing fit's configuration. Its robust loss and drift walk are left out of the re-fits
  // (chi2 is of the whitened residuals themselves); unobservable directions are admitted (a
  // hypothesis may collapse positions onto each other), their columns not counted in dof.
  JointOptions fit;
  double alpha = 1e-3;  // the gate's significance level
  // Degrees of freedom of the noise level (F-test denominator); infinite: the sigmas are known.
  // Not given: infinite, or, when every row has sigma_dof, the smallest of them (the widest
  // tail, so that no hypothesis is refused for the noise level's own scatter).
  std::optional<double> noise_dof;
  // The failing fit's own misfit where the rows as labelled have no converged answer to re-fit
  // (joint.no-convergence: the stopping point; joint.unobservable: the converged fit); not given:
  // the rows as labelled are re-fitted like the hypotheses.
  std::optional<Misfit> original;
  // The cost is one joint fit per hypothesis (72 for one session of 4 azimuths x 8 positions,
  // more with more starts): larger sets are not diagnosed, and a re-fit that has not converged
  // within max_iterations counts as not consistent. The rows of the true hypothesis fit within
  // their noise and converge in a few iterations from the linear starting values; a wrong one
  // iterates on (measured on 128 rows with the passport estimated: 24 s with 200 iterations,
  // 3 s with 20, the same verdict; one session: 0.2 s).
  int max_rows = 256;
  int max_hypotheses = 160;
  int max_iterations = 20;
};

struct GeometryDiagnosis {
  bool ran = false;     // false: nothing tested (the reason is in `summary`, or none)
  FitVerdict original;  // the rows as labelled
  std::vector<HypothesisVerdict> tested;
  std::vector<int> consistent;  // indices into `tested` whose rows are consistent
  // The verdict as text for an error message (one paragraph, starting "diagnosis:"); empty when
  // there is nothing to add (the rows as labelled are consistent, or no hypothesis applies).
  std::string summary;
  // The named cause: the one consistent hypothesis, when the rows as labelled are not.
  const HypothesisVerdict* Cause() const;
};

GeometryDiagnosis DiagnoseGeometry(const GeometryDiagnosisInput& in);

// `error` with the diagnosis' summary appended to its message (kind, id, reason, state and facts
// kept), or `error` itself when the summary is empty: what the joint fit's error paths throw.
Error WithGeometryDiagnosis(const Error& error, const GeometryDiagnosisInput& in);

}  // namespace dtg
