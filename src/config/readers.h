// The readers of the configuration's sections, one file per section (read_*.cc), and what
// they share: the parameter types of the layers that own them, the accepted ranges, and the
// helpers of more than one section. Internal to the config layer (scenario.cc composes them
// in ParseScenario). docs/configuration.md.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "config/toml_reader.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/problems.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::config::readers {

// The sections' parameter types, owned by their layers.
using acoustics::AcousticsSpec;
using control::ControlSpec;
using control::PeriodSpec;
using control::StageSpec;
using control::TargetCalibration;
using control::TargetSpec;
using demand::DayGroup;
using demand::DemandSpec;
using demand::FlaggedPolicy;
using traffic::DriverProfile;
using traffic::FleetSpec;
using traffic::LimitGroup;
using traffic::VehicleClassSpec;

using internal::ErrorList;
using internal::KeyText;
using internal::Range;
using internal::TableReader;

// Ranges (docs/configuration.md gives each with its reason). Rule: every value accepted
// here runs (SUMO, the run loop, the live controller, the emission model), or it is
// rejected here naming the key and the range.
// Speed limits: the control layer's range (control/params.h: below 5 km/h a standstill).
inline const Range kSpeedRange = Range::Closed(control::kMinLimitKmh, control::kMaxLimitKmh);
// SUMO's smallest step is 1 ms and its clock counts whole milliseconds
// (sim/sumo_simulator.cc rounds the step to 1 ms): steps are multiples of 1 ms up to 1 s.
inline constexpr double kStepQuantumS = 0.001;
inline const Range kStepRange = Range::Closed(kStepQuantumS, 1);
// Control and estimator windows: at least 1 s (a live stream that jumps 7 days ahead
// decides every interval in between: ≤ 604800 decisions), at most a day.
inline const Range kControlSecondsRange = Range::Closed(1, 86400);
// The receiver: Eq. 5 levels are meaningful up to 10 km (beyond, double energies of a
// whole road underflow and every level is null).
inline constexpr double kMaxReceiverOffsetM = 10000;
inline const Range kReceiverHeightRange = Range::Closed(0, 1000);
inline const Range kSourceHeightRange = Range::Closed(0, 10);
// Samples at most one hour apart; the sliding Leq window at most one day.
inline const Range kSampleIntervalRange = Range::OpenClosed(0, 3600);
inline const Range kLeqWindowRange = Range::OpenClosed(0, 86400);
// Corridor sections longer than the longest vehicle (30 m), at most 100 km each.
inline const Range kSectionRange = Range::Closed(50, 100000);
// Period names that would collide with fixed keys next to them in run.json ("24h" is the
// whole-day column, "samples" the sample count).
inline constexpr std::array<std::string_view, 2> kReservedPeriodNames = {"24h", "samples"};
// A BASt hourly file of one station and year is about 3 MB.
inline constexpr std::uintmax_t kMaxBastFileBytes = std::uintmax_t{256} << 20;
inline constexpr std::array<std::string_view, 8> kBastClasses = {"Pkw", "Lfw", "PmA", "Mot",
                                                                 "Bus", "LoA", "Lzg", "Son"};
inline constexpr std::array<std::string_view, 6> kClassTargets = {"1",  "2",  "3",
                                                                  "4a", "4b", "share"};
inline constexpr std::array<std::string_view, 18> kRoadVClasses = {
    "passenger", "private", "taxi",       "bus",   "coach",    "delivery",
    "truck",     "trailer", "motorcycle", "moped", "evehicle", "emergency",
    "authority", "army",    "vip",        "hov",   "custom1",  "custom2"};

// ---- Shared helpers ------------------------------------------------------------------

// The paper's three scenarios (S1 static 100/80, S2 the controller, S3 static 60/60).
std::vector<ScenarioSpec> PaperScenarios();

