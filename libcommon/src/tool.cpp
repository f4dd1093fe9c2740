#include "geotet/tool.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <new>
#include <sstream>

#include "geotet/atomic_output.hpp"

namespace geotet {

namespace {
constexpr const char* kExitStatusFooter =
    "Exit status: 0 success; 1 the input was read but rejected (invalid model, failed requirement); "
    "2 usage, I/O, malformed file or internal error.";
}  // namespace

std::string version_string(const std::string& tool_name) {
  return tool_name + " (GeoTet) " + GEOTET_VERSION;
}

Tool::Tool(std::string name, std::string summary) : name_(std::move(name)), app_(std::move(summary), name_) {
  app_.set_version_flag("--version", version_string(name_), "Print the version and exit");
  app_.add_flag("-q,--quiet", quiet_, "Print only errors");
  app_.add_flag("-v,--verbose", verbose_count_, "Print more detail (repeat for more)");
  app_.footer(kExitStatusFooter);
  app_.get_formatter()->column_width(34);
}

void Tool::info(const std::string& message) const {
  if (verbosity_ >= 0) std::cerr << name_ << ": " << message << '\n';
}

void Tool::detail(const std::string& message) const {
  if (verbosity_ >= 1) std::cerr << name_ << ": " << message << '\n';
}

void Tool::warning(const std::string& message) const {
  if (verbosity_ >= 0) std::cerr << name_ << ": warning: " << message << '\n';
}

ProgressCallback Tool::progress() const {
  if (verbosity_ < 0 || !::isatty(STDERR_FILENO)) {
    if (verbosity_ < 2) return {};
    // -vv without a terminal: one line per phase, for logs.
    auto last = std::make_shared<std::string>();
    return [name = name_, last](const ProgressEvent& e) {
      if (e.phase == *last) return;
      *last = e.phase;
      std::cerr << name << ": " << e.phase << (e.detail.empty() ? "" : " " + e.detail) << '\n';
    };
  }
  auto last = std::make_shared<std::string>();
  return [name = name_, last](const ProgressEvent& e) {
    if (!last->empty() && e.phase != *last) std::cerr << '\n';
    *last = e.phase;
    std::cerr << "\r\033[K" << name << ": " << e.phase;
    if (e.fraction >= 0) std::cerr << ' ' << static_cast<int>(e.fraction * 100 + 0.5) << '%';
    if (!e.detail.empty()) std::cerr << ' ' << e.detail;
    if (e.fraction >= 1.0) {
      std::cerr << '\n';
      last->clear();
    }
    std::cerr.flush();
  };
}

void check_pipe_input(const std::string& label, bool empty) {
  if (!empty || label != "<stdin>") return;
  struct stat st {};
  if (::fstat(STDIN_FILENO, &st) == 0 && S_ISFIFO(st.st_mode)) throw UpstreamFailed();
}

namespace cli {

namespace {
std::string shortest_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

CLI::Validator number_in(double lo, double hi) {
  const std::string expected = std::isinf(hi) ? "a number of " + shortest_number(lo) + " or more"
                                              : "a number from " + shortest_number(lo) + " to " + shortest_number(hi);
  return CLI::Validator(
      [lo, hi, expected](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
          return "expected " + expected + ", got '" + text + "'";
        return "";
      },
      "");
}

CLI::Validator count_at_least(unsigned long long lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v < lo)
          return "expected a whole number of " + std::to_string(lo) + " or more, got '" + text + "'";
        return "";
      },
      "");
}

}  // namespace cli

int Tool::run(int argc, char** argv, const std::function<int()>& body) {
  install_interrupt_handlers();
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app_.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app_.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app_.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name_ << ": error: " << e.what() << "\nRun '" << name_ << " --help' for the options.\n";
    return kExitFailure;
  }
  verbosity_ = quiet_ ? -1 : verbose_count_;
  try {
    return body();
  } catch (const UpstreamFailed& e) {
    return e.status();
  } catch (const Error& e) {
    std::cerr << name_ << ": error: " << e.formatted() << '\n';
    return e.status();
  } catch (const std::bad_alloc&) {
    std::cerr << name_ << ": error: out of memory; try a smaller model or a coarser size\n";
  } catch (const std::exception& e) {
    std::cerr << name_ << ": error: internal error: " << e.what() << " (please report it with the input)\n";
  }
  return kExitFailure;
}

}  // namespace geotet
