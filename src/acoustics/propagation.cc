// CNOSSOS-EU propagation in a vertical plane (Annex II §2.5; docs/propagation.md).
#include "noisevsl/acoustics/propagation.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {
namespace {

constexpr double kA0PerM = 2e-4;  // a0 of eq. 2.5.19
// Lower bound of zs + zr and of dp in divisions (a guard, not in the Directive: reached
// only when both points lie on their mean plane or project onto one point).
constexpr double kMinLengthM = 1e-3;
// Mean planes of shorter stretches are horizontal through the mean height.
constexpr double kMinPlaneLengthM = 0.01;

double Dist(ProfilePoint a, ProfilePoint b) { return std::hypot(a.d_m - b.d_m, a.z_m - b.z_m); }

bool Finite(double v) { return std::isfinite(v); }

// Height of q over the straight line a → b (positive above), at q's distance.
double AboveLine(ProfilePoint a, ProfilePoint b, ProfilePoint q) {
  const double t = (q.d_m - a.d_m) / (b.d_m - a.d_m);
  return q.z_m - (a.z_m + t * (b.z_m - a.z_m));
}

// The terrain profile clipped to [d0, d1] (end points interpolated).
std::vector<ProfilePoint> Clip(std::span<const ProfilePoint> terrain, double d0, double d1) {
  std::vector<ProfilePoint> out;
  out.push_back({d0, TerrainZ(terrain, d0)});
  for (const ProfilePoint& p : terrain) {
    if (p.d_m > d0 && p.d_m < d1) out.push_back(p);
  }
  out.push_back({d1, TerrainZ(terrain, d1)});
  return out;
}

// Ground factor averaged over [d0, d1] by length (eq. 2.5.14: G_path = Σ G_i d_i / d).
double GroundFactor(std::span<const GroundSpan> ground, double d0, double d1) {
  const double len = d1 - d0;
  if (!(len > 0)) {
    for (const GroundSpan& s : ground) {
      if (d0 >= s.from_m && d0 <= s.to_m) return s.g;
    }
    return ground.empty() ? 0.0 : ground.back().g;
  }
  double sum = 0;
  for (const GroundSpan& s : ground) {
    const double lo = std::max(s.from_m, d0), hi = std::min(s.to_m, d1);
    if (hi > lo) sum += s.g * (hi - lo);
  }
  return std::clamp(sum / len, 0.0, 1.0);
}

// One propagation segment over its mean plane (S → R, S → O or O → R).
struct Segment {
  ProfilePoint s, r;
  double zs = 0, zr = 0;  // distances of s and r to the mean plane
  bool s_below = false, r_below = false;
  double dp = 0;                  // distance between their projections onto the plane
  ProfilePoint s_image, r_image;  // mirror images in the plane
  double g_path = 0, g_path_prime = 0;
};

Segment MakeSegment(ProfilePoint s, ProfilePoint r, const MeanPlane& plane, double g_path,
                    double g_source) {
  Segment seg;
  seg.s = s;
  seg.r = r;
  const double norm = std::sqrt(1.0 + plane.slope * plane.slope);
  // Unit normal (−slope, 1)/norm; signed height h = (z − Z(d))/norm.
  const double nx = -plane.slope / norm, nz = 1.0 / norm;
  const double hs = (s.z_m - plane.Z(s.d_m)) / norm;
  const double hr = (r.z_m - plane.Z(r.d_m)) / norm;
  seg.zs = std::abs(hs);
  seg.zr = std::abs(hr);
  seg.s_below = hs < 0;
  seg.r_below = hr < 0;
  const ProfilePoint fs{s.d_m - hs * nx, s.z_m - hs * nz};
  const ProfilePoint fr{r.d_m - hr * nx, r.z_m - hr * nz};
  seg.dp = std::max(Dist(fs, fr), kMinLengthM);
  seg.s_image = {s.d_m - 2 * hs * nx, s.z_m - 2 * hs * nz};
  seg.r_image = {r.d_m - 2 * hr * nx, r.z_m - 2 * hr * nz};
  seg.g_path = g_path;
  // eq. 2.5.14: G′path = G_path·r + G′s·(1 − r), r = dp / (30 (zs + zr)) while r ≤ 1.
  const double ratio = seg.dp / (30.0 * std::max(seg.zs + seg.zr, kMinLengthM));
  seg.g_path_prime = ratio <= 1 ? g_path * ratio + g_source * (1 - ratio) : g_path;
  return seg;
}

// eq. 2.5.17.
double GroundW(double f, double gw) {
  const double g26 = std::pow(gw, 2.6);
  return 0.0185 * std::pow(f, 2.5) * g26 /
         (std::pow(f, 1.5) * g26 + 1.3e3 * std::pow(f, 0.75) * std::pow(gw, 1.3) + 1.16e6);
}

// The bracket of eqs. 2.5.15 and 2.5.20 for heights zs, zr (dB, before the lower bound).
double GroundFormula(double f, double gw, double dp, double zs, double zr) {
  const double k = 2 * std::numbers::pi * f / kPropagationSoundSpeedMps;
  const double w = GroundW(f, gw);
  const double wd = w * dp;
  const double cf = dp * (1 + 3 * wd * std::exp(-std::sqrt(wd))) / (1 + wd);  // eq. 2.5.16
  const double q = std::sqrt(2 * cf / k);
  const double fs = zs * zs - q * zs + cf / k;
  const double fr = zr * zr - q * zr + cf / k;
  return -10.0 * std::log10(4 * k * k / (dp * dp) * fs * fr);
}

// A_ground of a segment in homogeneous conditions (eqs. 2.5.15, 2.5.18). gw, gm: the
// factors of eq. 2.5.17 and of the lower bound (G′path on the source side, G_path on the
// receiver side of a diffraction).
double GroundH(const Segment& seg, double f, double gw, double gm) {
  if (seg.g_path == 0) return -3.0;
  return std::max(GroundFormula(f, gw, seg.dp, seg.zs, seg.zr), -3.0 * (1 - gm));
}

// A_ground in favourable conditions (eqs. 2.5.19, 2.5.20): raised heights, gw = G_path;
// the lower bound uses the unmodified heights.
double GroundF(const Segment& seg, double f, double gm) {
  const double sum = std::max(seg.zs + seg.zr, kMinLengthM);
  const double ratio = seg.dp / (30.0 * sum);
  const double lower = ratio <= 1 ? -3.0 * (1 - gm) : -3.0 * (1 - gm) * (1 + 2 * (1 - 1 / ratio));
  if (seg.g_path == 0) return lower;
  const double dz_t = 6e-3 * seg.dp / sum;
  const double half_dp2 = seg.dp * seg.dp / 2;
  const double dz_s = kA0PerM * (seg.zs / sum) * (seg.zs / sum) * half_dp2;
  const double dz_r = kA0PerM * (seg.zr / sum) * (seg.zr / sum) * half_dp2;
  const double a = GroundFormula(f, seg.g_path, seg.dp, seg.zs + dz_s + dz_t, seg.zr + dz_r + dz_t);
  return std::max(a, lower);
}

double Lambda(int band) { return kPropagationSoundSpeedMps / kBandCentresHz[band]; }

// The edge chain s → O1..On → r: upper convex hull of the candidate points (terrain
// vertices and screen tops strictly between s and r), points on or below s–r dropped.
std::vector<ProfilePoint> UpperHullEdges(ProfilePoint s, ProfilePoint r,
                                         const std::vector<ProfilePoint>& candidates) {
  std::vector<ProfilePoint> hull{s};
  auto cross = [](ProfilePoint o, ProfilePoint a, ProfilePoint b) {
    return (a.d_m - o.d_m) * (b.z_m - o.z_m) - (a.z_m - o.z_m) * (b.d_m - o.d_m);
  };
  auto push = [&](ProfilePoint p) {
    // Upper hull from left to right: keep clockwise turns only.
    while (hull.size() >= 2 && cross(hull[hull.size() - 2], hull.back(), p) >= 0) hull.pop_back();
    hull.push_back(p);
  };
  for (const ProfilePoint& c : candidates) push(c);
  push(r);
  std::vector<ProfilePoint> edges(hull.begin() + 1, hull.end() - 1);
  // A hull vertex lies above s–r by construction; drop any the rounding left on it.
  std::erase_if(edges, [&](ProfilePoint e) { return !(AboveLine(s, r, e) > 0); });
  return edges;
}

struct Diffraction {
  std::vector<ProfilePoint> edges;
  Segment so, orr;  // source side (S, O1) and receiver side (On, R)
};

Diffraction MakeDiffraction(const PropagationPath& p, std::vector<ProfilePoint> edges) {
  Diffraction d;
  d.edges = std::move(edges);
  const ProfilePoint o1 = d.edges.front(), on = d.edges.back();
  d.so = MakeSegment(p.source, o1, FitMeanPlane(p.terrain, p.source.d_m, o1.d_m),
                     GroundFactor(p.ground, p.source.d_m, o1.d_m), p.source_ground_g);
  d.orr = MakeSegment(on, p.receiver, FitMeanPlane(p.terrain, on.d_m, p.receiver.d_m),
                      GroundFactor(p.ground, on.d_m, p.receiver.d_m), 0.0);
  return d;
}

double EdgeLength(std::span<const ProfilePoint> edges) {
  double e = 0;
  for (std::size_t i = 1; i < edges.size(); ++i) e += Dist(edges[i - 1], edges[i]);
  return e;
}

// A_dif (eqs. 2.5.31–2.5.33) for one band and condition.
double DiffractionAttenuation(const PropagationPath& p, const Diffraction& d, int band,
                              bool favourable, double d_sr) {
  const double f = kBandCentresHz[band];
  const double lambda = Lambda(band);
  const double c2 =
      d.edges.size() > 1 ? MultipleDiffractionFactor(lambda, EdgeLength(d.edges)) : 1.0;
  auto dif = [&](ProfilePoint s, ProfilePoint r) {
    return DiffractionDb(PathDifference(s, d.edges, r, favourable, d_sr), lambda, c2);
  };
  const double dif_sr = dif(p.source, p.receiver);
  const double dif_s_image = dif(d.so.s_image, p.receiver);
  const double dif_r_image = dif(p.source, d.orr.r_image);
  // Table 2.5.c: source side Gw = G′path (homogeneous) or G_path (favourable), Gm = G′path;
  // receiver side Gw = Gm = G_path.
  const double a_so = favourable ? GroundF(d.so, f, d.so.g_path_prime)
                                 : GroundH(d.so, f, d.so.g_path_prime, d.so.g_path_prime);
  const double a_or =
      favourable ? GroundF(d.orr, f, d.orr.g_path) : GroundH(d.orr, f, d.orr.g_path, d.orr.g_path);
  auto delta_ground = [](double a_ground, double dif_image, double dif_direct, double& out) {
    const double x =
        1 + (std::pow(10.0, -a_ground / 20) - 1) * std::pow(10.0, -(dif_image - dif_direct) / 20);
    if (!(x > 0) || !Finite(x)) return false;
    out = -20 * std::log10(x);
    return true;
  };
  double base = dif_sr;
  double g_so = 0, g_or = 0;
  // eq. 2.5.32/2.5.33 (as amended): a source (receiver) below its mean plane takes
  // Δground = A_ground and Δdif(S′,R) (Δdif(S,R′)) as the diffraction term. The same form
  // is used where the bracket of eq. 2.5.32 is not positive (a guard).
  bool s_direct = d.so.s_below || !delta_ground(a_so, dif_s_image, dif_sr, g_so);
  bool r_direct = d.orr.r_below || !delta_ground(a_or, dif_r_image, dif_sr, g_or);
  if (s_direct && r_direct) {
    base = dif(d.so.s_image, d.orr.r_image);
  } else if (s_direct) {
    base = dif_s_image;
  } else if (r_direct) {
    base = dif_r_image;
  }
  if (s_direct) g_so = a_so;
  if (r_direct) g_or = a_or;
  return std::min(25.0, base) + g_so + g_or;
}

}  // namespace

