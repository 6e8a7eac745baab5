# drivers/netft: ATI Net F/T over RDT/UDP as an FtFrontEnd. Host only (POSIX sockets).
ftskill_driver(netft HOST_ONLY SOURCES netft.cpp)
