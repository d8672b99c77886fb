// wheelset/profile/standard.hpp — standard wheel and rail profiles from their analytic
// definitions.
//
// Owns the published piecewise definitions (polynomials, straight lines, circular arcs) of
//  - the S1002 wheel (EN 13715, UIC 510-2),
//  - the 60E1 (UIC60) and 54E1 (UIC54) rail heads (EN 13674-1), un-inclined,
//  - the EN 15302 reference wheels A, B, H, I, wheel C (new in EN 15302:2021) and the reference
//    rail A (60E1 inclined 1:20),
// evaluated exactly (value, first and second derivative here; every derivative to the 4th, for
// any scalar, as a curve: exact_curve(), profile/analytic_curve.hpp) and sampled for the profile
// files. The sections themselves are profile/section.hpp.
// Where published sections do not meet in value (S1002 at s = -35 and -26 mm), the default S1002
// replaces a small window about the junction by a C4 blend of the two formulas (Section::blend,
// blend_value_jumps, S1002Wheel), so that splines of the samples see no step.
// The formulas are evaluated in millimetres, as published; the public API is in SI (metres).
//
// Conventions (as profile_io.hpp):
//  - wheel: s lateral from the taping line, positive toward the field side (flange at negative s);
//    F(s) positive toward larger radius, so r(s) = r0 + F(s);
//  - rail: y lateral, positive toward the field side (gauge side at negative y); z up.
// At a junction the section that starts there is used (sections are [begin, end), the last one is
// closed). Outside [lower(), upper()] height() and the derivatives return NaN.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/section.hpp"

namespace wheelset::standard {

// A profile made of contiguous analytic sections. The classes below are its standard instances.
class AnalyticProfile {
 public:
  AnalyticProfile(std::string name, std::vector<Section> sections)
      : name_(std::move(name)), sections_(std::move(sections)) {
    if (sections_.empty()) throw InputError(name_ + ": a profile needs at least one section");
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      if (!(sections_[i].end_mm > sections_[i].begin_mm))
        throw InputError(name_ + ": section " + std::to_string(i) + " is empty or reversed");
      if (i > 0 && sections_[i].begin_mm != sections_[i - 1].end_mm)
        throw InputError(name_ + ": section " + std::to_string(i) + " does not start where " +
                         std::to_string(i - 1) + " ends");
    }
  }

  std::string name() const { return name_; }
  double lower() const { return sections_.front().begin_mm / 1000.0; }  // [m]
  double upper() const { return sections_.back().end_mm / 1000.0; }     // [m]
  // The interior section boundaries [m], increasing (the domain ends are lower() and upper()).
  std::vector<double> junctions() const {
    std::vector<double> j;
    for (std::size_t i = 1; i < sections_.size(); ++i) j.push_back(sections_[i].begin_mm / 1000.0);
    return j;
  }
  const std::vector<Section>& sections() const { return sections_; }
  // The profile as a curve evaluated exactly from its sections (no sampling; derivatives to the
  // 4th order), defined on [lower_m, upper_m] within the profile's domain. The default is the whole
  // domain; a wheel's back face ends in a vertical tangent (S1002 at s = -70 mm), where a narrower
  // domain keeps the slopes finite.
  ProfileCurve exact_curve() const { return exact_curve(lower(), upper()); }
  ProfileCurve exact_curve(double lower_m, double upper_m) const {
    if (!(lower_m >= lower() - 1e-12 && upper_m <= upper() + 1e-12 && upper_m > lower_m))
      throw InputError(name_ + ": the exact curve's domain [" + std::to_string(lower_m * 1e3) +
                       ", " + std::to_string(upper_m * 1e3) +
                       "] mm is empty or leaves the profile");
    return ProfileCurve(AnalyticCurve(sections_), lower_m, upper_m, name_ + " (exact)");
  }
  // The junctions [m] where the curve is C1 and its curvature jumps: F'' of the two sections
  // differs by more than 1e-6 of the larger (and 1e-9 1/mm), the slopes by at most 1e-5.
  // sample(step, true) lists them as the points' breaks, where the spline of the points is
  // split (QuinticSpline): one C4 spline across such a junction rings. Tangent arc/line and
  // arc/arc junctions are breaks; C4 blends are not, and neither are kinks (a slope jump, as
  // the EN 15302 wheels have at s = -29.9, 30 and 60 mm): the spline rounds a kink over a
  // sample spacing, as the EN 15302 reference computations do (their Δr jump at y = 6.55 mm
  // of wheel I on rail A is the contact crossing the rounded kink at s = -29.92 mm; with a
  // sharp kink the contact would rest on the corner and not jump).
  std::vector<double> curvature_breaks() const {
    std::vector<double> out = curvature_breaks_mm();
    for (double& b : out) b /= 1000.0;
    return out;
  }

