#include "omni/ondemand/library.hpp"

#include <dlfcn.h>

#include <stdexcept>
#include <utility>

namespace omni::ondemand {

Library::Library(std::string soname, std::string package, std::string needed_for)
    : soname_(std::move(soname)), package_(std::move(package)), needed_for_(std::move(needed_for)) {}

bool Library::loaded() const noexcept {
  void* handle = dlopen(soname_.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  if (handle == nullptr) {
    return false;
  }
  dlclose(handle);  // the reference RTLD_NOLOAD took
  return true;
}

void* Library::symbol(const char* name) {
  std::call_once(opened_, [this] {
    handle_ = dlopen(soname_.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) {
      const char* why = dlerror();
      error_ = why != nullptr ? why : "dlopen failed";
    }
  });
  if (handle_ == nullptr) {
    throw std::runtime_error(needed_for_ + " needs " + soname_ + " (Debian: apt-get install " + package_ +
                             "), which cannot be loaded: " + error_);
  }
  void* address = dlsym(handle_, name);
  if (address == nullptr) {
    throw std::runtime_error(needed_for_ + " needs " + name + " from " + soname_ + ", which lacks it");
  }
  return address;
}

// The libraries, with their sonames and Debian packages as configuring found them
// (CMakeLists.txt, omni_soname).
Library& lcm() {
  static Library library(OMNI_LCM_SONAME, OMNI_LCM_PACKAGE, "a robot on the LCM bus");
  return library;
}

Library& nlopt() {
  static Library library(OMNI_NLOPT_SONAME, OMNI_NLOPT_PACKAGE, "a fit (NLopt)");
  return library;
}

#ifdef OMNI_SIMAVR_SONAME
Library& simavr() {
  static Library library(OMNI_SIMAVR_SONAME, OMNI_SIMAVR_PACKAGE, "the sketch's own binary on an emulated board");
  return library;
}
#endif

}  // namespace omni::ondemand
