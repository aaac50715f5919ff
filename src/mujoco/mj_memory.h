// MuJoCo's memory (mju_user_malloc, mju_user_free): large blocks cached for reuse, installed
// before main by mj_memory.cc.
#pragma once

#include <cstddef>

namespace wmr {

// True: the allocator is MuJoCo's (a plant calls it, which links the file that installs it).
bool MujocoMemoryInstalled();

// Bytes of freed large blocks waiting for reuse (at most 64 MiB).
std::size_t CachedMujocoBytes();

}  // namespace wmr
