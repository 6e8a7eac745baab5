// Build probe (never part of an image): proves that the post-link check refuses a heap.
#include <cstdlib>

int board_main() {
  void* p = std::malloc(16);
  std::free(p);
  return p != nullptr ? 0 : 1;
}

// A heap needs _sbrk; providing one makes the link succeed, so only the post-link check
// (cmake/check_image.cmake) stands between this image and the board.
extern "C" void* _sbrk(int increment) {
  static char arena[64];
  static int used = 0;
  void* p = arena + used;
  used += increment;
  return p;
}