  // Profile height [m] at the lateral position [m]; NaN outside the domain.
  double height(double lateral_m) const {
    const double x = lateral_m * 1000.0;
    const Section* s = find(x);
    return s ? s->height_mm(clamp(x)) / 1000.0 : nan();
  }
  // Exact first derivative (dimensionless); ±infinity at a vertical tangent (wheel back faces).
  double slope(double lateral_m) const {
    const double x = lateral_m * 1000.0;
    const Section* s = find(x);
    return s ? s->slope(clamp(x)) : nan();
  }
  // Exact second derivative [1/m].
  double second_derivative(double lateral_m) const {
    const double x = lateral_m * 1000.0;
    const Section* s = find(x);
    return s ? s->second_derivative_mm(clamp(x)) * 1000.0 : nan();
  }

  // Points at most max_step_m apart measured along the curve (arc length, so steep parts get
  // denser points in the lateral coordinate), including the domain ends and every junction;
  // lateral strictly increasing. Arcs are divided in equal angles, straight lines in equal
  // lengths, polynomials and blends in equal arc lengths (Gauss-Legendre quadrature and Newton
  // inversion).
  // with_breaks: the points' breaks are the curvature_breaks(), where a spline of the points is
  // split (the bundled S1002, 60E1, 54E1 and 60E2 files carry them; off by default).
  ProfilePoints sample(double max_step_m = 1e-4, bool with_breaks = false) const {
    if (!(max_step_m > 0.0) || !std::isfinite(max_step_m))
      throw InputError(name_ + ": sample step must be a positive length in metres");
    const double h = max_step_m * 1000.0 * (1.0 - 1e-9);  // [mm], margin against rounding
    std::vector<double> x{sections_.front().begin_mm};
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      const Section& s = sections_[i];
      // the junction point takes the next section's value: shorten the step by the value jump
      const double jump =
          i + 1 < sections_.size()
              ? std::abs(sections_[i + 1].height_mm(s.end_mm) - s.height_mm(s.end_mm))
              : 0.0;
      for (double xi : interior_points(s, std::max(h - jump, 0.5 * h)))
        if (xi > x.back() && xi < s.end_mm) x.push_back(xi);
      x.push_back(s.end_mm);
    }
    ProfilePoints p;
    p.source = name_;
    p.lateral.reserve(x.size());
    p.vertical.reserve(x.size());
    for (double xi : x) {
      p.lateral.push_back(xi / 1000.0);
      p.vertical.push_back(height(p.lateral.back()));
    }
    if (with_breaks)  // each junction is one of the points: x holds its begin_mm exactly
      for (const double b : curvature_breaks_mm()) p.breaks.push_back(b / 1000.0);
    return p;
  }

 private:
  // curvature_breaks() in mm (exactly the sections' begin_mm).
  std::vector<double> curvature_breaks_mm() const {
    std::vector<double> out;
    for (std::size_t i = 1; i < sections_.size(); ++i) {
      const double j = sections_[i].begin_mm;
      const double left = sections_[i - 1].second_derivative_mm(j),
                   right = sections_[i].second_derivative_mm(j);
      const double slope_jump = std::abs(sections_[i].slope(j) - sections_[i - 1].slope(j));
      if (std::abs(right - left) > 1e-6 * std::max(std::abs(left), std::abs(right)) + 1e-9 &&
          slope_jump <= 1e-5)
        out.push_back(j);
    }
    return out;
  }
  static double nan() { return std::numeric_limits<double>::quiet_NaN(); }
  // [mm]: absorbs the m <-> mm rounding at the domain ends and at the junctions (a point this
  // close below a junction belongs to the section that starts there)
  static constexpr double kTolerance = 1e-9;

  double clamp(double x) const {
    return std::clamp(x, sections_.front().begin_mm, sections_.back().end_mm);
  }
  const Section* find(double x) const {
    if (!(x >= sections_.front().begin_mm - kTolerance &&
          x <= sections_.back().end_mm + kTolerance))
      return nullptr;
    // first section whose end is beyond x: sections are [begin, end), the last one closed
    for (std::size_t i = 0; i + 1 < sections_.size(); ++i)
      if (x < sections_[i].end_mm - kTolerance) return &sections_[i];
    return &sections_.back();
  }

  // Arc length of a polynomial section on [a, b] (5-point Gauss-Legendre).
  static double arc_length(const Section& s, double a, double b) {
    static constexpr double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
    static constexpr double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                         0.4786286704993665, 0.2369268850561891};
    const double m = 0.5 * (a + b), r = 0.5 * (b - a);
    double sum = 0.0;
    for (int k = 0; k < 5; ++k) {
      const double d = s.slope(m + r * node[k]);
      sum += weight[k] * std::sqrt(1.0 + d * d);
    }
    return sum * r;
  }

  // Points strictly inside section s, consecutive arc length <= h [mm].
  static std::vector<double> interior_points(const Section& s, double h) {
    const double a = s.begin_mm, b = s.end_mm;
    std::vector<double> out;
    if (s.kind == Section::Kind::kArc) {
      const auto angle = [&](double x) {
        return std::atan2(s.height_mm(x) - s.centre_vertical_mm, x - s.centre_lateral_mm);
      };
      const double ta = angle(a), tb = angle(b);
      const auto n = static_cast<long>(std::ceil(s.radius_mm * std::abs(tb - ta) / h));
      for (long k = 1; k < n; ++k)
        out.push_back(s.centre_lateral_mm +
                      s.radius_mm * std::cos(ta + (tb - ta) * static_cast<double>(k) / n));
      return out;
    }
    if (s.kind == Section::Kind::kPolynomial && s.coefficients.size() <= 2) {  // straight line
      const double c1 = s.coefficients.size() == 2 ? s.coefficients[1] : 0.0;
      const auto n = static_cast<long>(std::ceil((b - a) * std::sqrt(1.0 + c1 * c1) / h));
      for (long k = 1; k < n; ++k) out.push_back(a + (b - a) * static_cast<double>(k) / n);
      return out;
    }
    // polynomial or blend: cumulative arc length over panels of width <= h/4, Newton inversion
    const auto panels = std::max(1L, static_cast<long>(std::ceil((b - a) / (0.25 * h))));
    const double w = (b - a) / static_cast<double>(panels);
    std::vector<double> cumulative(static_cast<std::size_t>(panels) + 1, 0.0);
    for (long j = 0; j < panels; ++j)
      cumulative[j + 1] = cumulative[j] + arc_length(s, a + j * w, a + (j + 1) * w);
    const double length = cumulative.back();
    const auto n = static_cast<long>(std::ceil(length / h));
    std::size_t j = 0;
    for (long k = 1; k < n; ++k) {
      const double target = length * static_cast<double>(k) / n;
      while (j + 1 < static_cast<std::size_t>(panels) && cumulative[j + 1] <= target) ++j;
      const double x0 = a + static_cast<double>(j) * w, rest = target - cumulative[j];
      double x = x0 + rest / std::sqrt(1.0 + s.slope(x0) * s.slope(x0));
      for (int it = 0; it < 30; ++it) {
        const double d = s.slope(x);
        const double dx = (arc_length(s, x0, x) - rest) / std::sqrt(1.0 + d * d);
        x = std::clamp(x - dx, x0, x0 + w);
        if (std::abs(dx) < 1e-13) break;
      }
      out.push_back(x);
    }
    return out;
  }

  std::string name_;
  std::vector<Section> sections_;
};

