#pragma once
// ARS checkpoints: the options and state of a run as JSON, written
// atomically. Doubles round-trip exactly (shortest representation that reads
// back to the same bits; non-finite values as the strings "inf", "-inf",
// "nan"), so training resumed from a checkpoint is bit-identical to an
// uninterrupted run.
//
// File layout:
//   {"format": "hrlq-ars-checkpoint", "format_version": 1,
//    "options": {"version": "V2", "step_size": 0.02, ...},
//    "state": {"params": [...], "obs_stats": {"count": n, "mean": [...], "m2": [...]},
//              "iteration": 12, "env_steps": ..., "episodes": ...,
//              "eval_env_steps": ..., "eval_episodes": ...}}
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "learn/ars.h"

namespace hrlq {

struct ArsCheckpoint {
  ArsOptions options;  // the options the run was started with (provenance)
  ArsState state;
};

nlohmann::json ArsOptionsToJson(const ArsOptions& options);
nlohmann::json ArsStateToJson(const ArsState& state);
// Throw InputError(source, 0, "<field path>", problem) on a missing or
// malformed field. Options read back are validated (IsValid).
ArsOptions ArsOptionsFromJson(const nlohmann::json& j, const std::string& source);
ArsState ArsStateFromJson(const nlohmann::json& j, const std::string& source);

// Writes atomically (temporary file + rename); throws std::runtime_error on
// I/O failure. Under MPI call it on the root only.
void SaveArsCheckpoint(const std::filesystem::path& path, const ArsCheckpoint& checkpoint);
// Throws InputError naming the file on unreadable, malformed or foreign files.
ArsCheckpoint LoadArsCheckpoint(const std::filesystem::path& path);

}  // namespace hrlq
