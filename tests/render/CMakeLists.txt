vkg_add_test(render_test
  SOURCES skinning_test.cpp
  LIBS vkg_render vkg_body_test_common vkg_test_common)
