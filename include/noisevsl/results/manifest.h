// The run manifest DIR/manifest.tsv (docs/cluster.md, docs/outputs.md): one row per run of
// an experiment (or of every point of a sweep), so that any scheduler that maps an integer
// index to a task (Slurm job arrays, GNU parallel, Kubernetes Indexed Jobs, HTCondor) runs
// row N with `noisevsl run --manifest DIR/manifest.tsv --index N`. Written by `noisevsl plan`.
//
// Text format (tab-separated, LF line ends, UTF-8):
//   # noisevsl manifest 1
//   # config_base<TAB><absolute folder relative paths of the configuration resolve against, or
//   empty> index<TAB>scenario<TAB>seed<TAB>sweep_point<TAB>run_dir<TAB>waits_for<TAB>config_hash
//   0<TAB>S1<TAB>1<TAB><TAB>runs/S1_seed1<TAB><TAB>47c9f6bec3364a78
//   ...
//   4<TAB>S2<TAB>1<TAB><TAB>runs/S2_seed1<TAB>0,1<TAB>47c9f6bec3364a78
// index: 0, 1, 2, ... in file order. sweep_point: empty for a plain experiment, else a safe
// name (the coming `noisevsl sweep`, issue #14). run_dir: relative to DIR, "<folder>runs/
// <scenario>_seed<seed>" where <folder> is "" (the experiment folder is DIR) or a relative
// path ending in '/' (a sweep point's folder below DIR); never absolute, never "..".
// waits_for: the indices (ascending, each below this row's index) of the rows that must be
// complete before this one may start (a controller scenario under calibrate = "baseline"
// waits for the calibration scenario's runs, and for the calibration computed from them).
//
// The manifest is untrusted input: ParseManifest is bounded (kMaxManifestBytes,
// kMaxManifestRows, kMaxManifestLineBytes), confines every path to DIR and names
// "file:line" with escaped text in every error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl::results {

inline constexpr std::size_t kMaxManifestBytes = std::size_t{64} << 20;  // 64 MiB
inline constexpr std::size_t kMaxManifestRows = 1000000;
inline constexpr std::size_t kMaxManifestLineBytes = 8192;
inline constexpr std::uint32_t kMaxManifestSeed = 2147483647;  // SUMO's --seed is a C int
inline constexpr const char* kManifestMagic = "# noisevsl manifest 1";

struct ManifestRow {
  std::size_t index = 0;
  std::string scenario;
  std::uint32_t seed = 0;
  std::string sweep_point;             // "" for a plain experiment
  std::string run_dir;                 // relative to DIR: "runs/S1_seed1"
  std::vector<std::size_t> waits_for;  // indices of earlier rows
  std::string config_hash;             // 16 hex digits: the configuration of the row's folder

  // The row's experiment folder relative to DIR: "" or "points/p03/" (run_dir without its
  // trailing "runs/<scenario>_seed<seed>").
  [[nodiscard]] std::string Folder() const;
};

struct Manifest {
  std::string config_base;  // absolute, or "" (the embedded configuration)
  std::vector<ManifestRow> rows;
};

// The manifest text, deterministic. The rows' index fields must be 0, 1, 2, ...
std::string ManifestTsv(const Manifest& manifest);
// Reads manifest text; `name` ("DIR/manifest.tsv") prefixes every error:
// "DIR/manifest.tsv:7: waits_for: row 9 is not an earlier row".
Result<Manifest> ParseManifest(std::string_view text, const std::string& name);

// "0-3,5,7-9" for ascending indices (a Slurm --array list).
std::string IndexRanges(const std::vector<std::size_t>& ascending);

}  // namespace noisevsl::results