// Adds an error if `name` is not a safe name (common/text.h): it becomes a folder name,
// an XML id or plot text.
void CheckName(TableReader& t, std::string_view key, const std::string& name);

// True if `k_value` is a whole multiple (≥ 1) of `unit` (common/time_grid.h: the run
// loop's rule and tolerance).
bool WholeMultiple(double k_value, double unit);

// A CNOSSOS-EU road surface: "DEF" or "NL01".."NL14" (acoustics/coefficients).
bool ValidSurface(std::string_view s);

// A calendar date "YYYY-MM-DD" (leap years counted).
bool ValidDate(std::string_view d);

// A CNOSSOS category given as "1".."4b" (or the integers 1, 2, 3).
std::optional<acoustics::Category> ReadCategory(const toml::node& n);

// Adds a layer's problems (keys relative to the section `r` reads) to the error list, with
// the line of the array element's table (Problem::element, `element_lines`) or of the key.
// A problem on a key in `reported` (or inside a reported element "stages[3]") is dropped:
// the reader already reported that key (wrong type, missing) and left a placeholder value.
void AddProblems(const TableReader& r, const Problems& problems,
                 const std::vector<int>& element_lines, const std::set<std::string>& reported);

// The elements of an array of tables `key` that are not tables (the reader reported them:
// "expected a table"), as "key[i]", and their count; `lines` gets one line per element.
std::size_t ArrayElements(const TableReader& r, std::string_view key, std::vector<int>* lines,
                          std::set<std::string>* reported);

// ---- One reader per section: each reads its table into its layer's parameters, reports
// every problem at its key path and finishes the table (unknown keys are errors) ----------

// [acoustics] with [acoustics.propagation] (read_acoustics.cc).
void ReadAcoustics(TableReader r, AcousticsSpec* a);

// [control]: interval, window, stages, groups, target and periods, outage, actuation
// (read_control.cc).
void ReadControl(TableReader r, ControlSpec* c);

// [corridor] (read_evaluation.cc).
void ReadCorridor(TableReader r, CorridorSpec* c);

// [network]: kind, sections, ramps, gantries, net_file, route (read_network.cc); the
// network layer's checks between them (network::ValidateNetwork).
void ReadNetwork(TableReader r, network::NetworkSpec* n);

// The road beside which the receivers stand, as [corridor] describes it: the corridor
// itself, or a road's first gantry (its most lanes over the sections, its E2 length) for the
// receivers' checks.
CorridorSpec ReceiverRoad(const Scenario& s);

// [demand] with [demand.station]; the data files it names read through env and checked now
// (read_demand.cc).
void ReadDemand(TableReader r, DemandSpec* d, const std::string& base_dir, Env* env);

// [fleet]: classes, profiles, compliance (read_fleet.cc).
void ReadFleet(TableReader r, FleetSpec* f);

// [evaluation] with its receivers and indicators, against the corridor (read_evaluation.cc).
void ReadEvaluation(TableReader r, EvaluationSpec* e, const CorridorSpec& corridor);

// The time grid the run loop (run/run_loop.cc) and SUMO need, checked once every
// key is valid on its own: SUMO counts whole milliseconds, the loop whole steps, samples
// and control intervals fall on steps, the Leq window on samples, and the evaluated span
// holds at least one control interval and one Leq window.
void CheckTimeGrid(const Scenario& s, const toml::table& root, ErrorList* errors);

// [[scenarios]] (static, controller, schedule, traffic) (read_control.cc).
void ReadScenarios(TableReader& r, std::vector<ScenarioSpec>* out);

// [demand.stations] resolved (stations.cc): the road's count points from the stations and
// the ramps' shares from their counts. After CrossChecks, with no error so far.
void ResolveStations(Scenario& s, TableReader& root, Env* env);

// The rules across sections, once every section is read (cross_checks.cc).
void CrossChecks(const Scenario& s, TableReader& root, ErrorList* errors);

}  // namespace noisevsl::config::readers
