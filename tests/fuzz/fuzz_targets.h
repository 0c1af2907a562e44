#pragma once
// One function per reader of outside data, each taking one input the way libFuzzer hands it out.
// tests/fuzz/fuzz_entry.cpp turns each into a libFuzzer binary (fuzz_<name>, scripts/fuzz.sh), and
// tests/core/io/fuzz_regression_test.cpp runs every seed and every input that once crashed through
// the same function in the ordinary test suite. A function traps when a read that succeeded gives
// something inconsistent; the sanitizers catch the rest.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cine::fuzz {

using Target = int (*)(const uint8_t* data, size_t size);

int ply(const uint8_t* data, size_t size);             // read_splat_ply: ascii, binary LE/BE, compressed
int splat(const uint8_t* data, size_t size);           // read_dot_splat
int spz(const uint8_t* data, size_t size);             // read_spz (gzip, versions 2 and 3)
int ksplat(const uint8_t* data, size_t size);          // read_ksplat (levels 0, 1, 2)
int colmap_bin(const uint8_t* data, size_t size);      // read_colmap_model: cameras/images/points3D.bin
int colmap_txt(const uint8_t* data, size_t size);      // read_colmap_model: the .txt files
int transforms(const uint8_t* data, size_t size);      // load_dataset + transforms_frame_camera
int project(const uint8_t* data, size_t size);         // read_project, write_project, read again
int trajectory(const uint8_t* data, size_t size);      // read_trajectory (CINETRAJ)
int image(const uint8_t* data, size_t size);           // read_image (stb_image as we call it)

struct NamedTarget {
  const char* name;    // the fuzzer is fuzz_<name>; its seeds are tests/fuzz/corpus/<name>/
  Target run;
};
const std::vector<NamedTarget>& targets();

}  // namespace cine::fuzz