std::array<double, kBands> ExactMidBandHz() {
  std::array<double, kBands> f{};
  for (int i = 0; i < kBands; ++i) f[i] = 1000.0 * std::pow(10.0, 0.3 * (i - 4));
  return f;
}

Status ValidateAtmosphere(const Atmosphere& a) {
  auto check = [](const char* key, double v, double lo, double hi) -> Status {
    if (!Finite(v) || v < lo || v > hi) {
      return Status::InvalidInput(
          fmt::format("atmosphere.{}: expected a number in [{}, {}], got {}", key, lo, hi, v));
    }
    return Status::Ok();
  };
  NOISEVSL_RETURN_IF_ERROR(
      check("temperature_c", a.temperature_c, kMinAtmTemperatureC, kMaxAtmTemperatureC));
  NOISEVSL_RETURN_IF_ERROR(check("humidity_pct", a.humidity_pct, kMinHumidityPct, kMaxHumidityPct));
  return check("pressure_pa", a.pressure_pa, kMinPressurePa, kMaxPressurePa);
}

double AirAbsorptionDbPerKm(double f, const Atmosphere& a) {
  constexpr double kT0 = 293.15, kT01 = 273.16, kPr = 101325.0;
  const double t = a.temperature_c + 273.15;
  const double pa = a.pressure_pa / kPr;
  const double c = -6.8346 * std::pow(kT01 / t, 1.261) + 4.6151;
  const double h = a.humidity_pct * std::pow(10.0, c) / pa;  // molar concentration, %
  const double fr_o = pa * (24 + 4.04e4 * h * (0.02 + h) / (0.391 + h));
  const double tr = t / kT0;
  const double fr_n =
      pa / std::sqrt(tr) * (9 + 280 * h * std::exp(-4.170 * (std::pow(tr, -1.0 / 3) - 1)));
  const double f2 = f * f;
  const double alpha_db_per_m =
      8.686 * f2 *
      (1.84e-11 / pa * std::sqrt(tr) +
       std::pow(tr, -2.5) * (0.01275 * std::exp(-2239.1 / t) / (fr_o + f2 / fr_o) +
                             0.1068 * std::exp(-3352.0 / t) / (fr_n + f2 / fr_n)));
  return 1000.0 * alpha_db_per_m;
}

