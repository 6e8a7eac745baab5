// Fixture for the layering test: a board-capable driver that includes heap and OS headers.
// Never compiled.
#include <unistd.h>

#include <vector>
