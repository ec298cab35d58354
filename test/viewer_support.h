// Opening a page of the HTML viewer in headless Chromium (SwiftShader) and checking what it drew:
// the page computes pixel statistics of its first frame (share of non-background pixels, which
// patch colours are on the screen) and writes them with any error into #qmp-status, which
// open_page() reads from `--dump-dom`. For the tests of the tool's pages and of qmp_bench's.
#ifndef QMP_TEST_VIEWER_SUPPORT_H
#define QMP_TEST_VIEWER_SUPPORT_H

#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace qmp_test {
namespace viewer {

using Json = nlohmann::json;

inline int run_status(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

inline std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (run_status(std::string("command -v ") + name + " >/dev/null 2>&1") == 0) return name;
  return "";
}

struct Page_run {
  bool started = false;  // Chromium ran and printed a document
  std::string dom, log;
  Json status;  // #qmp-status, or null
};

// Opens `page` (with the address fragment `fragment`) headless in a window of `window` ("W,H")
// pixels and returns the dumped DOM.
inline Page_run open_page(const std::filesystem::path& page, const std::string& fragment,
                          const std::string& window = "800,560") {
  Page_run r;
  const std::string browser = chromium();
  if (browser.empty()) return r;
  const auto d = scratch_dir("viewer");
  const auto profile = d / ("profile-" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  const std::string command =
      "timeout 120 " + browser +
      " --headless --no-sandbox --disable-gpu --use-gl=swiftshader --enable-unsafe-swiftshader"
      " --disable-quic --no-first-run --disable-background-networking --disable-component-update"
      " --disable-sync --user-data-dir=" +
      profile.string() + " --enable-logging=stderr --v=0 --window-size=" + window +
      " --virtual-time-budget=3000"
      " --dump-dom 'file://" +
      page.string() + "#" + fragment + "' >" + (d / "dom.html").string() + " 2>" + (d / "chromium.log").string();
  run_status(command);
  std::filesystem::remove_all(profile);
  r.dom = slurp(d / "dom.html");
  r.log = slurp(d / "chromium.log");
  r.started = r.dom.find("<html") != std::string::npos;
  std::string open = "id=\"qmp-status\" hidden=\"\">";
  std::size_t at = r.dom.find(open);
  if (at == std::string::npos) at = r.dom.find(open = "id=\"qmp-status\" hidden>");
  if (at != std::string::npos) {
    const std::size_t from = at + open.size(), to = r.dom.find("</pre>", from);
    r.status = Json::parse(r.dom.substr(from, to - from), nullptr, false);
  }
  return r;
}

// Console errors and uncaught exceptions, as Chromium logs them.
inline std::vector<std::string> console_errors(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find("Uncaught") != std::string::npos || line.find(":ERROR:CONSOLE") != std::string::npos ||
        (line.find("CONSOLE") != std::string::npos && line.find("Error") != std::string::npos))
      out.push_back(line);
  return out;
}

#define SKIP_WITHOUT_CHROMIUM(r) \
  if (!(r).started)              \
  GTEST_SKIP() << "Chromium could not be started headless (Debian: apt-get install chromium); log:\n" << (r).log

// Checks a page's status: rendered without error, not blank, the largest patches' colours seen.
inline void expect_rendered(const Page_run& r, const std::string& stage, std::size_t patches, long t_junctions = -1) {
  ASSERT_TRUE(r.status.is_object()) << "no status in the page; log:\n" << r.log;
  EXPECT_EQ(r.status.value("status", ""), "ok") << r.status.dump();
  EXPECT_TRUE(r.status["errors"].empty()) << r.status.dump();
  EXPECT_TRUE(console_errors(r.log).empty()) << console_errors(r.log).front();
  EXPECT_EQ(r.status.value("stage", ""), stage);
  EXPECT_EQ(r.status.value("patches", 0u), patches);
  // computed by the viewer from the paths, as the report counts them
  if (t_junctions >= 0) {
    EXPECT_EQ(r.status.value("t_junctions", -1L), t_junctions);
  }
  EXPECT_GT(r.status.value("foreground", 0.0), 0.05) << "the page looks blank: " << r.status.dump();
  EXPECT_GT(r.status.value("distinct_colours", 0), 50) << r.status.dump();
  // at least 3 of the (up to 12) largest patches show their own colour
  EXPECT_GE(r.status.value("patch_colours_seen", 0), 3) << r.status.dump();
  // hovering: the middle of a long path, projected to the screen, picks that path
  EXPECT_GE(r.status.value("pick_hits", 0), 1) << r.status.dump();
}

}  // namespace viewer
}  // namespace qmp_test

#endif  // QMP_TEST_VIEWER_SUPPORT_H
