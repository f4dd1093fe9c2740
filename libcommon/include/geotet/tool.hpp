// The skeleton every GeoTet tool shares: CLI11 options --help, --version,
// -q/--quiet, -v/--verbose; the "tool: error: where: what" message format; exit
// statuses (error.hpp); progress on stderr only when stderr is a terminal;
// interrupt handling for atomic outputs. A tool's main is
//
//   int main(int argc, char** argv) {
//     geotet::Tool tool("geo-orient", "Orient every surface of a complex coherently");
//     std::string input = "-";
//     tool.app().add_option("INPUT", input, "...");
//     return tool.run(argc, argv, [&] { orient(...); return geotet::kExitOk; });
//   }
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

#include "geotet/error.hpp"
#include "geotet/progress.hpp"

namespace geotet {

class Tool {
 public:
  Tool(std::string name, std::string summary);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }
  // 0 normal, -1 quiet, 1.. verbose.
  int verbosity() const { return verbosity_; }

  // Messages to stderr, prefixed with the tool's name.
  void info(const std::string& message) const;     // shown unless -q
  void detail(const std::string& message) const;   // shown with -v
  void warning(const std::string& message) const;  // shown unless -q
  // A progress callback that draws on stderr when it is a terminal (and not
  // -q). It may be called from any thread; messages clear its line first.
  ProgressCallback progress() const;

  // Parses the command line and runs `body`, turning exceptions into a message
  // and an exit status. Returns the status for main to return.
  int run(int argc, char** argv, const std::function<int()>& body);

 private:
  std::string name_;
  CLI::App app_;
  int verbosity_ = 0;
  int verbose_count_ = 0;
  bool quiet_ = false;
  struct ProgressLine;
  std::shared_ptr<ProgressLine> line_;  // shared with the callbacks progress() returns
  // "name: text" on stderr, clearing the progress line first and redrawing it after.
  void print(const std::string& text, bool redraw = true) const;
};

// "geo-mesh (GeoTet) 0.1.0"
std::string version_string(const std::string& tool_name);

// Checks of option values for every tool, before any work: CLI11's own Range
// and NonNegativeNumber let 'nan' through and read '-1' into an unsigned
// option as a huge number. A failed check is a usage error (exit 2) naming
// the option, the value and what was expected.
namespace cli {
// A finite number from lo to hi (hi infinite: no upper bound).
CLI::Validator number_in(double lo, double hi);
// A whole number, written without a sign, of at least lo.
CLI::Validator count_at_least(unsigned long long lo);
}  // namespace cli

}  // namespace geotet
