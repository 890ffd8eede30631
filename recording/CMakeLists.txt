# MCAP files (https://mcap.dev/spec): written and read here, with no DDS, so the station's
# review, the tools and the fuzzer read recordings without joining the link.
find_package(zstd REQUIRED)
find_package(ZLIB REQUIRED)  # crc32: the CRC-32 the MCAP specification names
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)  # MCAP's lz4 chunks (LZ4 frames)

apscr_library(recording SOURCES
  src/mcap_writer.cpp
  src/mcap_reader.cpp
  src/mcap_recover.cpp
  src/retention.cpp)
target_link_libraries(apscr_recording PUBLIC apscr::core PRIVATE zstd::libzstd_shared ZLIB::ZLIB
                      PkgConfig::LZ4)
