// rhp::figure (internal; also used by tools/packgen, which writes GLB with the
// same compiled tinygltf) — includes tinygltf with the one configuration every
// translation unit that includes it must agree on.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
