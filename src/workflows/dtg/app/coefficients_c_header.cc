// The c-header format of the coefficients workflow (dtg/app/coefficients.h, docs/formats.md):
// the coefficients as static const arrays and the compensation of dtg/compensator.h as static
// inline functions, C99 and C++, needing <math.h> (the position's specific force) and <stddef.h>
// only. The functions add in the order of dtg/dtg_model.h (w0, then the g-dependent drift, then
// K J), so that they give the library's numbers to rounding.
#include <Eigen/LU>
#include <cctype>
#include <string>

#include "dtg/app/coefficients.h"
#include "dtg/app/version.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

constexpr double kRadSPerDegH = kDegToRad / kSecondsPerHour;

// A C double literal that reads back exactly: the shortest round-trip text with a decimal point
// or an exponent, so that it is never an integer literal.
std::string CNumber(double v) {
  std::string s = FormatDouble(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// A C string literal: quotes, backslashes and every byte outside printable ASCII escaped (octal,
// three digits, so that a following digit cannot join the escape).
std::string CString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch < 0x20 || ch >= 0x7f || ch == '?') {  // '?': no trigraphs
      const char oct[] = {'\\', static_cast<char>('0' + ((ch >> 6) & 7)),
                          static_cast<char>('0' + ((ch >> 3) & 7)),
                          static_cast<char>('0' + (ch & 7)), 0};
      out += oct;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

// Text for a comment: no comment end, printable ASCII only.
std::string CommentText(const std::string& s) {
  std::string out;
  for (unsigned char ch : s) out += (ch < 0x20 || ch >= 0x7f) ? '?' : static_cast<char>(ch);
  for (std::size_t at = out.find("*/"); at != std::string::npos; at = out.find("*/", at))
    out.replace(at, 2, "* /");
  return out;
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string Matrix2(const Eigen::Matrix2d& m, double f) {
  return "{{" + CNumber(m(0, 0) * f) + ", " + CNumber(m(0, 1) * f) + "}, {" + CNumber(m(1, 0) * f) +
         ", " + CNumber(m(1, 1) * f) + "}}";
}

std::string Vector2(const Eigen::Vector2d& v, double f) {
  return "{" + CNumber(v(0) * f) + ", " + CNumber(v(1) * f) + "}";
}

// dw/dp of a gyro parameter as coefficients of u = (Jx, Jy, nx, ny, nx nz, ny nz), per rate axis:
// the element (row, col) of K or Wn the table gives it, with its sign; wh: nx nz and ny nz.
std::array<std::array<double, 6>, 2> RateBasis(const ParameterInfo& p) {
  std::array<std::array<double, 6>, 2> b{};
  if (p.block == Block::kScale)
    b[static_cast<std::size_t>(p.row)][static_cast<std::size_t>(p.col)] = p.sign;
  else if (p.block == Block::kGDrift)
    b[static_cast<std::size_t>(p.row)][static_cast<std::size_t>(p.col) + 2] = p.sign;
  else
    b[0][4] = b[1][5] = 1.0;
  return b;
}

std::string Validity(const CoefficientsValidity& v) {
  auto line = [](const std::string& key, const std::string& value) {
    return " *   " + key + ": " + CommentText(value.empty() ? "not recorded" : value) + "\n";
  };
  std::string s = line("gyro", v.gyro) + line("result", v.source) + line("method", v.method) +
                  line("session", v.session) + line("archive", v.archive) +
                  line("passport", v.passport);
  if (v.site)
    s += line("site", "latitude " + FormatDouble(v.site->latitude_deg) + " deg, height " +
                          FormatDouble(v.site->height_m) + " m, g " + FormatDouble(v.site->g_mps2) +
                          " m/s^2 (" + v.site->g_source + ")");
  s +=
      line("consistent", !v.consistent   ? "untested"
                         : *v.consistent ? "yes (p = " + FormatDouble(v.p_value.value_or(1.0)) + ")"
                                         : "NO: not a valid calibration");
  s += line("certificate", v.certificate_number) + line("issued (UTC)", v.certificate_issued_utc) +
       line("calibrated (UTC)", v.calibration_utc) + line("temperature", v.temperature);
  return s;
}

struct HeaderWriter {
  const Compensator& c;
  const std::string p;  // the prefix, lower case names
  const std::string P;  // upper case, macros
  std::string out;

  void Constants() {
    const Eigen::Matrix2d K = c.parameters().K(), Wn = c.parameters().Wn();
    const std::size_t n = c.starts().size();
    out += "#define " + P + "_START_COUNT " + std::to_string(n) + "\n";
    out += "#define " + P + "_TURN_ON_MEAN (-1) /* the start argument for a new turn-on */\n";
    out +=
        "#define " + P + "_HAS_TURN_ON_SCATTER " + (c.TurnOnScatter_deg2_h2() ? "1" : "0") + "\n";
    out += "#define " + P + "_PARAMETER_COUNT " + std::to_string(c.covariance_labels().size()) +
           " /* 0: the result has no sigmas, rates without covariance */\n\n";
    out += "static const char " + p + "_gyro_id[] = " + CString(c.gyro().id) + ";\n";
    out += "static const double " + p + "_deg_h_to_rad_s = " + CNumber(kRadSPerDegH) + ";\n";
    out += "static const double " + p + "_deg_to_rad = " + CNumber(kDegToRad) + ";\n\n";
    for (const bool rad_s : {false, true}) {
      const double f = rad_s ? kRadSPerDegH : 1.0;
      const std::string u = rad_s ? "rad_s" : "deg_h", u2 = rad_s ? "rad2_s2" : "deg2_h2";
      out += "/* " + std::string(rad_s ? "rad/s" : "deg/h") + " */\n";
      out += "static const double " + p + "_K_" + u + "_per_mA[2][2] = " + Matrix2(K, f) + ";\n";
      out += "static const double " + p + "_K_inv_mA_per_" + u +
             "[2][2] = " + Matrix2(K.inverse(), 1.0 / f) + ";\n";
      out += "static const double " + p + "_Wn_" + u + "_per_g[2][2] = " + Matrix2(Wn, f) + ";\n";
      out += "static const double " + p + "_wh_" + u +
             "_per_g2 = " + CNumber(c.parameters().wh_deg_h_g2 * f) + ";\n";
      out += "static const double " + p + "_w0_" + u + "[" + P + "_START_COUNT][2] = {";
      for (std::size_t i = 0; i < n; ++i)
        out += (i ? ", " : "") + Vector2(c.W0_deg_h(c.StartDrift(c.starts()[i])), f);
      out += "};\n";
      out += "static const double " + p + "_w0_turn_on_mean_" + u +
             "[2] = " + Vector2(c.W0_deg_h(c.MeanDrift()), f) + ";\n";
      const Eigen::Matrix2d scatter = c.TurnOnScatter_deg2_h2().value_or(Eigen::Matrix2d::Zero());
      out += "static const double " + p + "_w0_turn_on_scatter_" + u2 +
             "[2][2] = " + Matrix2(scatter, f * f) +
             "; /* sample covariance of the starts' w0 */\n\n";
    }
    out += "static const char* const " + p + "_start_names[" + P + "_START_COUNT] = {";
    for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + CString(c.starts()[i]);
    out += "};\n\n";
  }

  void Covariance() {
    const std::vector<std::string>& labels = c.covariance_labels();
    if (labels.empty()) return;
    const std::size_t m = labels.size();
    out += "/* The parameters' covariance (" +
           std::string(ParameterCovarianceSourceName(c.covariance_source())) +
           "), deg/h units: entry (i, j) in\n * units[i] x units[j]. "
           "rate_basis[i][axis] gives dw[axis]/dp_i as coefficients of\n"
           " * u = (Jx, Jy, nx, ny, nx nz, ny nz) for a gyro parameter; a drift parameter w0 of "
           "start\n * parameter_start[i] enters rate axis parameter_axis[i] alone. */\n";
    out += "static const char* const " + p + "_parameter_labels[" + P + "_PARAMETER_COUNT] = {";
    for (std::size_t i = 0; i < m; ++i) out += (i ? ", " : "") + CString(labels[i]);
    out += "};\nstatic const char* const " + p + "_parameter_units[" + P + "_PARAMETER_COUNT] = {";
    for (std::size_t i = 0; i < m; ++i)
      out += (i ? ", " : "") + CString(UnitOfParameter(labels[i].substr(0, labels[i].find('['))));
    out += "};\nstatic const double " + p + "_covariance[" + P + "_PARAMETER_COUNT][" + P +
           "_PARAMETER_COUNT] = {\n";
    for (std::size_t i = 0; i < m; ++i) {
      out += "    {";
      for (std::size_t k = 0; k < m; ++k)
        out += (k ? ", " : "") + CNumber(c.covariance()(static_cast<int>(i), static_cast<int>(k)));
      out += i + 1 < m ? "},\n" : "}};\n";
    }
    std::string basis, start, axis;
    for (std::size_t i = 0; i < m; ++i) {
      const std::string name = labels[i].substr(0, labels[i].find('['));
      std::array<std::array<double, 6>, 2> b{};
      int s = -1, a = 0;
      if (const ParameterInfo* info = FindGyroParameter(name)) {
        b = RateBasis(*info);
      } else {
        a = name == "w0y" ? 1 : 0;
        const std::string st =
            labels[i].substr(name.size() + 1, labels[i].size() - name.size() - 2);
        for (std::size_t k = 0; k < c.starts().size(); ++k)
          if (c.starts()[k] == st) s = static_cast<int>(k);
      }
      basis += std::string(i ? ",\n    " : "    ") + "{";
      for (std::size_t r = 0; r < 2; ++r) {
        basis += r ? ", {" : "{";
        for (std::size_t k = 0; k < 6; ++k) basis += (k ? ", " : "") + CNumber(b[r][k]);
        basis += "}";
      }
      basis += "}";
      start += (i ? ", " : "") + std::to_string(s);
      axis += (i ? ", " : "") + std::to_string(a);
    }
    out += "static const double " + p + "_rate_basis[" + P + "_PARAMETER_COUNT][2][6] = {\n" +
           basis + "};\n";
    out += "static const int " + p + "_parameter_start[" + P + "_PARAMETER_COUNT] = {" + start +
           "};\n";
    out += "static const int " + p + "_parameter_axis[" + P + "_PARAMETER_COUNT] = {" + axis +
           "};\n\n";
  }

  // A start's index and the specific force of a position.
  void Lookups() {
    out += "/* The index of start `name` in " + p + "_start_names, or " + P +
           "_TURN_ON_MEAN when the result has no such start\n * (a new turn-on). */\n"
           "static inline int " +
           p +
           "_start_index(const char* name) {\n"
           "  int i;\n"
           "  for (i = 0; i < " +
           P +
           "_START_COUNT; ++i) {\n"
           "    const char* a = " +
           p +
           "_start_names[i];\n"
           "    const char* b = name;\n"
           "    while (*a != '\\0' && *a == *b) {\n"
           "      ++a;\n"
           "      ++b;\n"
           "    }\n"
           "    if (*a == *b) return i;\n"
           "  }\n"
           "  return " +
           P +
           "_TURN_ON_MEAN;\n"
           "}\n\n";
    out +=
        "/* The specific force on the case at rest in a stand position, g: n = E(alpha, beta, "
        "gamma) A(theta, phi) (0, 0, 1),\n * A = R3(phi) R1(theta), E = R3(gamma) R2(beta) "
        "R1(alpha), passive rotations (docs/physics.md section 5). Angles in deg. */\n"
        "static inline void " +
        p +
        "_specific_force_g(double theta_deg, double phi_deg, "
        "double alpha_deg, double beta_deg,\n"
        "                                       double gamma_deg, double n_g[3]) {\n"
        "  const double d = " +
        p +
        "_deg_to_rad;\n"
        "  const double st = sin(theta_deg * d), ct = cos(theta_deg * d);\n"
        "  const double sp = sin(phi_deg * d), cp = cos(phi_deg * d);\n"
        "  double x = sp * st, y = cp * st, z = ct, c, s, t;\n"
        "  c = cos(alpha_deg * d); /* R1(alpha) */\n"
        "  s = sin(alpha_deg * d);\n"
        "  t = c * y + s * z;\n"
        "  z = -s * y + c * z;\n"
        "  y = t;\n"
        "  c = cos(beta_deg * d); /* R2(beta) */\n"
        "  s = sin(beta_deg * d);\n"
        "  t = c * x - s * z;\n"
        "  z = s * x + c * z;\n"
        "  x = t;\n"
        "  c = cos(gamma_deg * d); /* R3(gamma) */\n"
        "  s = sin(gamma_deg * d);\n"
        "  t = c * x + s * y;\n"
        "  y = -s * x + c * y;\n"
        "  x = t;\n"
        "  n_g[0] = x;\n"
        "  n_g[1] = y;\n"
        "  n_g[2] = z;\n"
        "}\n\n";
  }

  // The compensation at a specific force, in rad/s and at a position.
  void Compensation() {
    out +=
        "/* The compensated rate of case x and y, deg/h: w = K J + w0 + Wn n + wh nz n, with the "
        "w0 of start\n * `start` (an index of " +
        p + "_start_names) or of a new turn-on (" + P +
        "_TURN_ON_MEAN: the mean over the starts).\n * Another start index gives NAN. */\n"
        "static inline void " +
        p +
        "_compensate_deg_h(double Jx_mA, double Jy_mA, const "
        "double n_g[3], int start, double w_deg_h[2]) {\n"
        "  const double* w0;\n"
        "  double gx, gy;\n"
        "  if (start == " +
        P +
        "_TURN_ON_MEAN) {\n"
        "    w0 = " +
        p +
        "_w0_turn_on_mean_deg_h;\n"
        "  } else if (start >= 0 && start < " +
        P +
        "_START_COUNT) {\n"
        "    w0 = " +
        p +
        "_w0_deg_h[start];\n"
        "  } else {\n"
        "    w_deg_h[0] = w_deg_h[1] = NAN;\n"
        "    return;\n"
        "  }\n"
        "  gx = " +
        p + "_Wn_deg_h_per_g[0][0] * n_g[0] + " + p +
        "_Wn_deg_h_per_g[0][1] * "
        "n_g[1] + " +
        p +
        "_wh_deg_h_per_g2 * n_g[0] * n_g[2];\n"
        "  gy = " +
        p + "_Wn_deg_h_per_g[1][0] * n_g[0] + " + p +
        "_Wn_deg_h_per_g[1][1] * "
        "n_g[1] + " +
        p +
        "_wh_deg_h_per_g2 * n_g[1] * n_g[2];\n"
        "  w_deg_h[0] = w0[0] + gx + " +
        p + "_K_deg_h_per_mA[0][0] * Jx_mA + " + p +
        "_K_deg_h_per_mA[0][1] * Jy_mA;\n"
        "  w_deg_h[1] = w0[1] + gy + " +
        p + "_K_deg_h_per_mA[1][0] * Jx_mA + " + p +
        "_K_deg_h_per_mA[1][1] * Jy_mA;\n"
        "}\n\n";
    out +=
        "/* The same in rad/s. */\n"
        "static inline void " +
        p +
        "_compensate_rad_s(double Jx_mA, double Jy_mA, const "
        "double n_g[3], int start, double w_rad_s[2]) {\n"
        "  " +
        p +
        "_compensate_deg_h(Jx_mA, Jy_mA, n_g, start, w_rad_s);\n"
        "  w_rad_s[0] *= " +
        p +
        "_deg_h_to_rad_s;\n"
        "  w_rad_s[1] *= " +
        p +
        "_deg_h_to_rad_s;\n"
        "}\n\n";
    out +=
        "/* The same at a stand position (angles in deg: the set theta, phi and the passport's "
        "alpha, beta, gamma). */\n"
        "static inline void " +
        p +
        "_compensate_at_position_deg_h(double Jx_mA, double Jy_mA, "
        "double theta_deg, double phi_deg,\n"
        "                                                   double alpha_deg, double "
        "beta_deg, double gamma_deg, int start,\n"
        "                                                   double w_deg_h[2]) {\n"
        "  double n_g[3];\n"
        "  " +
        p +
        "_specific_force_g(theta_deg, phi_deg, alpha_deg, beta_deg, gamma_deg, "
        "n_g);\n"
        "  " +
        p +
        "_compensate_deg_h(Jx_mA, Jy_mA, n_g, start, w_deg_h);\n"
        "}\n\n";
  }

  // The rate's covariance, when the result has one.
  void RateCovariance() {
    if (c.covariance_labels().empty()) return;
    out +=
        "/* The covariance of the compensated rate from the calibration's, (deg/h)^2: G C G^T, "
        "G = dw/dp; a new\n * turn-on (" +
        P +
        "_TURN_ON_MEAN) adds the starts' scatter. The "
        "currents' own noise is not in it. */\n"
        "static inline void " +
        p +
        "_rate_covariance_deg2_h2(double Jx_mA, double Jy_mA, "
        "const double n_g[3], int start,\n"
        "                                              double cov_deg2_h2[2][2]) {\n"
        "  double G[2][" +
        P +
        "_PARAMETER_COUNT];\n"
        "  double u[6];\n"
        "  int i, j, a, b, k;\n"
        "  u[0] = Jx_mA;\n"
        "  u[1] = Jy_mA;\n"
        "  u[2] = n_g[0];\n"
        "  u[3] = n_g[1];\n"
        "  u[4] = n_g[0] * n_g[2];\n"
        "  u[5] = n_g[1] * n_g[2];\n"
        "  if (start != " +
        P + "_TURN_ON_MEAN && (start < 0 || start >= " + P +
        "_START_COUNT)) {\n"
        "    cov_deg2_h2[0][0] = cov_deg2_h2[0][1] = cov_deg2_h2[1][0] = cov_deg2_h2[1][1] = "
        "NAN;\n"
        "    return;\n"
        "  }\n"
        "  for (i = 0; i < " +
        P +
        "_PARAMETER_COUNT; ++i) {\n"
        "    for (a = 0; a < 2; ++a) {\n"
        "      G[a][i] = 0.0;\n"
        "      if (" +
        p +
        "_parameter_start[i] < 0) {\n"
        "        for (k = 0; k < 6; ++k) G[a][i] += " +
        p +
        "_rate_basis[i][a][k] * u[k];\n"
        "      } else if (a == " +
        p +
        "_parameter_axis[i]) {\n"
        "        G[a][i] = start == " +
        P + "_TURN_ON_MEAN ? 1.0 / " + P + "_START_COUNT : (" + p +
        "_parameter_start[i] == start ? 1.0 : 0.0);\n"
        "      }\n"
        "    }\n"
        "  }\n"
        "  for (a = 0; a < 2; ++a) {\n"
        "    for (b = 0; b < 2; ++b) {\n"
        "      double sum = 0.0;\n"
        "      for (i = 0; i < " +
        P +
        "_PARAMETER_COUNT; ++i)\n"
        "        for (j = 0; j < " +
        P + "_PARAMETER_COUNT; ++j) sum += G[a][i] * " + p +
        "_covariance[i][j] * G[b][j];\n"
        "      cov_deg2_h2[a][b] = sum;\n"
        "    }\n"
        "  }\n"
        "  cov_deg2_h2[0][1] = cov_deg2_h2[1][0] = 0.5 * (cov_deg2_h2[0][1] + "
        "cov_deg2_h2[1][0]);\n"
        "  if (start == " +
        P + "_TURN_ON_MEAN && " + P +
        "_HAS_TURN_ON_SCATTER) {\n"
        "    for (a = 0; a < 2; ++a)\n"
        "      for (b = 0; b < 2; ++b) cov_deg2_h2[a][b] += " +
        p +
        "_w0_turn_on_scatter_deg2_h2[a][b];\n"
        "  }\n"
        "}\n\n";
  }
};

}  // namespace

std::string CoefficientsCHeader(const Compensator& c, const CoefficientsValidity& v,
                                const std::string& prefix) {
  HeaderWriter w{c, prefix, Upper(prefix), ""};
  const std::string guard = w.P + "_COEFFICIENTS_H";
  w.out = "/* Compensation coefficients of a dynamically tuned gyroscope, written by " +
          std::string(kSoftwareVersion) +
          " coefficients\n"
          " * (docs/formats.md, \"Compensation coefficients\"). C99 and C++; needs <math.h> and "
          "<stddef.h> only.\n *\n"
          " * Model (seed eq. 2, docs/physics.md section 7a), rates of case x and y:\n"
          " *   w = K J + w0 + Wn n + wh nz n\n"
          " *   J (Jx, Jy) mA: torquer currents; n (nx, ny, nz) g: specific force on the case, in "
          "units of the local g;\n"
          " *   K deg/h/mA; Wn deg/h/g; wh deg/h/g^2; w0 deg/h, one per turn-on (start); the "
          "currents a rate gives:\n"
          " *   J = K^-1 (w - w0 - Wn n - wh nz n). Every name carries its unit; the rad/s arrays "
          "are the deg/h ones\n"
          " *   times " +
          w.p + "_deg_h_to_rad_s.\n *\n * Valid for:\n" + Validity(v) +
          " *\n * Use: double n[3], w[2]; " + w.p + "_specific_force_g(90, 0, 0, 0, 0, n);\n" +
          " *      " + w.p + "_compensate_deg_h(Jx_mA, Jy_mA, n, " + w.p +
          "_start_index(\"s2\"), w);\n"
          " */\n"
          "#ifndef " +
          guard + "\n#define " + guard +
          "\n\n#include <math.h>\n#include <stddef.h>\n\n"
          "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  w.Constants();
  w.Covariance();
  w.Lookups();
  w.Compensation();
  w.RateCovariance();
  w.out += "#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + guard + " */\n";
  return w.out;
}

}  // namespace dtg::app
