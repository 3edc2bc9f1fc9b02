// rhp::acquire — the per-camera front end of the capture rig (paper 3.1): the
// person's head, hands, torso, hips and feet as colour blobs. One HSV range per
// class (skin for the head and hands by default, the rest learned from a
// calibration pose), a 3x3 opening, external contours and their moments. The
// torso and hips are taken at the thickest point of their blobs (the maximum of
// the distance transform), so sleeves and trouser legs do not drag them, and
// the features inside the head blob (eyes, the holes in the skin) say where the
// face points.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/vec2.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rhp/acquire/image_view.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

enum class BlobClass : std::uint8_t { skin, shirt, trousers, shoes };
inline constexpr int kBlobClassCount = 4;
std::string_view blob_class_name(BlobClass c);

// OpenCV's 8-bit HSV: hue 0..179 (degrees / 2), saturation and value 0..255.
// A hue range with lo > hi wraps through red (170..10).
struct HsvRange {
  std::uint8_t h_lo = 0, h_hi = 179;
  std::uint8_t s_lo = 0, s_hi = 255;
  std::uint8_t v_lo = 0, v_hi = 255;
  bool contains(std::uint8_t h, std::uint8_t s, std::uint8_t v) const;
  friend bool operator==(const HsvRange&, const HsvRange&) = default;
};

struct ColourModel {
  std::array<HsvRange, kBlobClassCount> ranges{};
  // Skin for head and hands (a broad range over light to dark skin); the
  // clothes default to the human avatar pack's blue shirt, dark trousers and
  // brown shoes until a calibration pose teaches the site's own.
  static ColourModel defaults();
  HsvRange& operator[](BlobClass c) { return ranges[static_cast<int>(c)]; }
  const HsvRange& operator[](BlobClass c) const { return ranges[static_cast<int>(c)]; }
};

struct HsvSample {
  std::uint8_t h = 0, s = 0, v = 0;
};
// A range that holds the central part of `samples` (5th..95th percentile per
// channel, widened by a margin; hue on the circle, so a red cluster wraps).
// Fails with fewer than kMinLearnSamples samples, naming `what`.
inline constexpr std::size_t kMinLearnSamples = 20;
Expected<HsvRange> learn_range(std::span<const HsvSample> samples, std::string_view what);
// The HSV samples of `image` (BGR or RGBA) in a square window of `half` pixels
// round `centre` (clipped to the image), appended to `out`.
void sample_hsv(const ImageView& image, glm::vec2 centre, int half, std::vector<HsvSample>& out);

struct Blob {
  glm::vec2 centroid{0.0f};  // pixels, OpenCV convention (pixel centres at integers)
  float area = 0.0f;         // pixels
  PixelRect box{};
};

// Per class, the largest blobs of one image; for the head candidate blobs, the
// centroid of the face features inside them.
struct CameraBlobs {
  static constexpr int kMaxBlobsPerClass = 4;
  struct ClassBlobs {
    std::array<Blob, kMaxBlobsPerClass> blobs{};
    int count = 0;
  };
  std::array<ClassBlobs, kBlobClassCount> classes{};
  // The thickest point of the largest shirt / trousers blob (torso / hips), when found.
  bool has_torso_core = false, has_hips_core = false;
  glm::vec2 torso_core{0.0f}, hips_core{0.0f};
  // Per skin blob: the centroid of the whites of the eyes inside its outline
  // (bright, colourless holes in the skin) and their area; area 0 when the blob
  // has none (a hand, the back of the head).
  std::array<glm::vec2, kMaxBlobsPerClass> face_features{};
  std::array<float, kMaxBlobsPerClass> face_feature_area{};

  const ClassBlobs& operator[](BlobClass c) const { return classes[static_cast<int>(c)]; }
  ClassBlobs& operator[](BlobClass c) { return classes[static_cast<int>(c)]; }
};

struct BlobTrackerOptions {
  float min_area = 12.0f;  // pixels at 640x480; smaller blobs are noise
  bool open = true;        // the 3x3 opening
};

// One camera's blob front end. Keeps its scratch images between frames, so a
// steady stream of same-sized frames does not allocate. One thread at a time.
class BlobTracker {
 public:
  explicit BlobTracker(ColourModel colours = ColourModel::defaults(), BlobTrackerOptions options = {});
  BlobTracker(BlobTracker&&) noexcept;
  BlobTracker& operator=(BlobTracker&&) noexcept;
  ~BlobTracker();

  // Finds the blobs of a BGR (3 channels) or RGBA (4 channels) image, within
  // `region` when given (the rig passes where it expects the person; the
  // rest of the frame costs nothing); coordinates are the image's either way.
  // A view whose sizes do not add up is refused, naming `source`.
  Status detect(const ImageView& image, std::string_view source, CameraBlobs& out,
                std::optional<PixelRect> region = std::nullopt);

  const ColourModel& colours() const;
  void set_colours(const ColourModel& colours);

 private:
  struct Scratch;
  std::unique_ptr<Scratch> s_;
};

// How many threads OpenCV's own loops may use (1: the caller's thread only,
// for figures "on one core"; 0: OpenCV's default).
void set_vision_threads(int threads);

// The reference the rig's cost is compared with (`rhp bench capture`): a bare
// colour-blob front end — BGR→HSV, inRange + 3x3 open for 5 classes,
// findContours + moments — on one BGR frame, with nothing kept. Returns the
// number of contours, so the work cannot be optimised away.
int baseline_blob_front_end(const ImageView& bgr);

}  // namespace rhp::acquire
