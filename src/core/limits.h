#pragma once
// Ranges shared by a flag and the file fields that hold the same quantity, so
// that a number typed on the command line and one read from a file are held
// to the same bound (cli/flag_checks.h checks the flags, the readers the
// fields, both with FiniteInRange).

namespace hrlq {

// The longest episode or simulated run, s: `hrl eval --time-limit`, `hrl sim
// --duration`, `emulate-hardware --time-limit`, sysid's windows, a path's
// time_limit_s, a training config's episode limits, the times of a robot
// log's steps (since the robot's reset).
inline constexpr double kMaxEpisodeS = 3600.0;

// Output paths (every output flag, a batch's run folders): each component
// at most kMaxOutputNameBytes, so that the project's staging folders
// (".<name>.staging.<host>.<pid>"), locks (".<name>.hrl.lock") and
// temporaries beside it still fit the file system's 255-byte names; the
// whole at most kMaxOutputPathBytes, leaving room under PATH_MAX (4,096) for
// the files written inside an output folder.
inline constexpr int kMaxOutputNameBytes = 160;
inline constexpr int kMaxOutputPathBytes = 3800;

}  // namespace hrlq
