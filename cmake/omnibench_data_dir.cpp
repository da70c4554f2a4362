// Built by omnibenchConfig.cmake into the project that finds the installed package: where that
// package's share/omnibench is (omni::paths::data_dir() falls back to it).
extern "C" const char* omnibench_installed_data_dir() { return OMNIBENCH_DATA_DIR; }