BandLevels AirAbsorptionDbPerKm(const Atmosphere& a) {
  const auto f = ExactMidBandHz();
  BandLevels out{};
  for (int i = 0; i < kBands; ++i) out[i] = AirAbsorptionDbPerKm(f[i], a);
  return out;
}

double TerrainZ(std::span<const ProfilePoint> terrain, double d) {
  if (terrain.empty()) return 0;
  if (d <= terrain.front().d_m) return terrain.front().z_m;
  if (d >= terrain.back().d_m) return terrain.back().z_m;
  auto it = std::upper_bound(terrain.begin(), terrain.end(), d,
                             [](double v, const ProfilePoint& p) { return v < p.d_m; });
  const ProfilePoint& b = *it;
  const ProfilePoint& a = *(it - 1);
  const double t = (d - a.d_m) / (b.d_m - a.d_m);
  return a.z_m + t * (b.z_m - a.z_m);
}

MeanPlane FitMeanPlane(std::span<const ProfilePoint> terrain, double d0, double d1) {
  const double len = d1 - d0;
  if (!(len >= kMinPlaneLengthM)) {
    return {0.0, (TerrainZ(terrain, d0) + TerrainZ(terrain, d1)) / 2};
  }
  const std::vector<ProfilePoint> pts = Clip(terrain, d0, d1);
  // With u = d − d0: B = ∫ z du, A = ∫ u z du (exact: trapezoid, Simpson on a quadratic).
  double a_int = 0, b_int = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double u0 = pts[i - 1].d_m - d0, u1 = pts[i].d_m - d0;
    const double z0 = pts[i - 1].z_m, z1 = pts[i].z_m;
    const double du = u1 - u0;
    b_int += (z0 + z1) / 2 * du;
    const double um = (u0 + u1) / 2, zm = (z0 + z1) / 2;
    a_int += du / 6 * (u0 * z0 + 4 * um * zm + u1 * z1);
  }
  // Normal equations of min ∫ (z − a u − b)² du over [0, L].
  const double slope = 6 * (2 * a_int - b_int * len) / (len * len * len);
  const double b = b_int / len - slope * len / 2;
  return {slope, b - slope * d0};
}

