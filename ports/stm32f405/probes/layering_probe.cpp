// Build probe (never part of an image): compiled with a firmware module's include paths only, it
// must fail to find a port header, proving firmware cannot include ports/ (docs/conventions.md, "Layout and dependency rule").
#include "board.hpp"  // ports/stm32f405/board.hpp: unreachable from firmware's include roots

int layering_probe() { return 0; }
