# ports/linux/capture: host-only library behind `ftskill capture`: streaming readers of candump
# logs and screen output, pcap and pcapng (link types 227, 113, 276, 252), a DBC reader and
# decoder, the analysis that checks the bus and rebuilds the insertions, and the other nodes'
# traffic decoded through the cell's DBC files (docs/capture-analysis.md).
find_package(nlohmann_json 3 REQUIRED)
add_library(ftskill_capture STATIC
  candump_reader.cpp frame_source.cpp merged_capture.cpp dbc.cpp session_analysis.cpp report.cpp bus_traffic.cpp)
target_include_directories(ftskill_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_capture PUBLIC fw_core fw_proto nlohmann_json::nlohmann_json PRIVATE ftskill_warnings)