// A blend that replaced a value jump between two adjacent published sections (blend_value_jumps).
struct JunctionBlend {
  double at_mm = 0.0;          // the junction j
  double half_width_mm = 0.0;  // w: the blend window is [j - w, j + w]
  double jump_mm = 0.0;        // published value jump z_right(j) - z_left(j)
  double max_change_mm = 0.0;  // largest |blended - published| over the window (1 um grid)
};

// The sections with every junction j where the adjacent sections differ in value by more than
// threshold_mm replaced, over [j - w, j + w] (w = half_width_mm), by Section::blend of the two
// (each evaluated across the whole window); the neighbours are shortened to end at j - w and start
// at j + w. Junctions that meet (|jump| <= threshold_mm) are kept as they are. Throws InputError
// if a window does not lie strictly inside its two neighbouring sections or two windows would
// touch. The blends made are appended to *report when given. Inside the window the blended value
// differs from the published one by b (z_right - z_left) left of j and (1 - b) (z_left - z_right)
// right of j: at most the largest |z_right - z_left| over the window, about |jump| / 2 when the
// two formulas run parallel.
inline std::vector<Section> blend_value_jumps(const std::vector<Section>& sections,
                                              double half_width_mm, double threshold_mm,
                                              std::vector<JunctionBlend>* report = nullptr) {
  if (!(half_width_mm > 0.0) || !std::isfinite(half_width_mm))
    throw InputError("blend half width must be a positive length in mm");
  const std::size_t n = sections.size();
  std::vector<bool> blend_at(n, false);  // blend_at[i]: blend the junction between i - 1 and i
  for (std::size_t i = 1; i < n; ++i) {
    const double j = sections[i].begin_mm;
    blend_at[i] = std::abs(sections[i].height_mm(j) - sections[i - 1].height_mm(j)) > threshold_mm;
  }
  std::vector<Section> out;
  for (std::size_t i = 0; i < n; ++i) {
    Section trimmed = sections[i];
    if (blend_at[i]) {
      const Section &left = sections[i - 1], &right = sections[i];
      const double j = right.begin_mm, a = j - half_width_mm, b = j + half_width_mm;
      out.push_back(Section::blend(left, right, a, b));
      trimmed.begin_mm = b;
      if (report) {
        JunctionBlend r;
        r.at_mm = j;
        r.half_width_mm = half_width_mm;
        r.jump_mm = right.height_mm(j) - left.height_mm(j);
        const int steps = static_cast<int>(std::ceil((b - a) / 1e-3));
        for (int k = 0; k <= steps; ++k) {
          const double x = a + (b - a) * static_cast<double>(k) / steps;
          const double blended = out.back().height_mm(x);
          // both one-sided published values at j itself (the left limit and the value there)
          if (x <= j)
            r.max_change_mm = std::max(r.max_change_mm, std::abs(blended - left.height_mm(x)));
          if (x >= j)
            r.max_change_mm = std::max(r.max_change_mm, std::abs(blended - right.height_mm(x)));
        }
        report->push_back(r);
      }
    }
    if (i + 1 < n && blend_at[i + 1]) trimmed.end_mm = sections[i].end_mm - half_width_mm;
    if (!(trimmed.end_mm > trimmed.begin_mm))
      throw InputError("blend windows of half width " + std::to_string(half_width_mm) +
                       " mm do not fit inside the section [" +
                       std::to_string(sections[i].begin_mm) + ", " +
                       std::to_string(sections[i].end_mm) + "] mm");
    out.push_back(std::move(trimmed));
  }
  return out;
}

