#include "geotet/tool.hpp"

#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <new>

#include "geotet/atomic_output.hpp"
#include "text_format.hpp"

namespace geotet {

namespace {
constexpr const char* kExitStatusFooter =
    "Exit status: 0 success; 1 the input was read but rejected (invalid model, failed requirement); "
    "2 usage, I/O, malformed file or internal error.";
}  // namespace

std::string version_string(const std::string& tool_name) { return tool_name + " (GeoTet) " + GEOTET_VERSION; }

Tool::Tool(std::string name, std::string summary)
    : name_(std::move(name)), app_(std::move(summary), name_), line_(std::make_shared<ProgressLine>()) {
  app_.set_version_flag("--version", version_string(name_), "Print the version and exit");
  app_.add_flag("-q,--quiet", quiet_, "Print only errors");
  app_.add_flag("-v,--verbose", verbose_count_, "Print more detail (repeat for more)");
  app_.footer(kExitStatusFooter);
  app_.get_formatter()->column_width(34);
}

// The progress line on the terminal: what is drawn, so that a message can
// clear it first and the next update redraw it; a mutex, as the mesher's
// ticker draws from a thread of its own.
namespace {
std::size_t terminal_columns() {
  winsize size{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 10) return size.ws_col;
  return 80;
}
}  // namespace

struct Tool::ProgressLine {
  std::mutex mutex;
  std::string phase;  // of the line drawn; empty: none
  std::string text;   // the line as drawn, to redraw it after a message
};

void Tool::print(const std::string& text, bool redraw) const {
  std::lock_guard<std::mutex> lock(line_->mutex);
  if (!line_->text.empty()) std::cerr << "\r\033[K";
  std::cerr << name_ << ": " << text << '\n';
  if (!redraw) line_->text.clear(), line_->phase.clear();
  if (!line_->text.empty()) std::cerr << line_->text;
  std::cerr.flush();
}

void Tool::info(const std::string& message) const {
  if (verbosity_ >= 0) print(message);
}

void Tool::detail(const std::string& message) const {
  if (verbosity_ >= 1) print(message);
}

void Tool::warning(const std::string& message) const {
  if (verbosity_ >= 0) print("warning: " + message);
}

ProgressCallback Tool::progress() const {
  if (verbosity_ < 0 || !::isatty(STDERR_FILENO)) {
    if (verbosity_ < 2) return {};
    // -vv without a terminal: one line per phase, for logs.
    return [name = name_, line = line_](const ProgressEvent& e) {
      std::lock_guard<std::mutex> lock(line->mutex);
      if (e.phase == line->phase) return;
      line->phase = e.phase;
      std::cerr << name << ": " << e.phase << (e.detail.empty() ? "" : " " + e.detail) << '\n';
    };
  }
  return [name = name_, line = line_](const ProgressEvent& e) {
    std::lock_guard<std::mutex> lock(line->mutex);
    // A phase that ended without its 100% keeps its last line.
    if (!line->phase.empty() && e.phase != line->phase) std::cerr << '\n';
    line->phase = e.phase;
    std::string text = name + ": " + e.phase;
    if (e.fraction >= 0) text += ' ' + std::to_string(static_cast<int>(e.fraction * 100 + 0.5)) + '%';
    if (!e.detail.empty()) text += ' ' + e.detail;
    // A line longer than the terminal wraps, and '\r' then redraws only its last part.
    if (const std::size_t columns = terminal_columns(); text.size() >= columns) text.resize(columns - 1);
    std::cerr << "\r\033[K" << text;
    if (e.fraction >= 1.0) {
      std::cerr << '\n';
      line->phase.clear();
      line->text.clear();
    } else {
      line->text = std::move(text);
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
// A bound as people write it ("%g").
std::string bound_text(double v) { return text_format::format_number(v, 6, text_format::NonFinite::c_style); }
}  // namespace

CLI::Validator number_in(double lo, double hi) {
  const std::string expected = std::isinf(hi) ? "a number of " + bound_text(lo) + " or more"
                                              : "a number from " + bound_text(lo) + " to " + bound_text(hi);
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
    print("error: " + e.formatted(), false);
    return e.status();
  } catch (const std::bad_alloc&) {
    print("error: out of memory; try a smaller model or a coarser size", false);
  } catch (const std::exception& e) {
    print(std::string("error: internal error: ") + e.what() + " (please report it with the input)", false);
  }
  return kExitFailure;
}

}  // namespace geotet
