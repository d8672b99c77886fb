#include "uncertainty.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <thread>

#include "analysis.hpp"
#include "wheelset/profile/instrument.hpp"

namespace wheelset::cli {
namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();  // a failed number
constexpr double kJumpRange = 6e-3;  // [m] the jumps reported: within 6 mm
constexpr double kJumpMatch = 5e-4;  // [m] a replica's jump within this of a nominal one is it
// [m] the replicas' contact-function step: twice the nominal table's, the coarsest that keeps the
// fold at the S1002 flange root (README, "Known limits"); every jump is located by bisection to
// 1 µm whatever the step (contact/functions.hpp), and the noise moves them by more.
constexpr double kReplicaTableStep = 2e-5;

// SplitMix64 (Steele, Lea, Flood 2014): well-spread seeds from replica numbers.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Quantile q of sorted values: Hyndman and Fan's definition 6, position q (n + 1) in the sorted
// list (1-based), linear between neighbours and clamped to the extremes. With it the expected
// share of the distribution below the k-th of n values is k / (n + 1), so a 5-95 % interval
// covers 90 % on average; numpy's default (definition 7, position 1 + q (n − 1)) covers about
// 79 % with n = 16.
double quantile(const std::vector<double>& sorted, double q) {
  const double n = static_cast<double>(sorted.size());
  const double position = std::clamp(q * (n + 1) - 1, 0.0, n - 1);  // 0-based
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  return sorted[below] + t * (sorted[above] - sorted[below]);
}

// The replica of one profile: its points plus N(0, σ²) noise (the instrument simulator).
ProfilePoints replica_profile(const ProfilePoints& points, double sigma_m, std::uint64_t seed) {
  InstrumentErrors errors;
  errors.noise_sigma = sigma_m;
  errors.seed = seed;
  ProfilePoints p = simulate_measurement(points, errors);
  p.source = points.source;
  return p;
}

std::vector<Spread> spreads(const std::vector<ReplicaNumbers>& replicas,
                            std::vector<double> ReplicaNumbers::*member, std::size_t size) {
  std::vector<Spread> out;
  for (std::size_t i = 0; i < size; ++i) {
    std::vector<double> v;
    for (const auto& r : replicas)
      if (r.failure.empty()) v.push_back(i < (r.*member).size() ? (r.*member)[i] : kNoValue);
    out.push_back(spread_of(std::move(v)));
  }
  return out;
}

Spread spread(const std::vector<ReplicaNumbers>& replicas, double ReplicaNumbers::*member) {
  std::vector<double> v;
  for (const auto& r : replicas)
    if (r.failure.empty()) v.push_back(r.*member);
  return spread_of(std::move(v));
}

}  // namespace

Spread spread_of(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.p05 = quantile(values, 0.05);
  s.p50 = quantile(values, 0.50);
  s.p95 = quantile(values, 0.95);
  return s;
}