// S1002 wheel (EN 13715, UIC 510-2): flange height 28 mm, flange thickness 32.5 mm, sections A-H
// with the published coefficients, -70 <= s <= +60 mm (wheel back face at s = -70, where the R20.5
// arc has a vertical tangent: slope() is +infinity there). The coefficients are kept exactly as
// published; they leave value jumps F_right(j) - F_left(j) of -1.18e-4 mm at s = -35 (R13 arc D /
// flange-root polynomial C) and +3.65e-5 mm at s = -26 (flange root C / tread polynomial B), and
// below 1e-6 mm at the other junctions. Slopes are continuous to 8e-6 (at -35) or better.
//
// Variant::kPublished is exactly the published sections A-H, value jumps included.
// Variant::kBlended (the default, and what wheelset-profiles writes to profiles/S1002.csv) removes
// the two jumps: over the windows [-37, -33] and [-28, -24] mm (j -+ w, w = 2 mm) the profile is
// the C4 blend (1 - b(t)) F_left(s) + b(t) F_right(s), t = (s - j + w) / (2w), of the two
// neighbouring published formulas, each extended across the whole window (Section::blend, b the
// degree-9 smoothstep); outside the windows it is the published profile, unchanged.
// Why: a value step, however small, is not even C0, and the C4 quintic interpolating spline of the
// samples (ProfileCurve::from_points) rings at it: the published 1.18e-4 mm step at -35 becomes a
// spurious second-derivative spike of 21 % of the flange-root F'' there (41 1/m of 192 1/m), the
// 3.65e-5 mm step at -26 one of 34 % (7 1/m of 21 1/m). Through the blended profile the same spline
// follows the analytic F'' to 4e-7 (relative) within +-1.5 mm of both junctions.
// How much it changes: |blended - published| <= 5.92e-5 mm in [-37, -33] and <= 1.83e-5 mm in
// [-28, -24] (half the jump, reached at j; blends() reports the measured values), and F'' by at
// most 1.6e-4 1/mm (0.07 % of the local F'') and 5.4e-5 1/mm (0.29 %) respectively.
// Why w = 2 mm: the curvature the blend adds has two sources, the jump spread over the window
// (|jump| max|b''| / (2w)^2, falls as 1/w^2) and the divergence of the two extended formulas,
// which grows quickly with the distance from j (|F_right - F_left| is 1.2e-2 mm at -37 and 3.5e-3
// mm at -24, against the 1e-4 mm jump). The largest change of F'' is smallest for w = 1.5 ... 2 mm
// (w = 0.5: 0.6 % and 1.7 %; w = 3: 0.16 % and 1.1 %, and |blended - published| then exceeds the
// jump); w = 2 mm keeps the change below the jump, gives the spline 40 samples (0.1 mm) across
// each window, fits inside the neighbours (E/D junction at -38.43, R13 radicand >= 123 mm^2 on the
// window, 5 mm of C between the windows untouched) and leaves [-33, -28] exactly as published.
class S1002Wheel : public AnalyticProfile {
 public:
  enum class Variant { kBlended, kPublished };

