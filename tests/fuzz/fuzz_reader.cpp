// One libFuzzer harness for every reader: `geotet_fuzz --format=F [--print]`
// (F as in --input-format, or mesh, msh, vtu). libFuzzer ignores arguments
// that start with "--", which leaves them to us. Bad input must end in a geotet::Error
// that names the file; anything else that escapes (std::bad_alloc,
// std::out_of_range, ...) or a sanitizer report is a bug, kept as a crash file.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "read_input.hpp"

namespace {
std::string g_format;
std::string g_label;
bool g_print = false;  // --print: show each input's error (replaying files by hand)
}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  for (int i = 1; i < *argc; ++i) {
    const std::string arg = (*argv)[i];
    if (arg.rfind("--format=", 0) == 0) g_format = arg.substr(9);
    if (arg == "--print") g_print = true;
  }
  if (!geotet::fuzz::is_known_format(g_format)) {
    std::fprintf(
        stderr,
        "geotet_fuzz: error: give the reader with --format=F (gtc ts ml off obj stl ply vtp vtk mesh msh vtu)\n");
    std::exit(2);
  }
  g_label = "fuzz." + g_format;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    geotet::fuzz::read_input(g_format, std::string(reinterpret_cast<const char*>(data), size), g_label);
    if (g_print) std::fprintf(stderr, "read without an error\n");
  } catch (const geotet::Error& e) {
    if (g_print) std::fprintf(stderr, "%s\n", e.formatted().c_str());
    if (e.where().compare(0, g_label.size(), g_label) != 0) std::abort();  // an error that does not name the file
  }
  return 0;
}