ReplicaNumbers replica_numbers(const Options& o, const Result& nominal, std::size_t replica) {
  ReplicaNumbers out;
  const std::uint64_t k = static_cast<std::uint64_t>(replica);
  const ProfilePoints wheel = replica_profile(
      nominal.wheel_smoothed, nominal.wheel_noise.sigma_mm * 1e-3, splitmix64(2 * k + 1));
  const ProfilePoints rail = replica_profile(
      nominal.rail_smoothed, nominal.rail_noise.sigma_mm * 1e-3, splitmix64(2 * k + 2));
  // The same estimator as the nominal run: the default rule again, or the --smoothing given.
  const ProfileNoise wheel_noise = profile_noise(wheel, o), rail_noise = profile_noise(rail, o);
  out.wheel_sigma = wheel_noise.sigma_mm * 1e-3;
  out.rail_sigma = rail_noise.sigma_mm * 1e-3;
  out.wheel_smoothing = wheel_noise.smoothing_mm * 1e-3;
  out.rail_smoothing = rail_noise.smoothing_mm * 1e-3;
  const Track track(ProfileCurve::from_points(smoothed_points(wheel, wheel_noise.smoothing_mm)),
                    ProfileCurve::from_points(smoothed_points(rail, rail_noise.smoothing_mm)),
                    track_setup(o));
  const CentredContact contact = find_centred_contact(track);
  const ContactGeometry geometry = symmetric_geometry(contact);
  out.r = contact.rolling_radius;
  out.d = contact.semi_gauge;
  out.h = contact.conicity;
  out.c2w = contact.wheel_c[2];
  out.c2r = contact.rail_c[2];
  out.alpha = linear_kinematics(contact.rolling_radius, contact.semi_gauge, contact.conicity,
                                contact.wheel_c[2], contact.rail_c[2])
                  .frequency_ratio;
  // EN 15302 Δr as far as the largest conicity amplitude needs (and a margin).
  const double dr_range = kConicityAmplitudes.back() + 1e-3;
  try {
    const DeltaRTable dr = independent_wheels_delta_r(track, track, dr_range, 1e-4,
                                                      DeltaROptions{.locate_jumps = false});
    for (const auto& c : conicity_table(delta_r_function(dr))) out.conicity.push_back(c.nonlinear);
  } catch (const std::exception&) {
    out.conicity.assign(kConicityAmplitudes.size(), kNoValue);
  }
  // The orbits, without trajectories, at a tolerance the noise does not need finer, over half
  // their periods where reversibility allows (IntegratorOptions::half_period): the replicas
  // need the period and the wavelength, not the closure.
  IntegratorOptions io;
  io.relative_tolerance = std::max(o.rtol, 1e-8);
  io.record_trajectory = false;
  io.half_period = true;
  io.global = global_check(wheel_noise, rail_noise);
  KinematicIntegrator integrator(geometry, io);
  auto orbit = [&](double amplitude, AmplitudeKind kind) {
    const Orbit orbit = integrator.orbit(amplitude, kind);
    const bool trusted = orbit.ok && orbit.missed_jumps == 0;
    out.wavelength.push_back(trusted ? orbit.wavelength : kNoValue);
    out.orbit_conicity.push_back(trusted ? orbit.equivalent_conicity : kNoValue);
  };
  for (const double a : o.amplitudes_mm) orbit(a * 1e-3, AmplitudeKind::kLateral);
  for (const double a : o.yaw_amplitudes_rad) orbit(a, AmplitudeKind::kYaw);
  // The contact-function jumps within 6 mm (the nominal table's step; its yaw law), with the
  // competing minima tracked between the table points (ContactFunctionOptions::tracked).
  try {
    ContactFunctionOptions functions = contact_options(wheel_noise, rail_noise);
    functions.tracked = true;
    const ContactFunctionTable table = ContactFunctions(track, contact, functions)
                                           .table(kJumpRange, kReplicaTableStep, nominal.yaw);
    for (const auto& j : table.jumps) {
      out.jumps.push_back(j.lateral);
      out.jump_sides.push_back(j.side);
    }
  } catch (const std::exception&) {
  }
  return out;
}

std::vector<ReplicaNumbers> run_replicas(
    const Options& o, const Result& nominal,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<ReplicaNumbers> replicas(static_cast<std::size_t>(std::max(0, o.uncertainty)));
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&](bool report) {
    for (std::size_t i; (i = next.fetch_add(1)) < replicas.size();) {
      try {
        replicas[i] = replica_numbers(o, nominal, i);
      } catch (const std::exception& e) {
        replicas[i] = ReplicaNumbers{};
        replicas[i].failure = e.what();
      }
      const std::size_t finished = done.fetch_add(1) + 1;
      if (report && progress) progress(finished, replicas.size());
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), replicas.size());
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(work, false);
  work(true);
  for (auto& w : workers) w.join();
  return replicas;
}