  static constexpr double kBlendHalfWidthMm = 2.0;  // w
  static constexpr double kJumpThresholdMm = 1e-6;  // junctions that jump more are blended

  explicit S1002Wheel(Variant variant = Variant::kBlended)
      : AnalyticProfile(
            variant == Variant::kBlended ? "S1002 wheel (EN 13715 / UIC 510-2), value jumps blended"
                                         : "S1002 wheel (EN 13715 / UIC 510-2), published sections",
            variant == Variant::kBlended
                ? blend_value_jumps(published_sections(), kBlendHalfWidthMm, kJumpThresholdMm)
                : published_sections()),
        variant_(variant) {
    if (variant == Variant::kBlended)
      blend_value_jumps(published_sections(), kBlendHalfWidthMm, kJumpThresholdMm, &blends_);
  }

  Variant variant() const { return variant_; }
  // The blends that replaced the published value jumps (empty for Variant::kPublished).
  const std::vector<JunctionBlend>& blends() const { return blends_; }

  // Sections A-H exactly as published (from the wheel back face to the outer bevel).
  static std::vector<Section> published_sections() {
    // section A: outer bevel 1:15, F = AA - BA s
    const double AA = 1.364323640, BA = 0.066666667;
    // section B: tread, F = AB - BB s + CB s^2 - DB s^3 + ... - HB s^7 + IB s^8 (signs alternate)
    const double AB = 0.0, BB = 3.358537058e-02, CB = 1.565681624e-03, DB = 2.810427944e-05,
                 EB = 5.844240864e-08, FB = 1.562379023e-08, GB = 5.309217349e-15,
                 HB = 5.957839843e-12, IB = 2.646656573e-13;
    // section C: flange root, F = -AC - BC s - CC s^2 - DC s^3 - EC s^4 - FC s^5 - GC s^6 - HC s^7
    const double AC = 4.320221063e+03, BC = 1.038384026e+03, CC = 1.065501873e+02, DC = 6.051367875,
                 EC = 2.054332446e-01, FC = 4.169739389e-03, GC = 4.687195829e-05,
                 HC = 2.252755540e-07;
    const double AD = 16.446, BD = 13, CD = 26.210665;          // D: AD - sqrt(BD^2-(s+CD)^2)
    const double AE = 93.576667419, BE = 2.747477419;           // E: -AE - BE s
    const double AF = 8.834924130, BF = 20, CF = 58.558326413;  // F: AF + sqrt(BF^2-(s+CF)^2)
    const double AG = 16, BG = 12, CG = 55;                     // G: AG + sqrt(...)
    const double AH = 9.519259302, BH = 20.5, CH = 49.5;        // H: AH + sqrt(...)
    return {
        Section::arc(-70.0, -62.764705882, -CH, AH, BH, +1),            // H flange back R20.5
        Section::arc(-62.764705882, -49.662510381, -CG, AG, BG, +1),    // G flange tip R12
        Section::arc(-49.662510381, -39.764473993, -CF, AF, BF, +1),    // F R20
        Section::polynomial(-39.764473993, -38.426669071, {-AE, -BE}),  // E flank 70 deg
        Section::arc(-38.426669071, -35.0, -CD, AD, BD, -1),            // D R13
        Section::polynomial(-35.0, -26.0, {-AC, -BC, -CC, -DC, -EC, -FC, -GC, -HC}),     // C
        Section::polynomial(-26.0, 32.15796, {AB, -BB, CB, -DB, EB, -FB, GB, -HB, IB}),  // B
        Section::polynomial(32.15796, 60.0, {AA, -BA}),  // A bevel 1:15
    };
  }