double CurvedLength(double chord_m, double d_sr_m) {
  const double gamma = std::max(1000.0, 8.0 * d_sr_m);
  return 2 * gamma * std::asin(std::min(1.0, chord_m / (2 * gamma)));
}

double PathDifference(ProfilePoint s, std::span<const ProfilePoint> edges, ProfilePoint r,
                      bool favourable, double d_sr_m) {
  auto len = [&](ProfilePoint a, ProfilePoint b) {
    const double x = Dist(a, b);
    return favourable ? CurvedLength(x, d_sr_m) : x;
  };
  if (edges.empty()) return 0;
  if (edges.size() == 1 && !(AboveLine(s, r, edges[0]) > 0)) {
    const ProfilePoint o = edges[0];
    if (!favourable) return -(Dist(s, o) + Dist(o, r) - Dist(s, r));
    const double t = (o.d_m - s.d_m) / (r.d_m - s.d_m);
    const ProfilePoint a{o.d_m, s.z_m + t * (r.z_m - s.z_m)};
    return 2 * len(s, a) + 2 * len(a, r) - len(s, o) - len(o, r) - len(s, r);
  }
  double path = len(s, edges.front()) + len(edges.back(), r);
  path += EdgeLength(edges);
  return path - len(s, r);
}

double DiffractionDb(double delta_m, double lambda_m, double c_second) {
  const double x = 40.0 / lambda_m * c_second * delta_m;
  return x >= -2 ? 10.0 * std::log10(3 + x) : 0.0;
}

