// [fleet] (classes, profiles, compliance) (config/readers.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config::readers {

namespace {

// One [[fleet.classes]] table (`seen`: the categories so far).
VehicleClassSpec ReadVehicleClass(TableReader& t, std::set<acoustics::Category>& seen) {
  VehicleClassSpec v;
  const toml::node* cn = t.Get("category");
  if (cn == nullptr) {
    t.Error("category",
            "required key missing: expected a CNOSSOS category \"1\", \"2\", \"3\", "
            "\"4a\" or \"4b\"");
  } else if (auto cat = ReadCategory(*cn)) {
    v.category = *cat;
    if (!seen.insert(*cat).second) {
      t.Error("category", fmt::format("duplicate vehicle class for category \"{}\"",
                                      acoustics::CategoryName(*cat)));
    }
  } else {
    t.Error("category",
            fmt::format("expected a CNOSSOS category \"1\", \"2\", \"3\", \"4a\" or \"4b\", got {}",
                        internal::DescribeNode(*cn)));
  }
  std::string vc;
  if (t.String("vclass", &vc)) {
    if (std::find(kRoadVClasses.begin(), kRoadVClasses.end(), vc) == kRoadVClasses.end()) {
      t.Error("vclass",
              fmt::format("expected a SUMO road vehicle class (passenger, truck, trailer, "
                          "bus, coach, delivery, motorcycle, moped, ...), got {}",
                          QuoteInput(vc)));
    } else {
      v.vclass = vc;
    }
  }
  t.Number("length_m", &v.length_m, Range::Closed(0.5, 30));
  t.Number("max_speed_kmh", &v.max_speed_kmh, Range::Closed(control::kMinLimitKmh, 300));
  t.Number("accel_scale", &v.accel_scale, Range::Closed(0.1, 10));
  t.Number("decel_scale", &v.decel_scale, Range::Closed(0.1, 10));
  std::string em;
  if (t.String("emission_class", &em)) {
    if (!traffic::IsKnownEmissionClass(em)) {
      t.Error("emission_class", fmt::format("expected a SUMO HBEFA3 emission class such as "
                                            "\"HBEFA3/PC_G_EU4\" or \"HBEFA3/HDV\", got {}",
                                            QuoteInput(em)));
    } else {
      v.emission_class = em;
    }
  }
  return v;
}

// One [[fleet.profiles]] table (`names`: the profile names so far).
DriverProfile ReadDriverProfile(TableReader& t, std::set<std::string>& names) {
  DriverProfile p;
  if (t.RequiredString("name", &p.name)) {
    // Part of SUMO vType ids (sim/sumo_files.cc): no '.' there.
    if (!IsSafeName(p.name) || p.name.find('.') != std::string::npos) {
      t.Error("name",
              fmt::format("expected a name of letters, digits, '_' or '-' (not leading '-'), "
                          "1 to {} characters, got {}",
                          kMaxNameLength, QuoteInput(p.name)));
    } else if (!names.insert(p.name).second) {
      t.Error("name", fmt::format("duplicate profile name {}", QuoteInput(p.name)));
    }
  }
  t.RequiredNumber("probability", &p.probability, Range::Closed(0, 1));
  // speedFactor is written as normc(mean, dev, 0.2, 2): the mean inside the clip.
  t.Number("speed_factor_mean", &p.speed_factor_mean, Range::Closed(0.2, 2));
  t.Number("speed_factor_dev", &p.speed_factor_dev, Range::Closed(0, 1));
  t.Number("tau_s", &p.tau_s, Range::Closed(0.05, 10));
  t.Number("min_gap_m", &p.min_gap_m, Range::Closed(0, 20));
  t.Number("accel_mps2", &p.accel_mps2, Range::Closed(0.1, 10));
  t.Number("decel_mps2", &p.decel_mps2, Range::Closed(0.5, 15));
  t.Number("sigma", &p.sigma, Range::Closed(0, 1));
  t.Number("lc_speed_gain", &p.lc_speed_gain, Range::Closed(0, 100));
  t.Number("lc_keep_right", &p.lc_keep_right, Range::Closed(0, 100));
  t.Number("lc_cooperative", &p.lc_cooperative, Range::Closed(0, 1));
  t.Number("lc_assertive", &p.lc_assertive, Range::OpenClosed(0, 100));
  return p;
}

}  // namespace

void ReadFleet(TableReader r, FleetSpec* f) {
  if (r.Has("classes")) {
    f->classes.clear();
    std::size_t count = 0;
    std::set<acoustics::Category> seen;
    const auto one = [&](TableReader& t, int) { f->classes.push_back(ReadVehicleClass(t, seen)); };
    if (r.Tables("classes", one, &count) && count == 0)
      r.Error("classes", "expected at least one [[fleet.classes]] table");
  } else {
    f->classes = traffic::PaperClasses();
  }
  if (r.Has("profiles")) {
    f->profiles.clear();
    std::size_t count = 0;
    std::set<std::string> names;
    double sum = 0;
    const auto one = [&](TableReader& t, int) {
      f->profiles.push_back(ReadDriverProfile(t, names));
      sum += f->profiles.back().probability;
    };
    if (r.Tables("profiles", one, &count)) {
      if (count == 0) {
        r.Error("profiles", "expected at least one [[fleet.profiles]] table");
      } else if (std::fabs(sum - 1.0) > 1e-9) {
        r.Error("profiles",
                fmt::format("probabilities must sum to 1 (within 1e-9), got {:.12g}", sum));
      }
    }
  } else {
    f->profiles = traffic::PaperProfiles();
  }
  // docs/simulation.md §Driver compliance.
  TableReader c = r.Sub("compliance");
  c.Number("share_pct", &f->compliance.share_pct, Range::Closed(0, 100));
  c.Number("excess_pct", &f->compliance.excess_pct, Range::Closed(0, 100));
  c.Finish();
  if (!f->compliance.is_default()) {
    for (std::size_t i = 0; i < f->profiles.size(); ++i) {
      if (f->profiles[i].name.size() + 3 > kMaxNameLength) {
        c.Error("share_pct", fmt::format("fleet.profiles[{}].name: at most {} characters with "
                                         "compliance (its non-compliant twin is <name>_nc)",
                                         i, kMaxNameLength - 3));
      }
    }
  }
  r.Finish();
}

}  // namespace noisevsl::config::readers
