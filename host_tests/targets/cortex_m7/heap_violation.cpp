// Deliberately allocating translation unit. It must FAIL to link into a Cortex-M7 image:
// the m7.no_heap_link_guard test builds it and expects the linker to reject every
// allocation entry point (malloc, operator new, operator new[]).
#include <cstdlib>
#include <new>

namespace {
int* volatile g_keep = nullptr;
}

extern "C" int tt_image_main() {
  g_keep = new int(1);                                   // operator new   -> _Znwj
  g_keep = new int[4];                                   // operator new[] -> _Znaj
  g_keep = static_cast<int*>(std::malloc(sizeof(int)));  // malloc
  return *g_keep;
}
