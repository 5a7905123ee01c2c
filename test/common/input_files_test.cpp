// Issue 15 item 2: one reader for every input file (regular files only, size
// limits), and duplicate YAML keys rejected by every YAML loader.
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "vertebra/common/limits.h"
#include "vertebra/common/read_file.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/io/trajectory_csv.h"
#include "vertebra/terrain/height_map.h"

namespace vertebra {
namespace {

std::string Temp(const std::string& name) { return ::testing::TempDir() + "input_files_" + name; }

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = Temp(name);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

bool Contains(const Status& s, const std::string& text) { return s.message().find(text) != std::string::npos; }

TEST(ReadRegularFile, ReadsARegularFile) {
  const std::string path = WriteText("small.txt", "hello\n");
  std::string text;
  ASSERT_TRUE(ReadRegularFile(path, 100, "test file", &text).ok());
  EXPECT_EQ(text, "hello\n");
}

TEST(ReadRegularFile, RefusesDevicesDirectoriesAndFifos) {
  std::string text;
  Status s = ReadRegularFile("/dev/zero", 1 << 20, "URDF", &text);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "URDF '/dev/zero': not a regular file (a character device)");
  s = ReadRegularFile("/dev/urandom", 1 << 20, "height map", &text);
  EXPECT_TRUE(Contains(s, "height map '/dev/urandom': not a regular file")) << s.message();
  s = ReadRegularFile(::testing::TempDir(), 1 << 20, "role file", &text);
  EXPECT_TRUE(Contains(s, "not a regular file (a directory)")) << s.message();
  // A FIFO with no writer: refused at once (open would block forever).
  const std::string fifo = Temp("fifo");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  s = ReadRegularFile(fifo, 1 << 20, "problem file", &text);
  EXPECT_TRUE(Contains(s, "not a regular file (a FIFO)")) << s.message();
  ::unlink(fifo.c_str());
  s = ReadRegularFile(Temp("does_not_exist"), 1 << 20, "plan file", &text);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_TRUE(Contains(s, "cannot be opened")) << s.message();
}

TEST(ReadRegularFile, RefusesFilesAboveTheLimitWithoutReadingThem) {
  const std::string path = WriteText("big.txt", std::string(2048, 'x'));
  std::string text = "untouched";
  Status s = ReadRegularFile(path, 1024, "gaits file", &text);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s, "2048 bytes, larger than the limit of 1024 bytes")) << s.message();
  s = ReadRegularFile(path, 2048, "gaits file", &text);
  EXPECT_TRUE(s.ok()) << s.message();
}

// Every file loader goes through the reader: /dev/zero is refused by name.
TEST(ReadRegularFile, EveryLoaderRefusesADevice) {
  ProblemConfig c;
  EXPECT_TRUE(Contains(LoadProblemFile("/dev/zero", &c), "problem file '/dev/zero': not a regular file"));
  EXPECT_TRUE(Contains(GaitLibrary::LoadFile("/dev/zero").status(), "gaits file '/dev/zero'"));
  EXPECT_TRUE(Contains(HeightMapTerrain::LoadFile("/dev/urandom").status(), "height map '/dev/urandom'"));
  EXPECT_TRUE(Contains(LoadRobotFromRoleFile("/dev/zero").status(), "role file '/dev/zero'"));
  EXPECT_TRUE(Contains(ReadPlanJson("/dev/zero", nullptr).status(), "plan file '/dev/zero'"));
  EXPECT_TRUE(Contains(ReadCsv("/dev/zero").status(), "trajectory CSV '/dev/zero'"));
}

TEST(DuplicateYamlKeys, AreErrorsInEveryYamlLoader) {
  ProblemConfig c;
  Status s = LoadProblemFile(WriteText("dup.yaml", "gait: trot\nduration: 2\ngait: bound\n"), &c);
  EXPECT_TRUE(Contains(s, "field 'gait': key given twice")) << s.message();
  s = LoadProblemFile(WriteText("dup2.yaml", "bounds:\n  roll_max: 0.4\n  roll_max: 0.3\n"), &c);
  EXPECT_TRUE(Contains(s, "field 'bounds.roll_max': key given twice")) << s.message();
  s = GaitLibrary::ParseYaml("initial_stance: 0.2\ninitial_stance: 0.3\n", "g.yaml").status();
  EXPECT_TRUE(Contains(s, "g.yaml: field 'initial_stance': key given twice")) << s.message();
  s = HeightMapTerrain::ParseYaml("origin: [0, 0]\nresolution: 0.1\nresolution: 0.2\nheights: [[0, 0], [0, 0]]\n",
                                  "h.yaml")
          .status();
  EXPECT_TRUE(Contains(s, "h.yaml: field 'resolution': key given twice")) << s.message();
  const std::string role = WriteText("dup_role.yaml", "urdf: a.urdf\nbase_link: body\nbase_link: trunk\n");
  s = LoadRobotFromRoleFile(role).status();
  EXPECT_TRUE(Contains(s, "field 'base_link': key given twice")) << s.message();
}

TEST(DuplicateYamlKeys, AliasBombIsRefused) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  ProblemConfig c;
  const Status s = LoadProblemFile(WriteText("bomb.yaml", text), &c);
  EXPECT_TRUE(Contains(s, "too many nodes")) << s.message();
}

}  // namespace
}  // namespace vertebra
