// Containers of built data draw from the memory resource of the asset that owns them
// (the host's allocator through the C ABI), never from a hidden global.
#pragma once
#include <memory_resource>
#include <string>
#include <vector>

namespace mlod {

template <class T>
using Array = std::pmr::vector<T>;
using String = std::pmr::string;
using MemoryResource = std::pmr::memory_resource;

}  // namespace mlod
