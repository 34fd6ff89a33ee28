// The LAMMPS layer profiles (dem/lammps_import.hpp read_lammps_profiles): the fix ave/chunk file
// format, a continuation's file replacing the steps it re-ran, a half-written last output left
// out, and malformed files refused naming the file and line. No LAMMPS needed: the files are
// written here in the format LAMMPS 29 Sep 2021 writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "granrt/dem/lammps_import.hpp"
#include "granrt/errors.hpp"

namespace fs = std::filesystem;

namespace {

class LammpsProfilesFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("granrt_lammps_profiles_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  // One output of a 2-layer profile: counts a, b; vy = step * 1e-6 (so a row says which file wrote it).
  static std::string block(long long step, int a, int b, double vy_offset = 0.0) {
    const double vy = static_cast<double>(step) * 1e-6 + vy_offset;
    return std::to_string(step) + " 2 " + std::to_string(a + b) + "\n  1 0.003 " + std::to_string(a) + " 1e6 0.1 " +
           std::to_string(vy) + " 0\n  2 0.009 " + std::to_string(b) + " 2e6 0.2 " + std::to_string(vy) + " 0\n";
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  static constexpr const char* kHeader =
      "# Chunk-averaged data for fix granrt_profiles_small and group small\n# Timestep Number-of-chunks Total-count\n"
      "# Chunk Coord1 Ncount density/number vx vy vz\n";
  fs::path dir;
};

TEST_F(LammpsProfilesFile, ReadsEveryOutputAndLayer) {
  write("profiles.small.granrt", std::string(kHeader) + block(0, 5, 3) + block(1000, 4, 4));
  const auto p = granrt::dem::read_lammps_profiles(dir.string(), "small", 2e-6);
  ASSERT_EQ(p.t.size(), 2u);
  ASSERT_EQ(p.z.size(), 2u);
  EXPECT_DOUBLE_EQ(p.t[1], 1000 * 2e-6);
  EXPECT_DOUBLE_EQ(p.z[1], 0.009);
  EXPECT_EQ(p.count, (std::vector<double>{5, 3, 4, 4}));
  EXPECT_DOUBLE_EQ(p.number_density[1], 2e6);
  EXPECT_DOUBLE_EQ(p.vx[2], 0.1);
  EXPECT_DOUBLE_EQ(p.vy[2], 1000 * 1e-6);
  EXPECT_TRUE(granrt::dem::read_lammps_profiles(dir.string(), "large", 2e-6).t.empty());  // no file: none
}

// The run wrote steps 0-3000 and was killed in the middle of step 3000; the continuation from the
// restart at step 2000 re-ran 2000 and 3000 and went on to 4000: its rows replace the run's, the
// half-written output is gone.
TEST_F(LammpsProfilesFile, AContinuationReplacesTheStepsItReranAndAHalfOutputIsLeftOut) {
  const std::string cut = block(3000, 9, 9);
  write("profiles.small.granrt", std::string(kHeader) + block(0, 1, 1) + block(1000, 2, 2) + block(2000, 3, 3) +
                                     cut.substr(0, cut.size() - 10));
  write("profiles.small.granrt.from2000", std::string(kHeader) + block(2000, 3, 3, 0.5) + block(3000, 4, 4, 0.5) +
                                              block(4000, 5, 5, 0.5));
  const auto p = granrt::dem::read_lammps_profiles(dir.string(), "small", 1.0);
  ASSERT_EQ(p.t, (std::vector<double>{0, 1000, 2000, 3000, 4000}));
  EXPECT_DOUBLE_EQ(p.vy[2 * 2], 2000 * 1e-6 + 0.5);  // step 2000: the continuation's
  EXPECT_DOUBLE_EQ(p.vy[1 * 2], 1000 * 1e-6);        // step 1000: the run's
  EXPECT_EQ(p.count[3 * 2], 4);                       // step 3000: the continuation's, not the cut one
}

TEST_F(LammpsProfilesFile, MalformedFilesAreRefusedNamingFileAndLine) {
  write("profiles.small.granrt", std::string(kHeader) + block(0, 1, 1) + "1000 2 2\n  1 0.003 x 1e6 0.1 0 0\n  2 0.009 1 1e6 0.1 0 0\n");
  try {
    granrt::dem::read_lammps_profiles(dir.string(), "small", 1.0);
    ADD_FAILURE() << "a bad layer line was accepted";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("profiles.small.granrt' line 8"), std::string::npos) << e.what();
  }
  write("profiles.small.granrt", std::string(kHeader) + block(0, 1, 1) + "1000 3 3\n  1 0.003 1 1e6 0.1 0 0\n  2 0.009 1 1e6 0.1 0 0\n  3 0.015 1 1e6 0.1 0 0\n");
  try {
    granrt::dem::read_lammps_profiles(dir.string(), "small", 1.0);
    ADD_FAILURE() << "a changed layer count was accepted";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("layer count changed"), std::string::npos) << e.what();
  }
  write("profiles.small.granrt.fromX", "");
  EXPECT_THROW(granrt::dem::read_lammps_profiles(dir.string(), "small", 1.0), granrt::InputError);
}

}  // namespace
