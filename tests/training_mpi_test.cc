// A real locomotion training run over MPI ranks (run with mpirun -n 2): the
// progress CSV and the policy equal, bit for bit, those of the same run in one
// process with threads, computed by each rank itself.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "learn/executor.h"
#include "learn/training_run.h"
#include "progress_csv.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using hrlq::testing::ProgressWithoutWallClock;

TEST(TrainingMpi, RanksGiveTheSameRunAsOneProcess) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run with mpirun -n 2";
  TrainingConfig c;
  c.name = "mpi";
  c.method = PolicyMethod::kLatent;
  c.latent_dim = 2;
  c.path = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";
  c.episode_time_limit_s = 0.3;
  c.ars.num_directions = 3;  // 6 episodes over 2 ranks
  c.ars.top_directions = 2;
  c.max_iterations = 3;
  c.checkpoint_every = 1;
  // A directory shared by the ranks (same host), chosen by rank 0.
  std::string dir = (fs::temp_directory_path() / ("hrlq_mpi_" + std::to_string(::getpid()))).string();
  int len = static_cast<int>(dir.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
  dir.resize(len);
  MPI_Bcast(dir.data(), len, MPI_CHAR, 0, MPI_COMM_WORLD);
  RunOptions q;
  q.quiet = true;
  auto mpi = MakeExecutor(1);
  ASSERT_FALSE(mpi->Describe().find("MPI") == std::string::npos) << mpi->Describe();
  RunTraining(c, fs::path(dir) / "mpi", *mpi, q);
  // Each rank also runs the single-process version into its own folder.
  ThreadExecutor local(2);
  RunTraining(c, fs::path(dir) / ("local" + std::to_string(rank)), local, q);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    for (int r = 0; r < size; ++r) {
      const fs::path l = fs::path(dir) / ("local" + std::to_string(r));
      EXPECT_EQ(ProgressWithoutWallClock(fs::path(dir) / "mpi/progress.csv"),
                ProgressWithoutWallClock(l / "progress.csv"));
      EXPECT_EQ(Read(fs::path(dir) / "mpi/policy.json"), Read(l / "policy.json"));
      EXPECT_EQ(Read(fs::path(dir) / "mpi/checkpoint.json"), Read(l / "checkpoint.json"));
    }
    EXPECT_GT(Read(fs::path(dir) / "mpi/progress.csv").size(), 100u);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) fs::remove_all(dir);
}

}  // namespace
}  // namespace hrlq

int main(int argc, char** argv) {
  hrlq::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (mpi.rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
