// Input files: only regular files, size caps, bounded nesting, one YAML document with
// unique keys; every rejection an InputError that names the file.
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/csv_table.hpp"
#include "core/input_file.hpp"
#include "models/model.hpp"

namespace trotlab {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trotlab_input_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  /// The message of the InputError that f throws ("" if none).
  template <class F>
  static std::string errorOf(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(InputFiles, OnlyRegularFilesAreRead) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO nobody writes would block forever; /dev/zero would never end.
  EXPECT_NE(errorOf([&] { readInputFile(fifo, "--config", 1000); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readInputFile("/dev/zero", "--robot", 1000); }).find("not a regular"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readInputFile(dir_, "--config", 1000); }).find("a directory"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readInputFile(dir_ / "none", "--config", 1000); }).find("cannot read"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { Model::load("/dev/zero"); }), "");
  EXPECT_NE(errorOf([&] { Model::load(fifo.string()); }), "");
}

TEST_F(InputFiles, SizeCapHolds) {
  const fs::path p = write("big.yaml", std::string(2000, '#'));
  EXPECT_EQ(readInputFile(p, "--config", 2000).size(), 2000u);
  const std::string e = errorOf([&] { readInputFile(p, "--config", 1999); });
  EXPECT_NE(e.find("allowed"), std::string::npos) << e;
  EXPECT_NE(e.find("big.yaml"), std::string::npos) << e;
}

TEST_F(InputFiles, DeepXmlIsRejectedBeforeTheParserRecurses) {
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  EXPECT_NE(errorOf([&] { checkXmlNesting(deep, "x.urdf"); }).find("nest deeper"),
            std::string::npos);
  const fs::path p = write("deep.urdf", "<robot name=\"r\">" + deep + "</robot>");
  EXPECT_NE(errorOf([&] { Model::load(p.string()); }).find("nest deeper"), std::string::npos);
  // Comments, attributes with '>' and self-closing tags do not count.
  std::string ok = "<?xml version=\"1.0\"?><!-- <a><a><a> --><robot name=\"a>b\">";
  for (int i = 0; i < 10; ++i) ok += "<link name=\"l\"/><b>";
  for (int i = 0; i < 10; ++i) ok += "</b>";
  ok += "</robot>";
  EXPECT_EQ(errorOf([&] { checkXmlNesting(ok, "x", 11); }), "");
  EXPECT_NE(errorOf([&] { checkXmlNesting(ok, "x", 10); }), "");
}

TEST_F(InputFiles, YamlMustBeOneDocumentWithUniqueKeysAndBoundedNesting) {
  EXPECT_EQ(loadYamlFile(write("ok.yaml", "a: 1\nb: {c: [1, 2]}\n"), "--config")["a"].as<int>(), 1);
  EXPECT_NE(errorOf([&] { loadYamlFile(write("two.yaml", "a: 1\n---\nb: 2\n"), "--config"); })
                .find("second YAML document"),
            std::string::npos);
  const std::string dup =
      errorOf([&] { loadYamlFile(write("dup.yaml", "mpc:\n  rate: 1\n  rate: 2\n"), "--config"); });
  EXPECT_NE(dup.find("'rate' appears twice"), std::string::npos) << dup;
  EXPECT_NE(errorOf([&] { loadYamlFile(write("dups.yaml", "mpc: {}\nmpc: {}\n"), "--config"); }),
            "");
  EXPECT_NE(errorOf([&] {
              loadYamlFile(write("deep.yaml", "a: " + std::string(100000, '[')), "--config");
            }).find("nest deeper"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadYamlFile(write("end.yaml", "a: 1\n...\nb: 2\n"), "--config"); }), "");
  EXPECT_EQ(errorOf([&] { loadYamlFile(write("start.yaml", "# c\n---\na: 1\n...\n"), "--config"); }), "");
  // yaml-cpp's LoadAll never returns on a stray ',' (memory grows without bound); Load
  // takes it for an empty document.
  EXPECT_NE(errorOf([&] { loadYamlFile(write("comma.yaml", ",\n"), "--config"); }), "");
  EXPECT_NE(errorOf([&] { loadYamlFile(write("alias.yaml", "a: &x [*x]\n"), "--config"); }), "");
  EXPECT_NE(errorOf([&] { loadYamlFile(write("bad.yaml", "a: [1, 2\n"), "--config"); })
                .find("not valid YAML"),
            std::string::npos);
  // Brackets inside quotes and comments are not nesting.
  EXPECT_EQ(errorOf([&] {
              loadYamlFile(write("q.yaml", "a: '" + std::string(100, '[') + "' # " +
                                               std::string(100, '{') + "\n"),
                           "--config");
            }),
            "");
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

class CsvTables : public InputFiles {};

TEST_F(CsvTables, ReadsQuotedCellsNumbersAndEmptyCells) {
  const fs::path p = write("t.csv", "leg,x[m],note\r\nLF,0.25,\"a, b\"\nRH,,\"say \"\"hi\"\"\"\n");
  const CsvTable t = CsvTable::read(p, "--table");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.getColumn("x[m]"), 1);
  EXPECT_EQ(t.findColumn("y[m]"), -1);
  EXPECT_EQ(t.getCell(0, 2), "a, b");
  EXPECT_EQ(t.getCell(1, 2), "say \"hi\"");
  EXPECT_DOUBLE_EQ(t.getNumber(0, 1), 0.25);
  EXPECT_DOUBLE_EQ(t.getNumberOr(1, 1, -7.0), -7.0);  // empty = no result
}

TEST_F(CsvTables, RejectsWhatIsNotATable) {
  EXPECT_NE(errorOf([&] { CsvTable::read(write("e.csv", ""), "--table"); }).find("empty"),
            std::string::npos);
  const std::string short_row =
      errorOf([&] { CsvTable::read(write("s.csv", "a,b\n1,2\n3\n"), "--table"); });
  EXPECT_NE(short_row.find("line 3 has 1 cells"), std::string::npos) << short_row;
  const CsvTable t = CsvTable::read(write("n.csv", "a,b\n1,x\n2,nan\n3,1e999\n"), "--table");
  for (std::size_t r = 0; r < 3; ++r) {
    const std::string msg = errorOf([&] { t.getNumber(r, 1); });
    EXPECT_NE(msg.find("line " + std::to_string(r + 2) + ", column 'b'"), std::string::npos) << msg;
  }
  const std::string missing = errorOf([&] { t.getColumn("c"); });
  EXPECT_NE(missing.find("no column 'c'"), std::string::npos) << missing;
  EXPECT_NE(errorOf([&] { CsvTable::read(dir_ / "absent.csv", "--table"); }).find("absent.csv"),
            std::string::npos);
}

}  // namespace
}  // namespace trotlab
