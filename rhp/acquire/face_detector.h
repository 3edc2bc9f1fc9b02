// rhp::acquire — the head for one-camera mode: a frontal-face detector (OpenCV's
// Haar cascade from Debian's opencv-data) and the pinhole maths that turns a face
// box into a 3-D head position, using the face's width as a depth cue.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>

#include "rhp/acquire/image_view.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

inline constexpr const char* kDefaultFaceCascade =
    "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
// Larger frames are refused (asserted): no camera we drive is bigger, and the
// bound keeps width * height * channels far from overflow.
inline constexpr int kMaxImageDimension = 8192;
// An adult face is about this wide (metres), ear to ear at the cheekbones as the
// cascade boxes it; distance_from_face_width's default.
inline constexpr double kTypicalFaceWidthM = 0.15;

struct FaceBox {
  PixelRect rect;      // in the full image's pixels, whatever the search region
  int neighbours = 0;  // how many overlapping detections merged into it: a confidence
  glm::dvec2 centre() const { return {rect.x + rect.width * 0.5, rect.y + rect.height * 0.5}; }
};

class FaceDetector {
 public:
  // Loads a cascade XML file. A missing, unreadable or corrupt file (or one
  // that is not a cascade) is an error naming the path.
  static Expected<FaceDetector> load(const std::string& cascade_path = kDefaultFaceCascade);

  FaceDetector(FaceDetector&&) noexcept;
  FaceDetector& operator=(FaceDetector&&) noexcept;
  ~FaceDetector();

  // The largest frontal face in `image` (1-channel gray or 3-channel BGR), looked
  // for only inside `search_region` when given (clipped to the image; last
  // frame's face grown by a margin is the usual choice, and far cheaper than the
  // whole frame). nullopt when there is none or the region is empty after
  // clipping. The pixels are only read during the call. A malformed view
  // (channels not 1 or 3, stride or pixel count too small, sizes over
  // kMaxImageDimension) is a caller bug and asserts. Reuses internal buffers,
  // so a steady stream of same-sized frames does not allocate for conversion.
  std::optional<FaceBox> detect(const ImageView& bgr_or_gray, std::optional<PixelRect> search_region = {});

  const std::string& path() const;

 private:
  struct Impl;
  explicit FaceDetector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Distance (metres, along the optical axis) of a face `face_width_px` wide in an
// image with focal length `fx` pixels, if the face is `face_width_m` wide:
// similar triangles, z = fx · W / w. Asserts face_width_px > 0 and fx > 0.
double distance_from_face_width(double face_width_px, double fx, double face_width_m = kTypicalFaceWidthM);

// The camera-frame point (OpenCV convention: x right, y down, z forward) seen at
// ideal (undistorted) `pixel` at depth `depth_m` along the optical axis (z, not
// the ray length). Asserts fx, fy > 0.
glm::dvec3 back_project_camera(double fx, double fy, double cx, double cy, glm::dvec2 pixel, double depth_m);

}  // namespace rhp::acquire