double MultipleDiffractionFactor(double lambda_m, double e_m) {
  const double x = e_m / (5 * lambda_m);  // C″ = (1 + (5λ/e)²) / (1/3 + (5λ/e)²)
  const double x2 = x * x;
  return (x2 + 1) / (x2 / 3 + 1);
}

Status ValidatePath(const PropagationPath& p) {
  auto bad = [](std::string msg) { return Status::InvalidInput(std::move(msg)); };
  auto point_ok = [](ProfilePoint q) {
    return Finite(q.d_m) && Finite(q.z_m) && std::abs(q.d_m) <= kMaxAbsDistanceM &&
           std::abs(q.z_m) <= kMaxAbsHeightM;
  };
  const std::string range =
      fmt::format("|distance_m| <= {:g} and |z_m| <= {:g}", kMaxAbsDistanceM, kMaxAbsHeightM);
  if (!point_ok(p.source)) return bad("source: expected finite " + range);
  if (!point_ok(p.receiver)) return bad("receiver: expected finite " + range);
  const double ds = p.source.d_m, dr = p.receiver.d_m;
  if (!(dr - ds >= kMinPathLengthM)) {
    return bad(fmt::format(
        "receiver.distance_m: must exceed source.distance_m ({:g}) by at least {:g} m, got {:g}",
        ds, kMinPathLengthM, dr));
  }
  if (p.terrain.size() < 2 || p.terrain.size() > kMaxTerrainPoints) {
    return bad(fmt::format("terrain: expected 2 to {} points, got {}", kMaxTerrainPoints,
                           p.terrain.size()));
  }
  for (std::size_t i = 0; i < p.terrain.size(); ++i) {
    if (!point_ok(p.terrain[i]))
      return bad(fmt::format("terrain[{}]: expected finite {}", i, range));
    if (i > 0 && !(p.terrain[i].d_m > p.terrain[i - 1].d_m)) {
      return bad(fmt::format("terrain[{}]: distances must increase strictly", i));
    }
  }
  if (p.terrain.front().d_m > ds || p.terrain.back().d_m < dr) {
    return bad(fmt::format("terrain: must cover the path [{:g}, {:g}] m, covers [{:g}, {:g}]", ds,
                           dr, p.terrain.front().d_m, p.terrain.back().d_m));
  }
  if (p.source.z_m - TerrainZ(p.terrain, ds) < kMinHeightAboveGroundM) {
    return bad(fmt::format("source.z_m: must be at least {:g} m above the terrain ({:g} m there)",
                           kMinHeightAboveGroundM, TerrainZ(p.terrain, ds)));
  }
  if (p.receiver.z_m - TerrainZ(p.terrain, dr) < kMinHeightAboveGroundM) {
    return bad(fmt::format("receiver.z_m: must be at least {:g} m above the terrain ({:g} m there)",
                           kMinHeightAboveGroundM, TerrainZ(p.terrain, dr)));
  }
  if (p.ground.empty() || p.ground.size() > kMaxGroundSpans) {
    return bad(
        fmt::format("ground: expected 1 to {} spans, got {}", kMaxGroundSpans, p.ground.size()));
  }
  for (std::size_t i = 0; i < p.ground.size(); ++i) {
    const GroundSpan& g = p.ground[i];
    if (!Finite(g.from_m) || !Finite(g.to_m) || std::abs(g.from_m) > kMaxAbsDistanceM ||
        std::abs(g.to_m) > kMaxAbsDistanceM || !(g.to_m > g.from_m)) {
      return bad(
          fmt::format("ground[{}]: expected [from_m, to_m, G] with from_m < to_m, "
                      "|distances| <= {:g}",
                      i, kMaxAbsDistanceM));
    }
    if (!Finite(g.g) || g.g < 0 || g.g > 1) {
      return bad(fmt::format("ground[{}]: G must be in [0, 1], got {:g}", i, g.g));
    }
    if (i > 0 && std::abs(g.from_m - p.ground[i - 1].to_m) > 1e-9) {
      return bad(fmt::format(
          "ground[{}]: must start where ground[{}] ends ({:g} m), got {:g} (spans are ascending "
          "and contiguous)",
          i, i - 1, p.ground[i - 1].to_m, g.from_m));
    }
  }
  if (p.ground.front().from_m > ds || p.ground.back().to_m < dr) {
    return bad(fmt::format("ground: must cover the path [{:g}, {:g}] m, covers [{:g}, {:g}]", ds,
                           dr, p.ground.front().from_m, p.ground.back().to_m));
  }
  if (!Finite(p.source_ground_g) || p.source_ground_g < 0 || p.source_ground_g > 1) {
    return bad(
        fmt::format("source_ground_g: expected a number in [0, 1], got {:g}", p.source_ground_g));
  }
  if (p.screens.size() > kMaxScreens) {
    return bad(fmt::format("screens: at most {} screens, got {}", kMaxScreens, p.screens.size()));
  }
  for (std::size_t i = 0; i < p.screens.size(); ++i) {
    const Screen& s = p.screens[i];
    if (!Finite(s.distance_m) || !(s.distance_m > ds) || !(s.distance_m < dr)) {
      return bad(
          fmt::format("screens[{}].distance_m: must lie strictly between the source "
                      "({:g}) and the receiver ({:g})",
                      i, ds, dr));
    }
    const double ground = TerrainZ(p.terrain, s.distance_m);
    if (!Finite(s.top_z_m) || std::abs(s.top_z_m) > kMaxAbsHeightM || s.top_z_m < ground) {
      return bad(fmt::format(
          "screens[{}].top_z_m: must be at or above the terrain ({:g} m there), |z| <= {:g}", i,
          ground, kMaxAbsHeightM));
    }
  }
  return Status::Ok();
}

