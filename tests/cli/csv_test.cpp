// The table reader of --batch and calibrate: dialects a spreadsheet writes, standard input, and
// the inputs that are not files.
#include "regolith/cli/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "regolith/cli/errors.h"

namespace regolith::cli {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text) {
  try {
    parse_csv(text, "t.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string file_error_of(const std::string& path, const std::string& field = "--batch") {
  try {
    read_csv_file(path, field);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Csv, AUtf8ByteOrderMarkIsNoPartOfTheFirstColumn) {
  // What Excel writes for "CSV UTF-8": the first column was named "\xEF\xBB\xBFmass".
  const CsvTable t = parse_csv("\xEF\xBB\xBFmass,diameter\n1,0.1\n", "t.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"mass", "diameter"}));
  EXPECT_EQ(t.column("mass"), 0);
  ASSERT_EQ(t.lines.size(), 1u);
  EXPECT_EQ(t.lines[0].number, 2);
}

TEST(Csv, CrlfLineEndsAreRead) {
  const CsvTable t = parse_csv("mass,label\r\n1,\"a, b\"\r\n2.5,c\r\n", "t.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"mass", "label"}));
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch;
  t.cells(0, cells, scratch);
  EXPECT_EQ(cells[1], "a, b");
  t.cells(1, cells, scratch);
  EXPECT_EQ(cells[1], "c");
  EXPECT_EQ(parse_number_cell(t, 1, 0, cells[0]), 2.5);
}

TEST(Csv, ASemicolonOrTabFileNamesItsSeparator) {
  EXPECT_EQ(error_of("mass;diameter;gravity\n1;0,1;9,81\n"),
            "t.csv line 1: the header is read as one column; its names are separated by ';' "
            "(semicolon), but the file must be comma-separated (numbers with a decimal point)");
  EXPECT_EQ(error_of("\xEF\xBB\xBF# a note\nmass\tdiameter\n1\t0.1\n"),
            "t.csv line 2: the header is read as one column; its names are separated by a tab, "
            "but the file must be comma-separated (numbers with a decimal point)");
  EXPECT_EQ(error_of("\xFF\xFEm\0a\0"), "t.csv is UTF-16 text (a spreadsheet's \"Unicode text\"); save it "
                                       "as CSV UTF-8, comma-separated");
  // One column is a table (flags fill the others).
  EXPECT_EQ(error_of("mass\n1\n"), "accepted");
}

TEST(Csv, NumbersBeyondADoubleAndTrailingTextAreNamed) {
  const CsvTable t = parse_csv("mass\n1e309\n1 kg\n+-1\n1e-320\n+2\n", "t.csv");
  auto cell = [&](std::size_t r) -> std::string {
    std::vector<std::string_view> cells;
    std::vector<std::string> scratch;
    t.cells(r, cells, scratch);
    try {
      return std::to_string(parse_number_cell(t, r, 0, cells[0]));
    } catch (const InputError& e) {
      return e.what();
    }
  };
  EXPECT_EQ(cell(0), "t.csv line 2: mass = '1e309' is out of the range of a double (magnitude up to "
                     "1.8e308, down to 4.9e-324, or 0)");
  EXPECT_EQ(cell(1), "t.csv line 3: mass = '1 kg' is not a number");
  EXPECT_EQ(cell(2), "t.csv line 4: mass = '+-1' is not a number");   // was read as -1
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch;
  t.cells(3, cells, scratch);
  EXPECT_EQ(parse_number_cell(t, 3, 0, cells[0]), 1e-320);   // subnormal: a number (ranges judge it)
  EXPECT_EQ(cell(4), "2.000000");
}

TEST(Csv, AFolderDevNullAnEmptyAndAMissingFileAreNamed) {
  const fs::path dir = fs::temp_directory_path() / ("regolith-csv-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_EQ(file_error_of(dir.string()), "--batch = " + dir.string() + " is a directory, not a file");
  EXPECT_EQ(file_error_of(dir.string(), "DATA.csv"), "DATA.csv = " + dir.string() + " is a directory, not a file");
  EXPECT_EQ(file_error_of("/dev/null"), "/dev/null is empty: expected a header line and rows");
  std::ofstream(dir / "empty.csv").close();
  EXPECT_EQ(file_error_of((dir / "empty.csv").string()),
            (dir / "empty.csv").string() + " is empty: expected a header line and rows");
  EXPECT_EQ(file_error_of((dir / "none.csv").string()),
            "--batch = " + (dir / "none.csv").string() + " does not exist");
  fs::remove_all(dir);
}

TEST(Csv, ADashIsStandardInput) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const int saved = ::dup(STDIN_FILENO);
  ASSERT_EQ(::dup2(fds[0], STDIN_FILENO), STDIN_FILENO);
  ::close(fds[0]);
  const std::string text = "mass,diameter\n1,0.1\n";
  ASSERT_EQ(::write(fds[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  ::close(fds[1]);
  std::string message;
  CsvTable t;
  try {
    t = read_csv_file("-");
  } catch (const InputError& e) {
    message = e.what();
  }
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
  EXPECT_EQ(message, "");
  EXPECT_EQ(t.source, "standard input");
  EXPECT_EQ(t.header, (std::vector<std::string>{"mass", "diameter"}));
  EXPECT_EQ(t.lines.size(), 1u);
}

}  // namespace
}  // namespace regolith::cli
