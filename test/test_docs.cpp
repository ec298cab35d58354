// The documentation cannot drift from the code: every C++ block of README.md and doc/*.md is a file
// of examples/snippets/ (compared here, compiled into this test and run), every documented command
// runs, and every option of the tool's help (`qmp --help`, `qmp COMMAND --help`) is in README's synopsis.
#include "../examples/snippets/partition_file.cpp"
#include "../examples/snippets/stage_by_stage.cpp"
#include "../examples/snippets/stage_visitor.cpp"
#if __has_include(<Eigen/Sparse>)
#include "../examples/snippets/fit_surfaces.cpp"
#define QMP_DOCS_WITH_BSPLINE 1
#endif

#include "test_support.h"

#include <qmp/generators.h>

#include <CGAL/Surface_mesh/IO/OFF.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using qmp_test::slurp;

const fs::path source_dir = QMP_SOURCE_DIR;
const std::vector<std::string> documents{"README.md", "doc/user_manual.md", "doc/report.md", "doc/bspline.md"};

struct Block {
  std::string language, text;
  std::size_t line;
};

// The fenced blocks of a Markdown file.
std::vector<Block> blocks(const std::string& markdown) {
  std::vector<Block> out;
  std::istringstream in(markdown);
  std::string line;
  std::size_t number = 0;
  Block* open = nullptr;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("```", 0) == 0) {
      if (open == nullptr) {
        out.push_back(Block{line.substr(3), "", number});
        open = &out.back();
      } else {
        open = nullptr;
      }
    } else if (open != nullptr) {
      open->text += line + "\n";
    }
  }
  return out;
}

int run(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// `qmp --help` and every command's own help (a command the build lacks adds nothing).
std::string help_text() {
  const fs::path out = fs::temp_directory_path() / ("qmp_docs_help_" + std::to_string(::getpid()));
  std::string text;
  for (const char* command : {"", "partition", "fit", "view", "example"}) {
    const bool known = run(std::string(QMP_CLI) + " " + command + " --help >" + out.string() + " 2>/dev/null") == 0;
    EXPECT_TRUE(known || std::string(command) == "fit") << command;
    if (known) text += slurp(out);
  }
  fs::remove(out);
  return text;
}

}  // namespace

TEST(Docs, CodeBlocksAreTheCompiledSnippets) {
  std::set<std::string> used;
  for (const std::string& doc : documents) {
    for (const Block& b : blocks(slurp(source_dir / doc))) {
      if (b.language != "cpp") continue;
      const std::string first = b.text.substr(0, b.text.find('\n'));
      const std::string prefix = "// examples/snippets/";
      ASSERT_EQ(first.rfind(prefix, 0), 0u)
          << doc << ":" << b.line << ": a C++ block must be a file of examples/snippets/";
      const std::string file = first.substr(3, first.find(' ', 3) - 3);
      EXPECT_EQ(b.text, slurp(source_dir / file)) << doc << ":" << b.line << " differs from " << file;
      used.insert(file);
    }
  }
  for (const auto& entry : fs::directory_iterator(source_dir / "examples" / "snippets"))
    EXPECT_TRUE(used.count("examples/snippets/" + entry.path().filename().string()))
        << entry.path() << " is in no document";
}

TEST(Docs, SnippetsRunAndAgreeWithTheLibrary) {
  Mesh bracket;
  ASSERT_TRUE(qmp::make_example("bracket", bracket));
  const fs::path off = fs::temp_directory_path() / ("qmp_docs_bracket_" + std::to_string(::getpid()) + ".off");
  {
    std::ofstream out(off);
    ASSERT_TRUE(CGAL::IO::write_OFF(out, bracket, CGAL::parameters::stream_precision(17)));
  }
  Mesh read;
  const qmp::Partition_statistics s = partition_file(off.string(), read);
  fs::remove(off);
  EXPECT_EQ(num_faces(read), 1312u);

  std::vector<int> staged;
  EXPECT_EQ(partition_stage_by_stage(read, staged), s.patches);
  std::vector<int> direct(num_faces(read));
  qmp::partition_quad_mesh(read, boost::make_iterator_property_map(direct.begin(), get(CGAL::face_index, read)),
                           qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true));
  EXPECT_EQ(staged, direct) << "the stage-by-stage snippet is the one-call method fc with removal";

  const auto counts = patches_per_stage(read);
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0].first, qmp::Partition_stage::trace);
  EXPECT_EQ(counts[1].first, qmp::Partition_stage::flip);
  EXPECT_EQ(counts[1].second, qmp::partition_quad_mesh(
                                  read, boost::make_iterator_property_map(direct.begin(), get(CGAL::face_index, read)),
                                  qmp::parameters::method(qmp::Method::pf))
                                  .patches);
