// Output files that appear whole or not at all: data goes to a temporary file
// beside the target, renamed over it on commit(). A failure, an exception or a
// SIGINT/SIGTERM (see install_interrupt_handlers) removes the temporary file and
// leaves any previous target untouched, so make never trusts a half-written file.
#pragma once

#include <fstream>
#include <ostream>
#include <string>

namespace geotet {

class AtomicOutput {
 public:
  // "-" writes to standard output (no temporary file).
  explicit AtomicOutput(std::string target, bool binary = false);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream();
  // For libraries that write by file name (VTK): the temporary path to write to.
  // The stream must not be used then.
  const std::string& temporary_path() const { return temp_path_; }
  bool is_stdout() const { return target_ == "-"; }
  const std::string& target() const { return target_; }
  // Flushes, checks for write errors, forces the data to the disk (fsync),
  // renames into place and syncs the folder. Throws Error.
  void commit();

 private:
  std::string target_;
  std::string temp_path_;
  std::ofstream file_;
  int slot_ = -1;
  bool committed_ = false;
  bool direct_ = false;  // a device or FIFO, written in place
};

// Installs SIGINT/SIGTERM/SIGHUP handlers that unlink every live temporary file
// and then let the signal terminate the process, as the shell expects.
void install_interrupt_handlers();

// Unlinks every live temporary file now (async-signal-safe), for a process
// about to end without running destructors (std::_Exit).
void discard_temporary_outputs();

}  // namespace geotet
