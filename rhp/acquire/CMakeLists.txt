# rhp::acquire — sources of BodyFrames (camera rig, BVH, VMC) and the HID
# gamepad. OpenCV, liblo and hidapi come from Debian's packages.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio objdetect aruco)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
find_package(yaml-cpp REQUIRED)  # reads the rig files OpenCV's FileStorage writes
rhp_module(acquire
  SOURCES blob_tracker.cpp camera_capture.cpp camera_rig.cpp face_detector.cpp one_euro.cpp triangulate.cpp two_bone_ik.cpp bvh.cpp vmc.cpp calibration.cpp camera_model.cpp hid_descriptor.cpp gamepad.cpp hid_gamepads.cpp
  DEPS rhp::body rhp::core
  PRIVATE_DEPS ${OpenCV_LIBS} PkgConfig::LIBLO PkgConfig::HIDAPI yaml-cpp)
target_include_directories(rhp_acquire SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
