// The optional libraries are loaded by the first call that needs them, and not before (each check
// in a process of its own, started afresh: gtest's threadsafe death test re-executes this binary);
// a library that cannot be loaded, or lacks a function, is refused with what needs it.
#include "omni/ondemand/library.hpp"

#include <lcm/lcm.h>
#include <nlopt.h>
#ifdef OMNI_HAVE_AVR
#include <simavr/sim_avr.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace omni::ondemand {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string refusal(Library& library, const char* function) {
  try {
    library.function<void()>(function);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(not refused)";
}

TEST(LibraryTest, ALibraryThatCannotBeLoadedIsRefusedNamingItsPackageAndWhatNeedsIt) {
  Library absent("libomnibench-absent.so.7", "libabsent7", "a test of the absent");
  EXPECT_THAT(refusal(absent, "anything"),
              AllOf(HasSubstr("a test of the absent needs libomnibench-absent.so.7"),
                    HasSubstr("apt-get install libabsent7"), HasSubstr("cannot be loaded")));
  EXPECT_FALSE(absent.loaded());
  // Refused again, not retried into a crash.
  EXPECT_THAT(refusal(absent, "anything"), HasSubstr("libomnibench-absent.so.7"));
}

TEST(LibraryTest, AFunctionTheLibraryLacksIsRefusedByName) {
  Library libm("libm.so.6", "libc6", "a test of libm");
  EXPECT_THAT(refusal(libm, "omnibench_no_such_function"),
              HasSubstr("a test of libm needs omnibench_no_such_function from libm.so.6"));
  EXPECT_NE(libm.function<double(double)>("cos"), nullptr);
  EXPECT_EQ(libm.function<double(double)>("cos")(0.0), 1.0);
  EXPECT_TRUE(libm.loaded());
}

// In a fresh process: the library is not loaded before its first call, and is after it. Exits 0
// when both hold, else prints which did not.
template <typename Call>
void loads_on_first_call(Library& library, Call call) {
  const bool before = library.loaded();
  const bool called = call();
  const bool after = library.loaded();
  std::fprintf(stderr, "%s: loaded before %d, call %d, loaded after %d\n", library.soname().c_str(), before,
               called, after);
  std::exit(!before && called && after ? 0 : 1);
}

TEST(OnDemandTest, LcmLoadsWithTheFirstCallThatNeedsIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(loads_on_first_call(lcm(),
                                  [] {
                                    lcm_t* bus = lcm_create("memq://");
                                    const bool made = bus != nullptr;
                                    lcm_destroy(bus);
                                    return made;
                                  }),
              ::testing::ExitedWithCode(0), "liblcm.so.*loaded before 0, call 1, loaded after 1");
}

TEST(OnDemandTest, NloptLoadsWithTheFirstCallThatNeedsIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(loads_on_first_call(nlopt(),
                                  [] {
                                    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 2);
                                    const bool made = opt != nullptr;
                                    nlopt_destroy(opt);
                                    return made;
                                  }),
              ::testing::ExitedWithCode(0), "libnlopt.so.*loaded before 0, call 1, loaded after 1");
}

#ifdef OMNI_HAVE_AVR
TEST(OnDemandTest, SimavrLoadsWithTheFirstCallThatNeedsIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(loads_on_first_call(simavr(), [] { return avr_make_mcu_by_name("atmega2560") != nullptr; }),
              ::testing::ExitedWithCode(0), "libsimavr.so.*loaded before 0, call 1, loaded after 1");
}
#endif

}  // namespace
}  // namespace omni::ondemand