#ifdef QMP_DOCS_WITH_BSPLINE
  const fs::path step = fs::temp_directory_path() / ("qmp_docs_" + std::to_string(::getpid()) + ".step");
  const double deviation = fit_surfaces(read, step.string());
  EXPECT_GE(deviation, 0);
  EXPECT_LT(deviation, 0.05);
#ifdef QMP_WITH_OCCT
  EXPECT_TRUE(fs::exists(step));
#endif
  fs::remove(step);
#endif
}

// Every line of a ```sh block that starts with `qmp ` runs, in order, in one scratch folder.
TEST(Docs, DocumentedCommandsRun) {
  const fs::path dir = fs::temp_directory_path() / ("qmp_docs_commands_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const bool fit = help_text().find("\nqmp fit INPUT") != std::string::npos;  // built with the B-spline module
  std::size_t commands = 0;
  for (const std::string& doc : documents)
    for (const Block& b : blocks(slurp(source_dir / doc))) {
      if (b.language != "sh") continue;
      std::istringstream in(b.text);
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("qmp ", 0) != 0) continue;
        if (line.rfind("qmp fit", 0) == 0 && !fit) continue;
        ++commands;
        const std::string command = "cd " + dir.string() + " && " + QMP_CLI + line.substr(3) + " >/dev/null";
        EXPECT_EQ(run(command), 0) << doc << ":" << b.line << ": " << line;
      }
    }
  EXPECT_GE(commands, 3u);
  fs::remove_all(dir);
}

TEST(Docs, ReadmeSynopsisHasEveryOption) {
  const std::string help = help_text(), readme = slurp(source_dir / "README.md");
  const std::size_t start = readme.find("## Command line");
  ASSERT_NE(start, std::string::npos);
  const std::string synopsis = readme.substr(start, readme.find("\n## ", start + 1) - start);
  const std::regex option("--[a-z][a-z-]+");
  std::set<std::string> options;
  for (auto it = std::sregex_iterator(help.begin(), help.end(), option); it != std::sregex_iterator(); ++it)
    options.insert(it->str());
  EXPECT_GE(options.size(), 20u);
  for (const std::string& o : options)
    EXPECT_NE(synopsis.find(o), std::string::npos) << o << " is in qmp --help but not in README's Command line";
}

// The report's keys come in the order of doc/report.md's table, and each is documented there.
TEST(Docs, ReportKeysAreInTheDocumentedOrder) {
  std::vector<std::string> documented;
  {
    std::istringstream in(slurp(source_dir / "doc" / "report.md"));
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("A path:", 0) == 0) break;
      if (line.rfind("| `", 0) != 0) continue;
      const std::string key = line.substr(3, line.find_first_of("`.", 3) - 3);
      if (documented.empty() || documented.back() != key) documented.push_back(key);
    }
  }
  ASSERT_GE(documented.size(), 15u);
  const std::string timings_row = slurp(source_dir / "doc" / "report.md");
  const fs::path dir = fs::temp_directory_path() / ("qmp_docs_report_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_EQ(run(std::string(QMP_CLI) + " example bracket -o " + (dir / "b.off").string() + " >/dev/null"), 0);
  for (const std::string options :
       {"--method mcg", "--method pf", "", "--stages", "--no-smoothness", "--no-remove-flat"}) {
    const fs::path json = dir / "r.json";
    ASSERT_EQ(run(std::string(QMP_CLI) + " partition " + (dir / "b.off").string() + " --quiet " + options +
                  " --report " + json.string()),
              0);
    std::ifstream in(json);
    const nlohmann::ordered_json report = nlohmann::ordered_json::parse(in);
    std::size_t at = 0;
    for (const auto& item : report.items()) {
      const auto found = std::find(documented.begin(), documented.end(), item.key());
      ASSERT_NE(found, documented.end()) << item.key() << " is not in doc/report.md";
      const std::size_t position = static_cast<std::size_t>(found - documented.begin());
      EXPECT_GE(position, at) << options << ": " << item.key() << " comes earlier in doc/report.md";
      at = position;
    }
    for (const auto& t : report["timings_ms"].items())
      EXPECT_NE(timings_row.find("`" + t.key() + "`"), std::string::npos) << options << ": timings_ms." << t.key();
  }
  fs::remove_all(dir);
}
