// White-box switch of the thread's distance (private header, for tests).
#pragma once

namespace fitbench::meshes::detail {

// True: the profile distance scans all 15 segments, as before the pruning; the
// pruned scan must give the same bits (thread_test).
extern bool g_thread_full_scan;

}  // namespace fitbench::meshes::detail
