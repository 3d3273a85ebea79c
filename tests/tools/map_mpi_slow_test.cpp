// `mpirun -np 2 rfekit map build` (docs/map.md): two ranks split the nodes (node % 2), rank 0
// gathers them and writes the same numbers as a serial build; a binary built without MPI refuses
// with a clear message. Skipped only when mpirun is absent. (A slow suite: OpenMPI under the
// sanitizers reports its own allocations.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "tests/support/map_files.h"
#include "tests/support/run_command.h"
#include "tools/io/map_file.h"

namespace rfekit::cli {
namespace {

using ::testing::HasSubstr;
using rfekit::testing::RunRfekit;
using rfekit::testing::RunShell;

TEST(MapMpi, TwoRanksWriteTheSameNumbersAsOneProcess) {
  if (RunShell("command -v mpirun").exit_code != 0) GTEST_SKIP() << "mpirun is not installed";
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_map_mpi_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string args = "map build --axis load.mass=8000,10000,12000 --axis "
                           "deck.heave_amplitude=0.5,1 --boom rigid --max-evaluations 30 --quiet "
                           "--threads 1 --out ";
  const auto serial = RunRfekit(args + (dir / "serial.h5").string());
  ASSERT_EQ(serial.exit_code, 0) << serial.output;
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  const auto mpi = RunShell("mpirun --oversubscribe" + root + " -np 2 '" + RFEKIT_BINARY + "' " +
                            args + (dir / "mpi.h5").string());
  if (mpi.output.find("built without MPI") != std::string::npos) {
    // A build without MPI (-DRFEKIT_WITH_MPI=OFF or no libopenmpi-dev) must refuse clearly.
    EXPECT_EQ(mpi.exit_code, 2) << mpi.output;
    EXPECT_THAT(mpi.output, HasSubstr("install libopenmpi-dev and rebuild"));
    return;
  }
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  EXPECT_THAT(mpi.output, HasSubstr("on 2 rank(s)"));
  rfekit::testing::ExpectSameMap(io::ReadMapFile(dir / "serial.h5"), io::ReadMapFile(dir / "mpi.h5"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::cli
