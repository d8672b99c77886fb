// The uncertainty of the headline numbers of a measured pair (--uncertainty N): replicas of the
// measurement.
//
// Method: a parametric bootstrap of the measurement. The nominal run estimates the noise σ of
// each profile from its own points (profile/noise.hpp) and smooths it
// (profile/smoothing_criterion.hpp). Replica k takes the smoothed profile at the measured
// abscissae, the best estimate of the true profile, adds independent N(0, σ²) noise to each point
// (the instrument simulator, profile/instrument.hpp; seeds fixed per replica, so the result does
// not depend on the threads) and puts it through the same estimator as the nominal run: the
// noise estimate and the discrepancy-principle smoothing again (or the --smoothing given), the
// placement, the centred contact, the EN 15302 Δr and conicity, the orbits and the
// contact-function jumps. Each number is reported by its 5 %, 50 % and 95 % quantiles over the
// replicas that gave a value, with Hyndman and Fan's definition 6 (plotting position k/(n + 1)):
// its 5–95 % interval covers 90 % of the distribution on average, where numpy's default
// (definition 7) covers about 79 % with 16 replicas. With 16 replicas the 5 % and 95 % quantiles
// are the smallest and largest value.
//
// Calibration (scripts/calibrate-uncertainty, 50 seeds of S1002/UIC60 measured with σ = 5 µm at
// 0.2 mm): the interval of the EN 15302 conicity at 3 mm holds the clean profiles' value in 44 of
// 50 seeds (88 %); with definition 7 in 39 of 50. What the replicas cannot see is the bias of
// the smoothing itself (their base is already smooth): on the clean pair the 3 mm conicity rises
// by 0.0025 at a 2 mm filter wavelength and by 0.004 at 3 mm, mostly from the rail's curvature
// jumps, about half the seed-to-seed spread at σ = 5 µm.
//
// Left out of the replicas, because their numbers do not need it: the Taylor coefficients,
// the smoothing check, --poses, the orbits' trajectories; the contact-function table is
// computed to 6 mm only (the jumps reported) at twice the nominal step, and the orbits at a
// relative tolerance of 1e-8 (the noise moves the wavelengths by far more).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/side.hpp"

namespace wheelset::cli {

struct Options;
struct Result;

// The 5 %, 50 % and 95 % quantiles of one number over the replicas that gave a value.
struct Spread {
  double p05 = 0.0, p50 = 0.0, p95 = 0.0;
  std::size_t count = 0;  // replicas that gave a value (the others failed for this number)
  bool valid() const { return count > 0; }
};

// Quantiles of `values` (NaN entries, failed replicas, are left out); `count` 0 if none is left.
Spread spread_of(std::vector<double> values);

// The numbers one replica gives (NaN where its computation failed).
struct ReplicaNumbers {
  double r = 0, d = 0, h = 0, c2w = 0, c2r = 0, alpha = 0;  // SI, α/ω
  double wheel_sigma = 0, rail_sigma = 0;                   // [m] the replica's noise estimate
  double wheel_smoothing = 0, rail_smoothing = 0;           // [m] its filter wavelength
  std::vector<double> conicity;        // EN 15302 nonlinear, at kConicityAmplitudes
  std::vector<double> wavelength;      // [m] per backbone entry
  std::vector<double> orbit_conicity;  // tan γe = 4π² r d / L², per backbone entry
  std::vector<double> jumps;           // [m] lateral positions of the jumps within 6 mm
  std::vector<Side> jump_sides;        // their sides
  std::string failure;                 // why the replica gave no numbers at all
};

// One jump of the nominal contact functions within 6 mm, and where the replicas put it.
struct JumpSpread {
  double nominal = 0.0;  // [m]
  Side side = Side::kLeft;
  Spread lateral;  // [m] over the replicas that have a jump of that side within 0.5 mm of it
};

struct Uncertainty {
  std::size_t replicas = 0, failed = 0;          // requested; how many gave no numbers at all
  std::string failure;                           // the first failure's reason
  double wheel_sigma_mm = 0, rail_sigma_mm = 0;  // the σ of the replicas' noise
  double wheel_smoothing_mm = 0, rail_smoothing_mm = 0;  // the nominal smoothing
  bool smoothing_rechosen = false;         // each replica's smoothing by the default rule again
  Spread wheel_smoothing, rail_smoothing;  // [m] the replicas' own choice (when rechosen)
  Spread r, d, h, c2w, c2r, alpha;
  std::vector<Spread> conicity;        // EN 15302 nonlinear, at kConicityAmplitudes
  std::vector<Spread> exact_3d;        // the exact 3D conicity of the lateral orbit there
  std::vector<Spread> wavelength;      // per backbone entry
  std::vector<Spread> orbit_conicity;  // per backbone entry
  std::vector<JumpSpread> jumps;       // the nominal jumps within 6 mm
  Spread jump_count;                   // jumps within 6 mm per replica
  double seconds = 0.0;                // wall time of the replicas
};

// The numbers of replica `replica` (its noise seeds follow from the number) with the nominal
// run's options.
ReplicaNumbers replica_numbers(const Options& options, const Result& nominal, std::size_t replica);

// The replicas 0 … options.uncertainty − 1 on all hardware threads (a replica that throws gets
// its `failure`); `progress(done, total)` is called from the calling thread only. Needs of the
// nominal Result only what is known once the profiles are placed (the smoothed points, the
// noise, the yaw law), so it may run while the nominal run goes on.
std::vector<ReplicaNumbers> run_replicas(
    const Options& options, const Result& nominal,
    const std::function<void(std::size_t, std::size_t)>& progress);
// The spreads of the replicas' numbers (needs the nominal contact functions for the jumps).
Uncertainty summarize_replicas(const Options& options, const Result& nominal,
                               const std::vector<ReplicaNumbers>& replicas, double seconds);

// Runs options.uncertainty replicas on threads (all hardware threads) for a measured,
// symmetric pair whose nominal Result is complete; `progress(done, total)` is called from the
// calling thread only.
Uncertainty estimate_uncertainty(const Options& options, const Result& nominal,
                                 const std::function<void(std::size_t, std::size_t)>& progress);

// "0.181 (0.176 … 0.186)": the value with the 5–95 % interval, to the digits the interval's
// width resolves (two significant digits of p95 − p05); `scale` multiplies all three (e.g. 1e3
// for mm). "(k of N)" is added where fewer than `replicas` gave a value; below half of them no
// interval is shown.
std::string format_with_spread(double value, const Spread& s, std::size_t replicas,
                               double scale = 1.0);

}  // namespace wheelset::cli
