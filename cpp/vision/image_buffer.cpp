// The recycled buffers behind ImageF (vision/i2a.hpp): a frame's prepared images have the same
// sizes every frame, so their blocks are kept for reuse instead of being returned to malloc.
#include <cstddef>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#include "vision/i2a.hpp"

namespace snaphover {

namespace {
struct BufferCache {
  static constexpr std::size_t kMaxBytes = std::size_t(16) << 20;
  static constexpr std::size_t kMaxBlocks = 32;
  std::mutex mutex;
  std::vector<std::pair<std::size_t, void*>> blocks;  // (bytes, block)
  std::size_t bytes = 0;
  ~BufferCache() {
    for (auto& b : blocks) ::operator delete(b.second);
  }
};
BufferCache& buffer_cache() {
  static BufferCache cache;
  return cache;
}
}  // namespace

void* image_buffer_allocate(std::size_t bytes) {
  if (bytes == 0) return ::operator new(0);
  BufferCache& c = buffer_cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    for (std::size_t k = c.blocks.size(); k-- > 0;)
      if (c.blocks[k].first == bytes) {
        void* block = c.blocks[k].second;
        c.blocks.erase(c.blocks.begin() + static_cast<std::ptrdiff_t>(k));
        c.bytes -= bytes;
        return block;
      }
  }
  return ::operator new(bytes);
}

void image_buffer_free(void* block, std::size_t bytes) noexcept {
  if (block == nullptr) return;
  BufferCache& c = buffer_cache();
  if (bytes >= (std::size_t(64) << 10)) {  // small blocks: malloc keeps them anyway
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.blocks.size() < BufferCache::kMaxBlocks && c.bytes + bytes <= BufferCache::kMaxBytes) {
      try {
        c.blocks.emplace_back(bytes, block);
        c.bytes += bytes;
        return;
      } catch (...) {
      }
    }
  }
  ::operator delete(block);
}

}  // namespace snaphover
