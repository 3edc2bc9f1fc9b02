// The one translation unit that compiles tinygltf's implementation. Built here
// rather than linking Debian's libtinygltf.so so that the sanitizers and the
// fuzzer's coverage see inside the parser. No image decoding (we keep texture
// indices only) and no image writing; JSON is Debian's nlohmann-json.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define TINYGLTF_IMPLEMENTATION
#include "rhp/figure/tiny_gltf_config.h"
#pragma GCC diagnostic pop
