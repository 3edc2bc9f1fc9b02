# rhp::acquire HID parsers of outside data: the report descriptor a device
# sends, and the input reports decoded by its layout.
rhp_fuzz(hid_descriptor SOURCES ${CMAKE_CURRENT_LIST_DIR}/hid_descriptor_fuzz.cpp DEPS rhp::acquire)
