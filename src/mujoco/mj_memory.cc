#include "mj_memory.h"

#include <mujoco/mujoco.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace wmr {

namespace {

// An mjData is two blocks of megabytes (its buffer and its stack): the model's compile makes
// one, a plant one (its checks' scratch, then its live data), a sweep one plant per run. A fresh mapping per
// block cost a MuJoCo run a fifth of its time in page faults. Large blocks freed here wait in a
// small cache and the next block of the same size reuses them, pages already present; MuJoCo's
// own default allocator does not zero either, so nothing it reads depends on this.
constexpr std::size_t kAlign = 64;            // MuJoCo asks for 8; a cache line
constexpr std::size_t kLarge = 1 << 20;       // from here a block is mapped, and cached when freed
constexpr std::size_t kCacheBytes = 64 << 20;  // at most this much waits, the oldest unmapped first
constexpr std::uint32_t kMagic = 0x6d6a6d77;

struct Header {
  std::size_t bytes;  // of the whole block, header included
  std::uint32_t magic;
  std::uint32_t mapped;
};
static_assert(sizeof(Header) <= kAlign, "the header fits the alignment");

struct Cache {
  std::mutex mutex;
  std::vector<std::pair<std::size_t, void*>> blocks;  // oldest first
  std::size_t bytes = 0;
};

Cache& TheCache() {
  static Cache* cache = new Cache();  // never destroyed: MuJoCo may free after static destructors
  return *cache;
}

std::size_t PageSize() {
  static const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return page;
}

void* Allocate(std::size_t size) {
  if (size > SIZE_MAX / 2) return nullptr;
  const std::size_t want = size + kAlign;
  void* base = nullptr;
  std::size_t bytes;
  const bool mapped = want >= kLarge;
  if (!mapped) {
    bytes = (want + kAlign - 1) / kAlign * kAlign;
    base = std::aligned_alloc(kAlign, bytes);
  } else {
    bytes = (want + PageSize() - 1) / PageSize() * PageSize();
    Cache& c = TheCache();
    {
      std::lock_guard<std::mutex> lock(c.mutex);
      for (auto it = c.blocks.end(); it != c.blocks.begin();) {  // the newest first: its pages are warm
        --it;
        if (it->first == bytes) {
          base = it->second;
          c.bytes -= bytes;
          c.blocks.erase(it);
          break;
        }
      }
    }
    if (!base) {
      base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (base == MAP_FAILED) base = nullptr;
    }
  }
  if (!base) return nullptr;
  new (base) Header{bytes, kMagic, mapped ? 1u : 0u};
  return static_cast<char*>(base) + kAlign;
}

void Release(void* p) {
  if (!p) return;
  char* base = static_cast<char*>(p) - kAlign;
  const Header h = *reinterpret_cast<const Header*>(base);
  if (h.magic != kMagic) std::abort();  // not ours: freeing it would corrupt the heap
  if (!h.mapped) {
    std::free(base);
    return;
  }
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (h.bytes > kCacheBytes) {
    munmap(base, h.bytes);
    return;
  }
  while (c.bytes + h.bytes > kCacheBytes && !c.blocks.empty()) {
    munmap(c.blocks.front().second, c.blocks.front().first);
    c.bytes -= c.blocks.front().first;
    c.blocks.erase(c.blocks.begin());
  }
  c.blocks.emplace_back(h.bytes, base);
  c.bytes += h.bytes;
}

// Before main and before any MuJoCo allocation: a block must be freed by the allocator that made it.
[[maybe_unused]] const bool kInstalled = (mju_user_malloc = Allocate, mju_user_free = Release, true);

}  // namespace

bool MujocoMemoryInstalled() { return kInstalled && mju_user_malloc == Allocate; }

std::size_t CachedMujocoBytes() {
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.bytes;
}

}  // namespace wmr
