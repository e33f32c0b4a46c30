// Open-water propeller characteristics K_T(J), K_Q(J) behind one interface, and their inverses.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hullopt::selfprop {

/// Bad propeller data or an operating point outside what a model covers; what() says which.
struct PropellerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Open-water curves of one propeller: J = V_A/(n D), K_T = T/(ρ n² D⁴), K_Q = Q/(ρ n² D⁵).
class OpenWaterModel {
 public:
  virtual ~OpenWaterModel() = default;
  [[nodiscard]] virtual double kt(double j) const = 0;
  [[nodiscard]] virtual double kq(double j) const = 0;
  /// What the curves are (for reports): "B4-43 P/D 0.72" or "table kp505.csv, cubic fit".
  [[nodiscard]] virtual std::string describe() const = 0;
  /// The advance ratio of zero thrust: the end of the first quadrant the inverses work in.
  [[nodiscard]] double j_zero_thrust() const;
};

/// η_0 = J K_T / (2π K_Q).
[[nodiscard]] double open_water_efficiency(const OpenWaterModel& model, double j);

/// Thrust identity: the J in [0, J(K_T = 0)] with K_T(J) = kt. Throws PropellerError when kt is
/// above K_T(0) or not positive.
[[nodiscard]] double j_from_kt(const OpenWaterModel& model, double kt);

/// The J with K_T(J)/J² = c (c = T/(ρ V_A² D²) > 0): the operating point of a propeller that must
/// give thrust T at advance speed V_A. K_T/J² falls monotonically on (0, J(K_T = 0)].
[[nodiscard]] double j_from_kt_over_j2(const OpenWaterModel& model, double c);

/// Measured open-water points (J, K_T, K_Q) with a least-squares polynomial fit in J of each curve.
class TabulatedOpenWater final : public OpenWaterModel {
 public:
  struct Point {
    double j, kt, kq;
  };
  /// degree: of the fitted polynomials (needs more distinct J than degree). Throws PropellerError.
  TabulatedOpenWater(std::vector<Point> points, int degree, std::string source);

  [[nodiscard]] double kt(double j) const override;
  [[nodiscard]] double kq(double j) const override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] const std::vector<Point>& points() const { return points_; }
  [[nodiscard]] const std::vector<double>& kt_coefficients() const { return kt_coef_; }
  [[nodiscard]] const std::vector<double>& kq_coefficients() const { return kq_coef_; }
  /// Root-mean-square and largest absolute fit residuals over the points.
  [[nodiscard]] double kt_rms_residual() const { return kt_rms_; }
  [[nodiscard]] double kq_rms_residual() const { return kq_rms_; }
  [[nodiscard]] double kt_max_residual() const { return kt_max_; }
  [[nodiscard]] double kq_max_residual() const { return kq_max_; }

 private:
  std::vector<Point> points_;
  int degree_;
  std::string source_;
  std::vector<double> kt_coef_, kq_coef_;
  double kt_rms_ = 0, kq_rms_ = 0, kt_max_ = 0, kq_max_ = 0;
};

/// Reads a CSV with a header line naming the columns J, KT and either KQ or 10KQ (any order,
/// '#' comment lines allowed). Throws PropellerError naming the file and line.
[[nodiscard]] TabulatedOpenWater read_open_water_csv(const std::filesystem::path& file,
                                                     int degree = 4);

/// Wageningen B-series polynomials (Oosterveld & van Oossanen 1975), with the Reynolds-number
/// correction applied when the blade Reynolds number is above 2e6.
class BSeriesOpenWater final : public OpenWaterModel {
 public:
  /// Throws PropellerError outside 2 ≤ Z ≤ 7, 0.30 ≤ Ae/Ao ≤ 1.05, 0.5 ≤ P/D ≤ 1.4.
  /// reynolds: blade-section Reynolds number at 0.75 R (≤ 2e6: no correction).
  BSeriesOpenWater(int blades, double ae_a0, double p_d, double reynolds = 2e6);

  [[nodiscard]] double kt(double j) const override;
  [[nodiscard]] double kq(double j) const override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] int blades() const { return z_; }
  [[nodiscard]] double ae_a0() const { return ae_; }
  [[nodiscard]] double p_d() const { return pd_; }
  [[nodiscard]] double reynolds() const { return rn_; }

 private:
  int z_;
  double ae_, pd_, rn_;
};

/// Blade-section Reynolds number at 0.75 R: c_0.75 √(V_A² + (0.75 π n D)²)/ν with
/// c_0.75 = 2.073 (Ae/Ao) D / Z (the B-series blade outline).
[[nodiscard]] double bseries_blade_reynolds(int blades, double ae_a0, double diameter, double va,
                                            double n, double nu);

}  // namespace hullopt::selfprop
