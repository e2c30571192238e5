// hrl log show|convert, and `hrl eval --log-proto` (the robot-log writer).
#include <fmt/format.h>

#include <filesystem>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/rollout.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "logs/log_kind.h"
#include "logs/mocap.h"
#include "logs/robot_log.h"

namespace hrlq::logs {
namespace {

void AddFormatFlags(CLI::App* sub, MocapFlags* f) {
  sub->add_option("--mocap-kind", f->kind, "mocap CSV kind if the file does not declare it: markers|rigid_body");
  sub->add_option("--mocap-units", f->units, "mocap length unit if the file does not declare it: m|mm");
  sub->add_option("--mocap-up", f->up, "mocap up axis if the file does not declare it: y|z");
  sub->add_option("--mocap-quaternion", f->quaternion, "rigid-body quaternion order if undeclared: wxyz|xyzw");
  sub->add_option("--layout", f->layout, "marker layout (YAML): checks marker ids, counts frames with too few");
}

void RegisterLog(CLI::App& app) {
  auto* log = app.add_subcommand("log", "Robot logs (MinitaurEpisode protobuf) and motion-capture CSVs");
  log->require_subcommand(1);
  {
    auto* sub = log->add_subcommand("show", "What a log holds: kind, steps, valid steps, duration, rate, gaps");
    auto file = std::make_shared<std::string>();
    auto flags = std::make_shared<MocapFlags>();
    sub->add_option("LOG", *file, "robot log or mocap CSV")->required()->check(CLI::ExistingFile);
    AddFormatFlags(sub, flags.get());
    cli::AddRunner(sub, [file, flags] {
      const AnyLog l = ReadAnyLog(*file, *flags);
      if (l.robot) fmt::print("{}", FormatSummary(Summarise(*l.robot), *file));
      if (l.mocap) fmt::print("{}", FormatSummary(Summarise(*l.mocap, l.layout ? &*l.layout : nullptr), *l.mocap));
      return 0;
    });
  }
  {
    auto* sub = log->add_subcommand("convert", "Write a log as a CSV with a header (pandas, a spreadsheet)");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto flags = std::make_shared<MocapFlags>();
    sub->add_option("LOG", *file, "robot log or mocap CSV")->required()->check(CLI::ExistingFile);
    sub->add_option("--out", *out, "CSV to write")->required()->check(hrlq::cli::OutputFileCheck());
    AddFormatFlags(sub, flags.get());
    cli::AddRunner(sub, [file, out, flags] {
      const AnyLog l = ReadAnyLog(*file, *flags);
      AtomicOutputFile f(*out);
      if (l.robot) WriteRobotLogCsv(*l.robot, f.stream());
      if (l.mocap) WriteMocapFramesCsv(*l.mocap, f.stream());
      f.Commit();
      fmt::print("wrote {}\n", *out);
      return 0;
    });
  }
}

void WriteEvalLog(const cli::EpisodeOutput& e, const std::string& path) {
  WriteRobotLog(RobotLogFromTrajectory(e.result.trajectory), path);
}

const cli::CommandRegistrar kReg{"log", &RegisterLog};
const cli::EpisodeWriterRegistrar kEvalLog{
    "--log-proto", "robot log (MinitaurEpisode protobuf) of the episode, as the public environment writes",
    &WriteEvalLog};

}  // namespace
}  // namespace hrlq::logs
