#pragma once
// Whether this build carries the test trees' fault injection
// (tasks/test_faults.hpp): HSIM_TEST_HOOKS is 1 in the test trees only, never
// in the release build of `scripts/dev run`.
#ifndef HSIM_TEST_HOOKS
#define HSIM_TEST_HOOKS 0
#endif

namespace hsim::flight {

inline constexpr bool kTestHooks = HSIM_TEST_HOOKS != 0;

}  // namespace hsim::flight
