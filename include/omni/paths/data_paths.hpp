#pragma once
// Where the shipped files are: robots/, scenarios/, tools/ and the sketch's ELF. A build tree finds
// them in the source tree it was built from; an installed omnibench in its install prefix
// (share/omnibench), also when the prefix has moved (a package unpacked with dpkg -x). The two are
// one source compiled twice (omni_paths_build for the build tree, omni_paths for the install).

#include <string>

namespace omni::paths {

/// $OMNI_DATA_DIR when set; else share/omnibench beside the running program's bin/ when that holds
/// robots/ (an install, wherever it sits); else the source tree this library was built from, or,
/// for the installed library, the installed package's share/omnibench where the program's project
/// found it (find_package(omnibench)).
[[nodiscard]] std::string data_dir();

/// The sketch's ELF for the emulated Mega 2560 that this build made: the install's
/// share/omnibench/sketch/omni_firmware.elf for an installed program (or a program linking the
/// installed libraries), the build tree's in a build; empty where none was built.
[[nodiscard]] std::string sketch_elf();

}  // namespace omni::paths
