#pragma once
// The optional libraries, loaded when a call first needs them: LCM (a robot on the bus), NLopt
// (fit) and simavr (the sketch's own binary). A plain in-process run uses none of them, and a
// process that links them pays for mapping them and binding their symbols at every start (about
// 1 ms of the 34 a table2 run takes, docs/performance.md). This part defines each library's
// functions that omnibench calls, as its headers declare them: each forwards to the library's
// own, found by dlopen and dlsym on its first call. The executables and the libraries of
// omnibench link this part instead of those libraries.

#include <mutex>
#include <string>

namespace omni::ondemand {

/// One shared library, opened by its soname on the first lookup of one of its functions, and kept
/// open for the life of the process.
class Library {
 public:
  /// @param soname what dlopen is given (liblcm.so.1).
  /// @param package the Debian package that installs it (liblcm1).
  /// @param needed_for what needs it, for the error (an LCM link).
  Library(std::string soname, std::string package, std::string needed_for);

  [[nodiscard]] const std::string& soname() const noexcept { return soname_; }
  /// Whether the process has the library loaded now (by this or by anything else).
  [[nodiscard]] bool loaded() const noexcept;

  /// The library's function name, of type F (as its header declares it); the first call loads the
  /// library.
  /// @throws std::runtime_error naming the library, its package and what needs it, when it cannot
  ///   be loaded or lacks the function.
  template <typename F>
  F* function(const char* name) {
    return reinterpret_cast<F*>(symbol(name));
  }

 private:
  void* symbol(const char* name);

  std::string soname_;
  std::string package_;
  std::string needed_for_;
  std::once_flag opened_;
  void* handle_ = nullptr;
  std::string error_;  // dlerror() of a failed dlopen
};

/// The libraries this build loads on demand (simavr only where the avr part is built).
Library& lcm();
Library& nlopt();
Library& simavr();

}  // namespace omni::ondemand
