// Which sanitizer this test executable is built with, and how much slower code runs under it,
// for the few tests whose bound is a time (DEVELOPERS.md, "Format, sanitizers, fuzzing").
//
// A test should wait on a condition, not for a time; where the bound itself is what the test is
// about (a stop must be quick), it is multiplied by kSlowdown, so the same test is as strict as
// before in the ordinary build and does not fail only because instrumentation made the code
// slower. The factors are what ASan and TSan cost on the project's tests, with room for a loaded
// machine: ASan + UBSan 3x (Google's figure for ASan is ~2x), TSan 10x (5-15x in TSan's
// documentation).
#pragma once

namespace irpos::testing {

#if defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
#define IRPOS_TESTING_ASAN 1
#endif
#if __has_feature(thread_sanitizer)
#define IRPOS_TESTING_TSAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)  // GCC
#define IRPOS_TESTING_ASAN 1
#endif
#if defined(__SANITIZE_THREAD__)
#define IRPOS_TESTING_TSAN 1
#endif

#if defined(IRPOS_TESTING_TSAN)
inline constexpr const char* kSanitizer = "thread";
inline constexpr double kSlowdown = 10.0;
#elif defined(IRPOS_TESTING_ASAN)
inline constexpr const char* kSanitizer = "address";
inline constexpr double kSlowdown = 3.0;
#else
inline constexpr const char* kSanitizer = "";  // none
inline constexpr double kSlowdown = 1.0;
#endif

// True when this executable is instrumented by ASan or TSan.
inline constexpr bool kSanitized = kSlowdown > 1.0;

}  // namespace irpos::testing
