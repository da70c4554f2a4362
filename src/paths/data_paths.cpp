#include "omni/paths/data_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifdef OMNI_INSTALLED_PATHS
// The installed package's share/omnibench, defined by the package itself where it is found
// (omnibenchConfig.cmake builds cmake/omnibench_data_dir.cpp into the user's project), so that
// an install moved after the build (cmake --install --prefix, a package) is found where it is.
extern "C" const char* omnibench_installed_data_dir();
#endif

namespace omni::paths {
namespace {

// The directory this library was built for: the source tree, or the installed package's.
std::string built_data_dir() {
#ifdef OMNI_INSTALLED_PATHS
  return omnibench_installed_data_dir();
#else
  return OMNI_BUILT_DATA_DIR;
#endif
}

// share/omnibench beside the running program's bin/, when it is an omnibench data directory.
std::string beside_program() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    return {};
  }
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "omnibench";
  if (!std::filesystem::is_directory(dir / "robots", ec)) {
    return {};
  }
  return dir.string();
}

}  // namespace

std::string data_dir() {
  if (const char* env = std::getenv("OMNI_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  if (std::string dir = beside_program(); !dir.empty()) {
    return dir;
  }
  return built_data_dir();
}

std::string sketch_elf() {
  // An installed program takes the ELF installed beside it, never the build tree's.
  std::string installed = beside_program();
#ifdef OMNI_INSTALLED_PATHS
  if (installed.empty()) {
    installed = built_data_dir();
  }
#endif
  if (installed.empty()) {
    return OMNI_BUILT_SKETCH_ELF;
  }
  const std::string elf = installed + "/sketch/omni_firmware.elf";
  std::error_code ec;
  return std::filesystem::is_regular_file(elf, ec) ? elf : std::string();
}

}  // namespace omni::paths