Uncertainty summarize_replicas(const Options& o, const Result& nominal,
                               const std::vector<ReplicaNumbers>& replicas, double seconds) {
  Uncertainty u;
  u.replicas = replicas.size();
  u.seconds = seconds;
  u.wheel_sigma_mm = nominal.wheel_noise.sigma_mm;
  u.rail_sigma_mm = nominal.rail_noise.sigma_mm;
  u.wheel_smoothing_mm = nominal.wheel_noise.smoothing_mm;
  u.rail_smoothing_mm = nominal.rail_noise.smoothing_mm;
  u.smoothing_rechosen = o.smoothing_mm < 0;
  for (const auto& r : replicas)
    if (!r.failure.empty() && u.failed++ == 0) u.failure = r.failure;
  u.r = spread(replicas, &ReplicaNumbers::r);
  u.d = spread(replicas, &ReplicaNumbers::d);
  u.h = spread(replicas, &ReplicaNumbers::h);
  u.c2w = spread(replicas, &ReplicaNumbers::c2w);
  u.c2r = spread(replicas, &ReplicaNumbers::c2r);
  u.alpha = spread(replicas, &ReplicaNumbers::alpha);
  u.wheel_smoothing = spread(replicas, &ReplicaNumbers::wheel_smoothing);
  u.rail_smoothing = spread(replicas, &ReplicaNumbers::rail_smoothing);
  const std::size_t orbits = o.amplitudes_mm.size() + o.yaw_amplitudes_rad.size();
  u.conicity = spreads(replicas, &ReplicaNumbers::conicity, kConicityAmplitudes.size());
  u.wavelength = spreads(replicas, &ReplicaNumbers::wavelength, orbits);
  u.orbit_conicity = spreads(replicas, &ReplicaNumbers::orbit_conicity, orbits);
  // The exact 3D conicity at each conicity amplitude: from the lateral orbit of that amplitude.
  for (const double a : kConicityAmplitudes) {
    Spread s;
    for (std::size_t b = 0; b < o.amplitudes_mm.size(); ++b)
      if (std::abs(o.amplitudes_mm[b] * 1e-3 - a) < 1e-12) s = u.orbit_conicity[b];
    u.exact_3d.push_back(s);
  }
  std::vector<double> counts;
  for (const auto& r : replicas)
    if (r.failure.empty()) counts.push_back(static_cast<double>(r.jumps.size()));
  u.jump_count = spread_of(counts);
  // The nominal jumps within 6 mm, each matched to the nearest unused replica jump of the same
  // side within 0.5 mm (nominal jumps in increasing |y|; one replica jump serves one of them).
  std::vector<ContactJump> nominal_jumps;
  for (const auto& j : nominal.functions.jumps)
    if (std::abs(j.lateral) <= kJumpRange) nominal_jumps.push_back(j);
  std::stable_sort(nominal_jumps.begin(), nominal_jumps.end(),
                   [](const ContactJump& a, const ContactJump& b) {
                     return std::abs(a.lateral) < std::abs(b.lateral);
                   });
  std::vector<std::vector<double>> found(nominal_jumps.size());
  for (const auto& r : replicas) {
    std::vector<bool> used(r.jumps.size(), false);
    for (std::size_t n = 0; n < nominal_jumps.size(); ++n) {
      const ContactJump& j = nominal_jumps[n];
      std::size_t best = r.jumps.size();
      for (std::size_t i = 0; i < r.jumps.size(); ++i)
        if (!used[i] && r.jump_sides[i] == j.side &&
            std::abs(r.jumps[i] - j.lateral) < kJumpMatch &&
            (best == r.jumps.size() ||
             std::abs(r.jumps[i] - j.lateral) < std::abs(r.jumps[best] - j.lateral)))
          best = i;
      if (best == r.jumps.size()) continue;
      used[best] = true;
      found[n].push_back(r.jumps[best]);
    }
  }
  for (std::size_t n = 0; n < nominal_jumps.size(); ++n)
    u.jumps.push_back({nominal_jumps[n].lateral, nominal_jumps[n].side, spread_of(found[n])});
  std::stable_sort(u.jumps.begin(), u.jumps.end(),
                   [](const JumpSpread& a, const JumpSpread& b) { return a.nominal < b.nominal; });
  return u;
}

Uncertainty estimate_uncertainty(const Options& o, const Result& nominal,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const std::vector<ReplicaNumbers> replicas = run_replicas(o, nominal, progress);
  return summarize_replicas(o, nominal, replicas,
                            std::chrono::duration<double>(Clock::now() - start).count());
}

std::string format_with_spread(double value, const Spread& s, std::size_t replicas, double scale) {
  if (!s.valid()) return fmt::format("{:.6g} (no replica gave a value)", value * scale);
  // Quantiles of fewer than half the replicas say more about which replicas failed than about
  // the spread.
  if (2 * s.count < replicas)
    return fmt::format("{:.6g} (only {} of {} replicas gave a value: no spread)", value * scale,
                       s.count, replicas);
  const double width = (s.p95 - s.p05) * std::abs(scale);
  const double magnitude =
      std::max({std::abs(value), std::abs(s.p05), std::abs(s.p95)}) * std::abs(scale);
  std::string text;
  // Two significant digits of the width; fixed notation unless the numbers are very large or
  // very small.
  if (magnitude > 0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
    const int digits = width > 0
                           ? std::clamp(static_cast<int>(std::floor(std::log10(magnitude))) -
                                            static_cast<int>(std::floor(std::log10(width))) + 2,
                                        2, 10)
                           : 6;
    text = fmt::format("{:.{}g} ({:.{}g} … {:.{}g})", value * scale, digits, s.p05 * scale, digits,
                       s.p95 * scale, digits);
  } else {
    const int decimals =
        width > 0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(width))), 0, 10) : 6;
    text = fmt::format("{:.{}f} ({:.{}f} … {:.{}f})", value * scale, decimals, s.p05 * scale,
                       decimals, s.p95 * scale, decimals);
  }
  if (s.count < replicas) text += fmt::format(" ({} of {})", s.count, replicas);
  return text;
}

}  // namespace wheelset::cli