 private:
  Variant variant_;
  std::vector<JunctionBlend> blends_;
};

namespace detail {

// Un-inclined rail head, symmetric about y = 0, top at the origin: crown R300 (centre (0, -300)),
// R80, R13 (gauge/field corner), flank inclined 1:20 to the vertical down to z = -20 mm.
// Construction (mm): the crown/R80 junction y1 and the R80/R13 junction y2 are taken as given and
// every centre follows from tangency, so value and slope are continuous by construction:
//   P1 = (y1, -300 + sqrt(300^2 - y1^2)) on R300; the R80 centre C2 = P1 - 80 n1, n1 = P1 - C1 /
//   300 (internal tangency, |C1 C2| = 220); P2 = (y2, C2z + sqrt(80^2 - (y2 - C2y)^2)) on R80; C3 =
//   P2 - 13 n2, n2 = (P2 - C2) / 80
//   (|C2 C3| = 67);
//   the flank is tangent to R13 where the outward normal is at atan(1/20) above the horizontal:
//   T = C3 + 13 (cos phi, sin phi), tan phi = 1/20; the flank then has dz/dy = -20 (y > 0).
inline std::vector<Section> un_inclined_rail_head(double y1, double y2) {
  const double R1 = 300.0, R2 = 80.0, R3 = 13.0, flank_bottom = -20.0;
  const double p1z = -R1 + std::sqrt(R1 * R1 - y1 * y1);
  const double n1y = y1 / R1, n1z = (p1z + R1) / R1;
  const double c2y = y1 - R2 * n1y, c2z = p1z - R2 * n1z;
  const double p2z = c2z + std::sqrt(R2 * R2 - (y2 - c2y) * (y2 - c2y));
  const double n2y = (y2 - c2y) / R2, n2z = (p2z - c2z) / R2;
  const double c3y = y2 - R3 * n2y, c3z = p2z - R3 * n2z;
  const double phi = std::atan(1.0 / 20.0);
  const double ty = c3y + R3 * std::cos(phi), tz = c3z + R3 * std::sin(phi);
  const double y_end = ty + (tz - flank_bottom) / 20.0;
  return {
      Section::polynomial(-y_end, -ty, {tz + 20.0 * ty, 20.0}),  // gauge-side flank 1:20
      Section::arc(-ty, -y2, -c3y, c3z, R3, +1),
      Section::arc(-y2, -y1, -c2y, c2z, R2, +1),
      Section::arc(-y1, y1, 0.0, -R1, R1, +1),  // crown
      Section::arc(y1, y2, c2y, c2z, R2, +1),
      Section::arc(y2, ty, c3y, c3z, R3, +1),
      Section::polynomial(ty, y_end, {tz + 20.0 * ty, -20.0}),  // field-side flank 1:20
  };
}

}  // namespace detail

// 60E1 (UIC60) rail head, EN 13674-1, un-inclined; y lateral (positive toward the field side),
// z up, origin on the axis at the top of the head; from y = -36.29 to +36.29 mm (the 1:20 flanks
// down to z = -20 mm), head width 72.0 mm at the R13/flank tangency.
// Layout::kJunction10_5: the R300/R80 junction at ±10.5, R80/R13 at ±25.98797 (the layout of EN
// 15302 rail A, the Manchester benchmark and GENSYS); Layout::kJunction10_228: ±10.228 / ±26.0265
// (a transcription of EN 13674-1:2017). See detail::un_inclined_rail_head for the construction;
// it reproduces the published centres and tangency points to 2e-5 mm.
class Rail60E1 : public AnalyticProfile {
 public:
  enum class Layout { kJunction10_5, kJunction10_228 };

  explicit Rail60E1(Layout layout = Layout::kJunction10_5)
      : AnalyticProfile(layout == Layout::kJunction10_5
                            ? "60E1 (UIC60) rail, EN 13674-1, R300/R80 junction at +-10.5 mm"
                            : "60E1 (UIC60) rail, EN 13674-1:2017, R300/R80 junction at "
                              "+-10.228 mm",
                        layout == Layout::kJunction10_5
                            ? detail::un_inclined_rail_head(10.5, 25.98797)
                            : detail::un_inclined_rail_head(10.228, 26.0265)),
        layout_(layout) {}

  Layout layout() const { return layout_; }

 private:
  Layout layout_;
};

