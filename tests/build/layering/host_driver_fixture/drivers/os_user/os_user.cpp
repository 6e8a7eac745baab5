// Fixture for the layering test: a HOST_ONLY driver may use the OS and the C++ library.
// Never compiled.
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>
