#pragma once
// Every DeriveSeed tag of the project, in one table (core/random.h): the
// first element of a sub-stream's path, DeriveSeed(root, {tag, ...}). A tag
// is unique among the streams of one root seed; streams of different roots
// (a run's ars.seed, a sweep's --seed, an emulation's seed) may reuse small
// numbers. The values are part of every stored result: changing one changes
// the numbers of every run that draws from it.
#include <cstdint>

namespace hrlq::seed_tags {

// A training run's root seed (ars.seed).
inline constexpr uint64_t kArsDirection = 1;                       // ARS's perturbation k of an iteration
inline constexpr uint64_t kArsPairEpisode = 2;                     // the episodes of direction k's +/- pair
inline constexpr uint64_t kArsEvalEpisode = 3;                     // evaluation episode k of an iteration
inline constexpr uint64_t kHighLevelInit = 0x484c494e4954ULL;      // "HLINIT": random initial high level
inline constexpr uint64_t kLowLevelCommandInit = 0x4c4c434d44ULL;  // "LLCMD": random initial command map

// An expert pre-training episode's seed.
inline constexpr uint64_t kSteeringCommand = 0x5354454552ULL;  // "STEER": the episode's steering commands

// hrl latent sweep --seed.
inline constexpr uint64_t kSweepCube = 1;   // the random samples of the latent cube
inline constexpr uint64_t kSweepNoise = 2;  // sensor noise of sample c's start s

// The steering-authority probe's --seed.
inline constexpr uint64_t kSteeringRandomSample = 1;  // candidate j of the random search
inline constexpr uint64_t kSteeringRefine = 2;        // candidate j of a refinement round

// hrl emulate-hardware --seed.
inline constexpr uint64_t kEmulatorEpisode = 1;  // the simulated episode's sensor noise
inline constexpr uint64_t kEmulatorLog = 2;      // the log's drift, dropouts and capture noise

}  // namespace hrlq::seed_tags
