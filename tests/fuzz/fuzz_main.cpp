// The libFuzzer entry point of one reader: the build compiles this file once per reader with
// LINELOC_FUZZ_READER set to the reader's name (tests/fuzz/CMakeLists.txt).

#include "fuzz_support.h"

#ifndef LINELOC_FUZZ_READER
#error "LINELOC_FUZZ_READER must name the reader (see tests/fuzz/CMakeLists.txt)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lineloc::fuzz::FuzzReader& reader = lineloc::fuzz::FindReader(LINELOC_FUZZ_READER);
  reader.run(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
