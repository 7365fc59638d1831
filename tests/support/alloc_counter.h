#pragma once
// The heap allocations of this process so far, counted by tests/support/alloc_counter.cpp (link the target
// dobcsim-alloc-counter; it is not built under sanitizers).
extern "C" unsigned long long dobcsim_alloc_count();
