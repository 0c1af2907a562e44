// The libFuzzer entry point, compiled once per target with CINE_FUZZ_TARGET set to one of the
// functions of fuzz_targets.h (tests/fuzz/CMakeLists.txt).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cine::fuzz::CINE_FUZZ_TARGET(data, size);
}