// 54E1 (UIC54) rail head, EN 13674-1, un-inclined, conventions as Rail60E1: R300 to ±10.012,
// R80 to ±24.8635, R13, flank 1:20 (to z = -20 mm); centres from tangency as for 60E1. The
// resulting head width at the R13/flank tangency is 70.0001 mm (published: 70.0).
class Rail54E1 : public AnalyticProfile {
 public:
  Rail54E1()
      : AnalyticProfile("54E1 (UIC54) rail, EN 13674-1",
                        detail::un_inclined_rail_head(10.012, 24.8635)) {}
};

// EN 15302 reference wheels A, B, H, I (s, F as for S1002), -70 <= s <= +65 mm, with the
// constants as published (4 to 6 digits, so the sections meet to about 1e-3 mm, not exactly).
// Wheels B and H use the flange of B (9.5193 / 16.0 / 8.8349 / -93.5767 - 2.7475 s). For wheel I
// only the arc constants of the flange are published (9.51929 / 16.00054 / 8.83545) and the end
// of its flange line (-39.0486): its flange line is taken with the slope -2.7475 of A and B,
// tangent to its R20 arc (which fixes the R20 / flange line boundary, -39.76440).
// Wheel C (EN 15302:2021 Annex I.4, as transcribed in rohrbecka/EN15302,
// Sources/EN15302/Profiles/WheelC.swift) has a flange of its own: 30 mm high (top of its R10 tip
// at s = -59.5), flank 1:2.47508685; tread R100 / R330 meeting the nominal circle at s = 0, flat
// from s = 19 to 29, then 1:10 to 59 and 1:1 to 65. Ten sections, constants as published (5 to 8
// digits; the sections meet to 7e-5 mm, the tangent ones in slope to 7e-4). Kinks as published:
// the tip arcs R10 and R18 meet at s = -59.5 in value but not in slope (0 against -0.0553), and the
// flat meets 1:10 at s = 29 and 1:10 meets 1:1 at s = 59. The transcription's last zone (59 ... 65)
// is, by its author's note, corrected from the standard; it agrees with the standard's Table I.3
// (1 mm grid, 5 decimals) as the whole profile does, to 3.2e-5 mm
// (tests/validation/test_generated_profiles.cpp).
class En15302Wheel : public AnalyticProfile {
 public:
  enum class Variant { kA, kB, kH, kI, kC };

  explicit En15302Wheel(Variant variant)
      : AnalyticProfile(std::string("EN 15302 reference wheel ") + letter(variant), make(variant)),
        variant_(variant) {}

  Variant variant() const { return variant_; }
  static char letter(Variant v) {
    switch (v) {
      case Variant::kA:
        return 'A';
      case Variant::kB:
        return 'B';
      case Variant::kH:
        return 'H';
      case Variant::kI:
        return 'I';
      case Variant::kC:
        return 'C';
    }
    return '?';
  }