Result<PathAttenuation> ComputeAttenuation(const PropagationPath& p, const Atmosphere& atm) {
  NOISEVSL_RETURN_IF_ERROR(ValidatePath(p));
  NOISEVSL_RETURN_IF_ERROR(ValidateAtmosphere(atm));
  PathAttenuation out;
  const double d = Dist(p.source, p.receiver);
  out.distance_m = d;
  const BandLevels alpha = AirAbsorptionDbPerKm(atm);
  for (int i = 0; i < kBands; ++i) {
    out.a_div_db[i] = 20 * std::log10(d) + 11;  // eq. 2.5.12
    out.a_atm_db[i] = alpha[i] * d / 1000;      // eq. 2.5.13
  }
  // Direct path over the mean plane of the whole profile.
  const double ds = p.source.d_m, dr = p.receiver.d_m;
  const Segment sr = MakeSegment(p.source, p.receiver, FitMeanPlane(p.terrain, ds, dr),
                                 GroundFactor(p.ground, ds, dr), p.source_ground_g);
  out.g_path = sr.g_path;
  out.g_path_prime = sr.g_path_prime;
  for (int i = 0; i < kBands; ++i) {
    const double f = kBandCentresHz[i];
    out.a_boundary_h_db[i] = GroundH(sr, f, sr.g_path_prime, sr.g_path_prime);
    out.a_boundary_f_db[i] = GroundF(sr, f, sr.g_path_prime);
  }
  // Edge candidates: terrain vertices and screen tops strictly between, the highest at a
  // distance kept.
  std::vector<ProfilePoint> cands;
  for (const ProfilePoint& t : p.terrain) {
    if (t.d_m > ds && t.d_m < dr) cands.push_back(t);
  }
  for (const Screen& s : p.screens) cands.push_back({s.distance_m, s.top_z_m});
  std::sort(cands.begin(), cands.end(), [](ProfilePoint a, ProfilePoint b) {
    return a.d_m != b.d_m ? a.d_m < b.d_m : a.z_m > b.z_m;
  });
  cands.erase(std::unique(cands.begin(), cands.end(),
                          [](ProfilePoint a, ProfilePoint b) { return a.d_m == b.d_m; }),
              cands.end());
  if (cands.empty()) return out;

  std::vector<ProfilePoint> edges = UpperHullEdges(p.source, p.receiver, cands);
  if (!edges.empty()) {
    // Blocked: diffraction in every band and both conditions.
    const Diffraction dif = MakeDiffraction(p, std::move(edges));
    out.edges = static_cast<int>(dif.edges.size());
    out.delta_h_m = PathDifference(p.source, dif.edges, p.receiver, false, d);
    out.delta_f_m = PathDifference(p.source, dif.edges, p.receiver, true, d);
    for (int i = 0; i < kBands; ++i) {
      out.a_boundary_h_db[i] = DiffractionAttenuation(p, dif, i, false, d);
      out.a_boundary_f_db[i] = DiffractionAttenuation(p, dif, i, true, d);
      out.diffracted_h[i] = out.diffracted_f[i] = true;
    }
    return out;
  }
  // Line of sight: the candidate nearest to blocking (largest δ_H) diffracts in the bands
  // where δ > −λ/20 and the Rayleigh criterion δ > λ/4 − δ′ hold, δ′ the path difference
  // of S′ → O → R′ (S′, R′ the images in the mean planes of either side).
  ProfilePoint best = cands.front();
  double best_delta = -std::numeric_limits<double>::infinity();
  for (const ProfilePoint& c : cands) {
    const std::array<ProfilePoint, 1> one{c};
    const double delta = PathDifference(p.source, one, p.receiver, false, d);
    if (delta > best_delta) {
      best_delta = delta;
      best = c;
    }
  }
  if (!(best_delta > -Lambda(0) / 20)) return out;  // λ/20 is largest at 63 Hz
  const Diffraction dif = MakeDiffraction(p, {best});
  for (int fav = 0; fav < 2; ++fav) {
    const bool favourable = fav == 1;
    const double delta = PathDifference(p.source, dif.edges, p.receiver, favourable, d);
    const double delta_image =
        PathDifference(dif.so.s_image, dif.edges, dif.orr.r_image, favourable, d);
    (favourable ? out.delta_f_m : out.delta_h_m) = delta;
    for (int i = 0; i < kBands; ++i) {
      const double lambda = Lambda(i);
      if (delta > -lambda / 20 && delta > lambda / 4 - delta_image) {
        (favourable ? out.a_boundary_f_db : out.a_boundary_h_db)[i] =
            DiffractionAttenuation(p, dif, i, favourable, d);
        (favourable ? out.diffracted_f : out.diffracted_h)[i] = true;
      }
    }
  }
  return out;
}

PathLevels ReceiverLevels(const BandLevels& lw_db, const PathAttenuation& a, double p) {
  PathLevels out;
  for (int i = 0; i < kBands; ++i) {
    const double base = lw_db[i] - a.a_div_db[i] - a.a_atm_db[i];
    out.l_h_db[i] = base - a.a_boundary_h_db[i];
    out.l_f_db[i] = base - a.a_boundary_f_db[i];
    // eq. 2.5.11, written around L_H so that it stays finite for any level.
    const double e = p * std::pow(10.0, (out.l_f_db[i] - out.l_h_db[i]) / 10) + (1 - p);
    out.l_db[i] = out.l_h_db[i] + 10 * std::log10(e);
    out.la_dba[i] = out.l_db[i] + kAWeightingDb[i];
  }
  return out;
}

BandLevels LongTermAttenuationDb(const PathAttenuation& a, double p) {
  const BandLevels zero{};
  const PathLevels l = ReceiverLevels(zero, a, p);
  BandLevels out{};
  for (int i = 0; i < kBands; ++i) out[i] = -l.l_db[i];
  return out;
}

}  // namespace noisevsl::acoustics