 private:
  // Flange back R20.5, tip R12, R20, and the flange line F = line0 + line1 s.
  static std::vector<Section> flange(double a_back, double a_tip, double a_r20, double b_r20,
                                     double line0, double line1, double b_line) {
    return {Section::arc(-70.0, -62.7647, -49.5, a_back, 20.5, +1),
            Section::arc(-62.7647, -49.6625, -55.0, a_tip, 12.0, +1),
            Section::arc(-49.6625, b_r20, -58.5583, a_r20, 20.0, +1),
            Section::polynomial(b_r20, b_line, {line0, line1})};
  }
  static std::vector<Section> join(std::vector<Section> a, const std::vector<Section>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  static std::vector<Section> make(Variant v) {
    using S = Section;
    switch (v) {
      case Variant::kA:
        return join(flange(9.51926, 16.00065, 8.83556, -39.7645, -93.57685, -2.7475, -38.7372),
                    {S::arc(-38.7372, -29.4591, -25.5816, 17.64215, 14.0, -1),
                     S::arc(-29.4591, -10.8749, -2.6594, 97.16493, 96.76055, -1),
                     S::arc(-10.8749, 18.4173, 18.4173, 344.50806, 345.0, -1),
                     S::polynomial(18.4173, 30.0, {-0.49194}),
                     S::polynomial(30.0, 60.0, {1.50804, -0.066666}),
                     S::polynomial(60.0, 65.0, {57.50808, -1.0})});
      case Variant::kB:
        return join(
            flange(9.5193, 16.0, 8.8349, -39.7640, -93.5767, -2.7475, -38.7879),
            {S::arc(-38.7879, -29.3505, -25.6322, 17.7814, 14.0, -1),
             S::arc(-29.3505, -0.4787, 2.5204, 119.9745, 120.0, -1),
             S::polynomial(-0.4787, 30.0, {0.0, -0.025}), S::polynomial(30.0, 60.0, {0.75, -0.05}),
             S::polynomial(60.0, 65.0, {57.75, -1.0})});
      case Variant::kH:
        return join(flange(9.5193, 16.0, 8.8349, -39.7640, -93.5767, -2.7475, -38.7220),
                    {S::arc(-38.7220, -28.3119, -25.5663, 17.6003, 14.0, -1),
                     S::polynomial(-28.3119, -10.2297, {-1.7902, -0.2}),
                     S::polynomial(-10.2297, 30.0, {0.0, -0.025}),
                     S::polynomial(30.0, 60.0, {1.251, -0.0667}),
                     S::polynomial(60.0, 65.0, {57.249, -1.0})});
      case Variant::kI: {
        // flange line of slope -2.7475 tangent to the R20 arc (centre (-58.5583, 8.83545))
        const double m = 2.7475, alpha = std::atan(m);
        const double st = -58.5583 + 20.0 * std::sin(alpha), ft = 8.83545 + 20.0 * std::cos(alpha);
        const double root = std::sqrt(14375.0);
        return join(
            flange(9.51929, 16.00054, 8.83545, st, ft + m * st, -m, -39.0486),
            {S::arc(-39.0486, -29.9231, -25.8929, 18.49733, 14.0, -1),
             S::arc(-29.9231, 5.0, 5.0, root, 120.0, -1), S::polynomial(5.0, 30.0, {root - 120.0}),
             S::polynomial(30.0, 60.0, {1.89679, -0.0667}),
             S::polynomial(60.0, 65.0, {57.89479, -1.0})});
      }
      case Variant::kC:
        // EN 15302:2021 Annex I.4 (published as F = a + b (s - s0) for the lines): flange back
        // line, tip R10 and R18, flank, flange root R13, tread R100 and R330, flat, 1:10, 1:1.
        return {S::polynomial(-70.0, -69.4027, {21.39173 + 7.11537 * 69.40268, 7.11537}),
                S::arc(-69.4027, -59.5, -59.5, 20.00006, 10.0, +1),
                S::arc(-59.5, -43.8048, -60.4941, 12.02753, 18.0, +1),
                S::polynomial(-43.8048, -41.0534, {11.96051 - 2.47508685 * 41.05339, -2.47508685}),
                S::arc(-41.0534, -32.3621, -29.0, 16.830365, 13.0, -1),
                S::arc(-32.3621, -17.5870, -6.5, 100.870534, 100.0, -1),
                S::arc(-17.5870, 19.0, 19.0, 329.45258, 330.0, -1),
                S::polynomial(19.0, 29.0, {-0.54742374}),
                S::polynomial(29.0, 59.0, {-0.54742374 + 2.9, -0.1}),
                S::polynomial(59.0, 65.0, {-3.54742374 + 59.0, -1.0})};
    }
    return {};
  }

  Variant variant_;
};

// EN 15302 reference rail A: 60E1 inclined 1:20 (pre-inclined: do not incline it again), in the
// standard's own coordinates with z turned up (the standard gives z down); the gauge side is
// already at negative y. The origin is the standard's (a point of the crown, y = 0, z = 0; the
// highest point is at y = 14.298, z = +0.492 mm); placed at ±750 mm it gives the standard's gauge
// of 1435.16 mm. Five arcs R13, R80, R300, R80, R13 from y = -32.6340 to +39.2705 mm.
class En15302RailA : public AnalyticProfile {
 public:
  En15302RailA() : AnalyticProfile("EN 15302 reference rail A (60E1 inclined 1:20)", make()) {}

 private:
  static std::vector<Section> make() {
    // published (z down): zc - sqrt(R^2 - (y - yc)^2); z up: -zc + sqrt(...)
    return {Section::arc(-32.6340, -23.2401, -19.63949, -15.899044, 13.0, +1),
            Section::arc(-23.2401, -7.87490, -1.0825, -80.277908, 80.0, +1),
            Section::arc(-7.87490, 13.09890, 17.5966, -299.483490, 300.0, +1),
            Section::arc(13.09890, 28.67090, 14.29829, -79.508225, 80.0, +1),
            Section::arc(28.67090, 39.27050, 26.33535, -13.598369, 13.0, +1)};
  }
};

}  // namespace wheelset::standard
